"""The `nbv_planner` node: the explorer core (uav_explorer.planning.explorer) on Region grids, A* as a service."""
import threading
import time

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Path
from sensor_msgs.msg import LaserScan

from uav_explorer.components import nbv_planner as component
from uav_explorer.components.nbv_planner import PARAMS
from uav_explorer.core import geometry, lidar, params
from uav_explorer.msg import Counter, Decision, RegionGrid
from uav_explorer.planning.view import CellMap
from uav_explorer.ros import conversions
from uav_explorer.ros.common import (Acknowledger, call_service, fatal, init_node, load_world_or_exit,
                                     lookup_transform, read_params, robot_frame, tf_inputs)
from uav_explorer.ros.door import Door, GuardedListener, grid_numbers, scan_numbers
from uav_explorer.srv import PlanPath


class NbvPlanner:
    """Decides where to fly; every decision is made on a Region grid message, so it is lock-stepped.

    A thin adapter of uav_explorer.planning.explorer.Explorer (takeoff, the replan triggers, the fallback):
    it looks up the quadrotor's position at each grid's stamp with tf2, passes the grid in, asks
    astar_planner for the paths the explorer wants and publishes them. Strategies come from
    uav_explorer.planning.strategies with their parameter block ~<strategy>/...; randomness from ~seed only.
    A goal with a yaw travels in the plan's last pose (uav_explorer.ros.conversions.goal_yaw_quaternion).

    ROS Parameters: uav_explorer.components.nbv_planner.PARAMS; the defaults are config/nbv_planner.yaml's,
        with config/nbv_planner_brake.yaml in a cluttered world (docs/nodes.md).

    What a strategy sees (uav_explorer.planning.view.View) holds the world's bounds and the quadrotor's pose, the LIDAR
    (lidar.Sensor, from the first scan and the static mount transform) once a scan has come, and — for
    a strategy class with ``needs_cells = True`` — the Cell map of the grid's own stamp (waited for).

    Subscribed Topics:
        region_grid (uav_explorer/RegionGrid); scan (sensor_msgs/LaserScan): the first one only;
        cell_grid (uav_explorer/RegionGrid of Cells): only for a strategy that needs Cells.

    Published Topics:
        plan (nav_msgs/Path); goal (geometry_msgs/PoseStamped); replans (uav_explorer/Counter, latched);
        decisions (uav_explorer/Decision: the planning time of each decision);
        processed (uav_explorer/Processed).

    Services Called:
        plan_path (uav_explorer/PlanPath).
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.world = load_world_or_exit(P['world'])
        self.name = P['strategy']
        self.rng = np.random.default_rng(P['seed'])
        self.base_frame = robot_frame(P['base_frame'])
        self.frame_id = P['frame_id']
        self.tf_timeout = P['tf_timeout']
        self.service_timeout = P['service_timeout']
        try:
            self.explorer, self.needs_cells = component.build(
                P, self.world, self.plan, self.rng, lambda n: rospy.get_param('~' + n, params.MISSING))
        except component.BuildError as e:
            fatal(str(e))
        self.door = Door()
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = GuardedListener(self.buffer, self.door)
        self.cond = threading.Condition()
        self.cells = {}  # stamp ns -> CellMap
        self.first_scan, self.sensor = None, None
        self.scan_sub = rospy.Subscriber('scan', LaserScan, self.on_scan, queue_size=1)
        inputs = []
        if self.needs_cells:
            inputs.append(rospy.Subscriber('cell_grid', RegionGrid, self.on_cells, queue_size=None, tcp_nodelay=True))
        self.plan_pub = rospy.Publisher('plan', Path, queue_size=None, latch=True, tcp_nodelay=True)
        self.goal_pub = rospy.Publisher('goal', PoseStamped, queue_size=None, latch=True)
        self.replans_pub = rospy.Publisher('replans', Counter, queue_size=None, latch=True)
        self.decision_pub = rospy.Publisher('decisions', Decision, queue_size=None)
        try:
            rospy.wait_for_service('plan_path', self.service_timeout)
        except rospy.ROSException:
            fatal("plan_path: no such service after %g s (~service_timeout): is astar_planner running?"
                  % self.service_timeout)
        self.plan_path = rospy.ServiceProxy('plan_path', PlanPath, persistent=True)
        self.sub = rospy.Subscriber('region_grid', RegionGrid, self.on_grid, queue_size=None,
                                    tcp_nodelay=True)
        self.ack = Acknowledger([self.sub] + inputs + tf_inputs(self.listener), upstream='occupancy_grid',
                                clocked=False, enabled=P['lockstep'])

    def on_scan(self, msg):
        if not self.door.admit(msg, 'scan', 'sim', msg.header.stamp, scan_numbers(msg)):
            return
        with self.cond:
            if self.first_scan is None:
                self.first_scan = msg
                self.cond.notify_all()
        self.scan_sub.unregister()  # the fan and range do not change

    def on_cells(self, msg):
        if not self.door.admit(msg, 'cell_grid', 'occupancy_grid', msg.header.stamp, grid_numbers(msg)):
            return
        status, _, _, origin, res = conversions.region_grid_arrays(msg)
        with self.cond:
            self.cells[conversions.stamp_ns(msg.header.stamp)] = CellMap(status, origin, res)
            for old in sorted(self.cells)[:-4]:
                del self.cells[old]
            self.cond.notify_all()

    def wait_for(self, what, ready):
        """Waits (wall time, up to ~tf_timeout) until ready() is true; False if it never was."""
        deadline = time.monotonic() + self.tf_timeout
        with self.cond:
            while not ready():
                left = deadline - time.monotonic()
                if left <= 0 or rospy.is_shutdown():
                    rospy.logwarn_throttle(5.0, 'nbv_planner: no %s after %g s' % (what, self.tf_timeout))
                    return False
                self.cond.wait(min(left, 0.1))
        return True

    def view_fields(self, ns):
        """The View fields of the grid at ns: the sensor (once known) and, when needed, its Cells."""
        out = {}
        if self.sensor is None and (self.first_scan is not None
                                    or (self.needs_cells and self.wait_for('scan', lambda: self.first_scan is not None))):
            scan = self.first_scan
            try:
                mount = lookup_transform(self.buffer, self.base_frame, scan.header.frame_id, rospy.Time(0),
                                         self.tf_timeout)
                self.sensor = lidar.Sensor(scan.angle_min, scan.angle_max, len(scan.ranges), scan.range_min,
                                           scan.range_max, conversions.transform_to_matrix(mount))
            except tf2_ros.TransformException as e:  # the decision goes on without it
                rospy.logwarn_throttle(5.0, 'nbv_planner: no mount transform of %s: %s' % (scan.header.frame_id, e))
        out['sensor'] = self.sensor
        if self.needs_cells and self.wait_for('Cell map at %.3f s' % (ns * 1e-9), lambda: ns in self.cells):
            out['cells'] = self.cells[ns]
        return out

    def plan(self, start, goal, allow_unknown, ns):
        """The explorer's path planner: astar_planner's plan_path on the grid of stamp ns."""
        try:
            resp = call_service(self.plan_path, self.service_timeout, start=Point(*start), goal=Point(*goal),
                                allow_unknown=allow_unknown, grid_stamp=conversions.to_stamp(ns))
        except (rospy.ServiceException, rospy.ROSException) as e:
            # astar_planner died, restarts or hangs: no plan for this grid, try again on the next one
            rospy.logerr_throttle(5.0, 'nbv_planner: plan_path failed: %s' % e)
            self.plan_path = rospy.ServiceProxy('plan_path', PlanPath, persistent=True)
            return None, 'plan_path failed: %s' % e
        if not resp.success:
            return None, resp.message
        return conversions.path_points(resp.path), ''

    def on_grid(self, msg):
        if not self.door.admit(msg, 'region_grid', 'occupancy_grid', msg.header.stamp, grid_numbers(msg)):
            return  # never acknowledged: its decision would not be one of this trial
        ns = conversions.stamp_ns(msg.header.stamp)
        produced = None
        try:
            produced = self.decide(msg, ns)
        except tf2_ros.TransformException as e:
            rospy.logwarn_throttle(5.0, 'nbv_planner: no pose at %.3f s: %s' % (ns * 1e-9, e))
        finally:
            self.ack.ack(0, produced_ns=produced, consumed_ns=ns)

    def pose(self, stamp):
        tf = lookup_transform(self.buffer, self.frame_id, self.base_frame, stamp, self.tf_timeout)
        t, q = tf.transform.translation, tf.transform.rotation
        return np.array([t.x, t.y, t.z]), geometry.yaw_of((q.x, q.y, q.z, q.w))

    def decide(self, msg, ns):
        """Returns the stamp of a plan published for this grid, or None."""
        pos, yaw = self.pose(msg.header.stamp)
        status, front, inflated, origin, res = conversions.region_grid_arrays(msg)
        fields = self.view_fields(ns)
        step = self.explorer.step(ns, pos, status, front, inflated, origin, res, yaw=yaw, **fields)
        if step.replanned:
            self.replans_pub.publish(Counter(header=conversions.header(ns, self.frame_id),
                                             count=self.explorer.replans))
        if step.planning_s is not None:
            self.decision_pub.publish(Decision(header=conversions.header(ns, self.frame_id),
                                               replans=self.explorer.replans, planning_time=step.planning_s))
        if step.plan is None:
            return None
        q = conversions.NO_YAW if step.yaw is None else conversions.goal_yaw_quaternion(step.yaw)
        self.plan_pub.publish(conversions.path(ns, self.frame_id, step.plan, q))
        self.goal_pub.publish(PoseStamped(header=conversions.header(ns, self.frame_id),
                                          pose=conversions.pose_msg(step.plan[-1], q)))
        return ns


def main():
    init_node('nbv_planner')
    NbvPlanner()
    rospy.spin()
