"""The `controller` node: the paper's P-controller with sigmoid scaling (§III-E) → cmd_vel.

An adapter of uav_explorer.components.controller.Follower: messages in, the follower's commands out."""
import threading

import rospy
from geometry_msgs.msg import Twist, Vector3
from nav_msgs.msg import Odometry, Path

from uav_explorer.components.controller import PARAMS, Follower
from uav_explorer.msg import RegionGrid
from uav_explorer.ros import conversions
from uav_explorer.ros.common import Acknowledger, fatal, init_node, read_params
from uav_explorer.ros.door import Door, grid_numbers, odometry_numbers, path_numbers


class ControllerNode:
    """Follows the newest plan; one command per control tick of sim time (see Follower).

    ROS Parameters: uav_explorer.components.controller.PARAMS; the defaults are config/controller.yaml's,
        with config/controller_brake.yaml in a cluttered world (docs/nodes.md).

    Subscribed Topics:
        plan (nav_msgs/Path); ground_truth/state (nav_msgs/Odometry); region_grid
        (uav_explorer/RegionGrid), unless ~brake_speed is 0.

    Published Topics:
        cmd_vel (geometry_msgs/Twist): linear in the yaw-aligned frame; processed.
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.pub = rospy.Publisher('cmd_vel', Twist, queue_size=None, tcp_nodelay=True)
        try:
            self.core = Follower(P, self.publish, self.acked)
        except ValueError as e:
            fatal(str(e))
        # plan and state callbacks run on different threads: one at a time, so the last command
        # published for a tick is always the one computed from that tick's state and the newest plan
        self.lock = threading.Lock()
        self.door = Door()
        self.plan_sub = rospy.Subscriber('plan', Path, self.on_plan, queue_size=None, tcp_nodelay=True)
        self.state_sub = rospy.Subscriber('ground_truth/state', Odometry, self.on_state, queue_size=None,
                                          tcp_nodelay=True)
        # it works only at control ticks, so it acknowledges only those (a fifth of the states)
        inputs = [self.plan_sub, self.state_sub]
        if self.core.uses_grid:
            # latched, and published before the plan of its stamp: the brake asks the map the plan was made on
            inputs.append(rospy.Subscriber('region_grid', RegionGrid, self.on_grid, queue_size=None,
                                           tcp_nodelay=True))
        self.ack = Acknowledger(inputs, upstream='nbv_planner', enabled=P['lockstep'], period_ns=self.core.period)

    def publish(self, linear, yaw_rate):
        self.pub.publish(Twist(linear=Vector3(*linear), angular=Vector3(0.0, 0.0, yaw_rate)))

    def acked(self, stamp_ns, consumed_ns):
        self.ack.ack(stamp_ns, consumed_ns=consumed_ns, commands=self.core.commands)

    def on_plan(self, msg):
        if not self.door.admit(msg, 'plan', 'nbv_planner', msg.header.stamp, path_numbers(msg)):
            return
        plan = (conversions.stamp_ns(msg.header.stamp), conversions.path_points(msg), conversions.plan_yaw(msg))
        with self.lock:
            self.core.take_plan(*plan)

    def on_grid(self, msg):
        if not self.door.admit(msg, 'region_grid', 'occupancy_grid', msg.header.stamp, grid_numbers(msg)):
            return
        try:
            status, _, _, origin, res = conversions.region_grid_arrays(msg)
            grid = (status == RegionGrid.OCCUPIED, origin, res)
        except ValueError as e:  # the plan of this stamp still goes on, without the near test
            rospy.logwarn_throttle(5.0, 'controller: region_grid at %.3f s skipped: %s'
                                   % (msg.header.stamp.to_sec(), e))
            grid = ()
        with self.lock:
            self.core.take_grid(conversions.stamp_ns(msg.header.stamp), grid)

    def on_state(self, msg):
        if not self.door.admit(msg, 'ground_truth/state', 'sim', msg.header.stamp, odometry_numbers(msg)):
            return  # never acknowledged: the sim waits for the states it published
        ns = conversions.stamp_ns(msg.header.stamp)
        state = (None, None, None)  # only a control tick's state is used
        if ns % self.core.period == 0:
            state = (conversions.odometry_position(msg), conversions.odometry_yaw(msg),
                     conversions.odometry_world_velocity(msg))
        with self.lock:
            self.core.take_state(ns, *state)


def main():
    init_node('controller')
    ControllerNode()
    rospy.spin()
