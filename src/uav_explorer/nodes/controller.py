"""The `controller` node: the paper's P-controller with sigmoid scaling (§III-E) → cmd_vel."""
import threading

import numpy as np

import rospy
from geometry_msgs.msg import Twist, Vector3
from nav_msgs.msg import Odometry, Path

from uav_explorer.msg import RegionGrid

from uav_explorer import controller, conversions
from uav_explorer.nodes.common import Acknowledger, fatal, init_node, read_params
from uav_explorer.params import Param, Spec, non_negative, one_of, positive


#: grids kept for the plans still to come (a plan is stamped with its grid, a few ticks later at most)
GRIDS_KEPT = 64

PARAMS = Spec('controller', [
    Param('rate', float, '[Hz] control ticks on sim time (a divisor of the sync rate)', positive),
    Param('v_max', float, '[m/s] speed limit', positive),
    Param('lookahead', float, '[m] how far along the path the P-controller aims', non_negative),
    Param('gain', float, '[1/s] P gain on the distance to the lookahead point', positive),
    Param('step', float, '[m] path densification', positive),
    Param('goal_tolerance', float, '[m] the goal counts as reached within this', positive),
    Param('yaw_mode', str, "'hold' (the yaw at the start) or 'travel' (turn toward the direction of travel)",
          one_of('hold', 'travel')),
    Param('yaw_gain', float, '[1/s] P gain on the yaw error', positive),
    Param('max_yaw_rate', float, '[rad/s] yaw-rate limit', positive),
    Param('brake_speed', float, '[m/s] a new plan that turns the quadrotor round above this speed starts '
          'with a hover (controller.ReversalBrake); 0: never', non_negative),
    Param('brake_release', float, '[m/s] the hover ends below this speed', positive),
    Param('brake_near', float, '[m] ... and only when an Occupied Region (region_grid of the plan\'s stamp) '
          'is this close to the way the quadrotor stops (controller.obstacle_ahead)', non_negative),
    Param('brake_sideways', float, '[m] ... or that turns it sharply enough to carry it more than this '
          'across the new way while it turns (|v_perp|^2 / (2 brake_decel)); 0: reversals only', non_negative),
    Param('brake_decel', float, '[m/s^2] the deceleration that way is worked out with: |v|^2 / (2 decel) long',
          positive),
    Param('lockstep', bool, "acknowledge on `processed` (false: the node runs free, as in replay)"),
])


class ControllerNode:
    """Follows the newest plan; one command per control tick of sim time.

    The command for tick t is computed from ground_truth/state at t and the newest plan; a plan
    that arrives while the sim waits at t (the planner publishes on the grid of t) recomputes the
    command of t, so the sim always applies the same command whatever the message order. A plan
    stamped t that comes before the state of t (the state's connection was slower) waits for it:
    the follower keeps progress along its path, so the tick of t must see the old plan first, as
    it does when the messages come in their usual order.

    A plan whose last pose carries a goal yaw (uav_explorer.conversions.goal_yaw_quaternion) turns the
    quadrotor to that yaw at ~yaw_gain, limited to ~max_yaw_rate, and holds it afterwards; a plan
    without (the identity orientation, as a Region goal gives) keeps ~yaw_mode.

    A plan that turns the quadrotor round while it is fast and near an obstacle starts with a hover
    (controller.ReversalBrake): the near test asks the region_grid of the plan's own stamp, the map
    the plan was made on, so it waits for that grid as it waits for the state (lock-step keeps the
    result a function of the seed). ~brake_speed 0 is the paper's law, without it.

    ROS Parameters: PARAMS above; the defaults are config/controller.yaml's (README, "Parameters").

    Subscribed Topics:
        plan (nav_msgs/Path); ground_truth/state (nav_msgs/Odometry); region_grid
        (uav_explorer/RegionGrid), unless ~brake_speed is 0.

    Published Topics:
        cmd_vel (geometry_msgs/Twist): linear in the yaw-aligned frame; processed.
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.period = int(round(1e9 / P['rate']))
        self.step = P['step']
        self.follower = controller.PathFollower(v_max=P['v_max'], lookahead=P['lookahead'], gain=P['gain'],
                                                goal_tolerance=P['goal_tolerance'])
        try:  # the PARAMS checks leave one case to ReversalBrake's: a release not below the speed
            self.brake = controller.ReversalBrake(P['brake_speed'], P['brake_release'], P['brake_sideways'],
                                                  P['brake_decel'])
        except ValueError:
            fatal('~brake_release: must be below ~brake_speed (%g m/s), got %g' % (P['brake_speed'],
                                                                                 P['brake_release']))
        self.brake_near = P['brake_near']
        self.brake_decel = P['brake_decel']
        self.lockstep = P['lockstep']
        self.grids = {}        # stamp ns -> (occupied (nx, ny, nz) bool, origin, res), for the brake
        self.grid = None       # the one of the plan being followed
        self.yaw_mode = P['yaw_mode']
        self.yaw_gain = P['yaw_gain']
        self.max_yaw_rate = P['max_yaw_rate']
        self.path = None
        self.points = None     # the plan's poses, for the path after a brake
        self.plan_stamp = 0
        self.tick = None       # (stamp, position, yaw, world-frame velocity) of the newest control tick
        self.state_ns = -1     # stamp of the newest state handled
        self.deferred = None   # a plan stamped after state_ns, held until its state has been handled
        self.hold_yaw = None
        self.goal_yaw = None   # the newest plan's goal yaw: turn to it, and hold it from then on
        self.commands = 0
        self.logged_brakes = 0
        # plan and state callbacks run on different threads: one at a time, so the last command
        # published for a tick is always the one computed from that tick's state and the newest plan
        self.lock = threading.Lock()
        self.pub = rospy.Publisher('cmd_vel', Twist, queue_size=None, tcp_nodelay=True)
        self.plan_sub = rospy.Subscriber('plan', Path, self.on_plan, queue_size=None, tcp_nodelay=True)
        self.state_sub = rospy.Subscriber('ground_truth/state', Odometry, self.on_state, queue_size=None,
                                          tcp_nodelay=True)
        # it works only at control ticks, so it acknowledges only those (a fifth of the states)
        inputs = [self.plan_sub, self.state_sub]
        if self.brake.speed > 0:
            # latched, and published before the plan of its stamp: the brake asks the map the plan was made on
            inputs.append(rospy.Subscriber('region_grid', RegionGrid, self.on_grid, queue_size=None,
                                           tcp_nodelay=True))
        self.ack = Acknowledger(inputs, upstream='nbv_planner',
                                enabled=P['lockstep'], period_ns=self.period)

    def on_plan(self, msg):
        with self.lock:
            self.take_plan(msg)

    def on_grid(self, msg):
        try:
            status, _, _, origin, res = conversions.region_grid_arrays(msg)
            grid = (status == RegionGrid.OCCUPIED, origin, res)
        except ValueError as e:  # the plan of this stamp still goes on, without the near test
            rospy.logwarn_throttle(5.0, 'controller: region_grid at %.3f s skipped: %s'
                                   % (msg.header.stamp.to_sec(), e))
            grid = ()
        with self.lock:
            self.grids[conversions.stamp_ns(msg.header.stamp)] = grid
            keep = 1 if not self.lockstep else GRIDS_KEPT
            for t in sorted(self.grids)[:-keep]:
                del self.grids[t]
            self.take_deferred()

    def grid_for(self, ns):
        """The Occupied Regions (occupied, origin, res) of the grid stamped ns, the one the plan of ns
        was made on; None while it has not come (lock-step); () when the brake is off or no grid came.
        Without lock-step (replay) the newest grid stands in."""
        if self.brake.speed == 0:
            return ()
        if ns in self.grids:
            return self.grids[ns]
        if self.lockstep:
            return None
        return self.grids[max(self.grids)] if self.grids else ()

    def take_plan(self, msg):
        ns = conversions.stamp_ns(msg.header.stamp)
        grid = self.grid_for(ns)
        if ns > self.state_ns or grid is None:
            self.deferred = msg
            return
        self.grid = grid
        points = conversions.path_points(msg)
        yaw = conversions.plan_yaw(msg)
        if yaw is not None:
            self.goal_yaw = yaw
        self.points = points
        self.path = controller.densify(points, self.step) if len(points) else None
        self.follower.reset()
        self.brake.new_path()
        self.plan_stamp = ns
        if self.tick is not None:
            self.command()
        self.ack.ack(consumed_ns=self.plan_stamp, commands=self.commands)

    def on_state(self, msg):
        with self.lock:
            self.take_state(msg)

    def take_state(self, msg):
        ns = conversions.stamp_ns(msg.header.stamp)
        if ns % self.period == 0:
            self.tick = (ns, conversions.odometry_position(msg), conversions.odometry_yaw(msg),
                         conversions.odometry_world_velocity(msg))
            if self.hold_yaw is None:
                self.hold_yaw = self.tick[2]
            self.command()
            self.ack.ack(ns, commands=self.commands)
        self.state_ns = ns
        self.take_deferred()

    def take_deferred(self):
        """Takes the held plan once the state of its stamp has been handled (take_plan holds it again
        while its grid has not come)."""
        if self.deferred is not None and conversions.stamp_ns(self.deferred.header.stamp) <= self.state_ns:
            plan, self.deferred = self.deferred, None
            self.take_plan(plan)

    def command(self):
        _, pos, yaw, vel = self.tick
        if self.path is None:
            return
        v, _ = self.follower.command(self.path, pos)
        was_braking = self.brake.braking
        v, braking = self.brake.filter(v, vel, near=lambda: bool(self.grid) and controller.obstacle_ahead(
            *self.grid, pos, vel, self.brake_decel, self.brake_near))
        if was_braking and not braking:  # stopped: back along the way it came to the plan's start, then on
            self.path = controller.after_brake(self.points, pos, self.step)
            self.follower.reset()
            v, _ = self.follower.command(self.path, pos)
        if braking:  # the nearest-point search starts again from the path's first point when it ends
            self.follower.reset()
            if self.brake.brakes != self.logged_brakes:
                self.logged_brakes = self.brake.brakes
                rospy.loginfo('controller: braking before a plan that turns back (#%d, %.2f m/s at %.2f %.2f %.2f)',
                              self.brake.brakes, float(np.linalg.norm(vel)), *pos)
        if self.goal_yaw is None:
            wz = controller.yaw_rate(yaw, v, mode=self.yaw_mode, hold_yaw=self.hold_yaw, k=self.yaw_gain,
                                     max_rate=self.max_yaw_rate)
        else:  # a goal pose's yaw, rate-limited
            wz = controller.yaw_rate(yaw, v, mode='hold', hold_yaw=self.goal_yaw, k=self.yaw_gain,
                                     max_rate=self.max_yaw_rate)
        lin = controller.world_to_yaw_frame(v, yaw)
        self.pub.publish(Twist(linear=Vector3(*lin), angular=Vector3(0.0, 0.0, float(wz))))
        self.commands += 1


def main():
    init_node('controller')
    ControllerNode()
    rospy.spin()
