"""The `sim` node: the pybullet quadrotor with its LIDAR, in place of hector_quadrotor + Gazebo."""
import math
import threading
import time

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, Twist
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage
from nav_msgs.msg import Odometry

from uav_explorer.ros import conversions


from uav_explorer.sim import lockstep, schedule
from uav_explorer.msg import Collision, Processed
from uav_explorer.ros.common import fatal, init_node, load_world_or_exit, read_params, robot_frame
from uav_explorer.ros.door import Door
from uav_explorer.components import sim as component
from uav_explorer.components.sim import PARAMS


class SimNode:
    """Steps the simulator on sim time and publishes what hector_quadrotor would.

    ROS Parameters: uav_explorer.components.sim.PARAMS; the defaults are config/sim.yaml's (docs/nodes.md,
        "Parameters").

    Subscribed Topics:
        cmd_vel (geometry_msgs/Twist): linear [m/s] in the yaw-aligned frame, angular.z [rad/s].
        processed (uav_explorer/Processed): lock-step acks of the ~wait_for nodes.

    Published Topics:
        /clock (rosgraph_msgs/Clock); scan (sensor_msgs/LaserScan, laser0_frame, 40 Hz);
        ground_truth/state (nav_msgs/Odometry, world, 100 Hz; twist in base_link as the message defines);
        /clock and /tf world→base_link at every scan instant; /tf_static base_link→laser0_frame;
        collisions (uav_explorer/Collision): one message per new contact, with the running count.
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.world = load_world_or_exit(P['world'])
        world_frame, base, laser = component.frames(P)
        self.frames = (world_frame, robot_frame(base), robot_frame(laser))
        self.rtf = P['real_time_factor']
        self.duration = P['duration']
        try:
            self.sim, self.sync_every = component.build(P, self.world)
        except (ValueError, TypeError) as e:
            fatal('bad parameter: %s' % e)
        lag = {n: int(round(float(v) * 1e9)) for n, v in P['lag'].items()}
        self.barrier = lockstep.Barrier(P['wait_for'], dynamic=P['register_consumers'], lag=lag)
        self.cond = threading.Condition()
        self.pending = None
        self.commands = 0
        self.refused = 0
        self.clock_pub = rospy.Publisher('/clock', Clock, queue_size=None, latch=True)
        self.scan_pub = rospy.Publisher('scan', LaserScan, queue_size=None, tcp_nodelay=True)
        self.state_pub = rospy.Publisher('ground_truth/state', Odometry, queue_size=None, tcp_nodelay=True)
        self.collision_pub = rospy.Publisher('collisions', Collision, queue_size=None, latch=True)
        # /tf through a synchronous publisher: tf2_ros's broadcaster queues, which costs a thread
        # hand-off per message on the sim's critical path.
        self.tf_pub = rospy.Publisher('/tf', TFMessage, queue_size=None, tcp_nodelay=True)
        self.tf_static = tf2_ros.StaticTransformBroadcaster()
        self.door = Door()
        rospy.Subscriber('cmd_vel', Twist, self.on_cmd_vel, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber('processed', Processed, self.on_processed, queue_size=None, tcp_nodelay=True)

    def on_cmd_vel(self, msg):
        # no finite check here: the controller's own NaN command still counts as arrived (it says how
        # many it sent) and is refused by the simulator (apply_pending)
        if not self.door.admit(msg, 'cmd_vel', 'controller'):
            return
        with self.cond:
            self.pending = ((msg.linear.x, msg.linear.y, msg.linear.z), msg.angular.z)
            self.commands += 1
            self.cond.notify_all()

    def on_processed(self, msg):
        if not self.door.admit_ack(msg, self.sim.stamp_ns):
            return
        ack = lockstep.Ack(conversions.stamp_ns(msg.stamp), conversions.stamp_ns(msg.produced), msg.upstream,
                           conversions.stamp_ns(msg.consumed), msg.commands, msg.clocked,
                           conversions.stamp_ns(msg.period))
        with self.cond:
            if self.barrier.update(msg.node, ack, now=self.sim.stamp_ns):
                self.cond.notify_all()

    def publish_time(self, ns):
        self.clock_pub.publish(Clock(clock=conversions.to_stamp(ns)))
        world, base, _ = self.frames
        self.tf_pub.publish(TFMessage([conversions.transform_stamped(self.sim.base_pose(), ns, world, base)]))

    def publish_state(self, ns):
        pos, quat, lin, ang = self.sim.state()
        self.state_pub.publish(conversions.odometry(ns, pos, quat, lin, ang, self.frames[0], self.frames[1]))

    def publish_scan(self):
        s = self.sim.scan()
        las = self.sim.laser
        self.scan_pub.publish(conversions.laser_scan(s.stamp_ns, self.frames[2], s.ranges, las['angle_min'],
                                                     self.sim.angle_increment, las['range_min'],
                                                     las['range_max'], 1.0 / las['rate']))

    def publish_collision(self, ev):
        rospy.logwarn('sim: collision #%d with %s at t=%.3f s, contact at %s', ev.count, ev.other, ev.stamp_ns * 1e-9,
                      np.round(ev.point, 3).tolist())
        self.collision_pub.publish(Collision(header=conversions.header(ev.stamp_ns, self.frames[0]), other=ev.other,
                                             position=Point(*ev.point), count=ev.count))

    def apply_pending(self):
        with self.cond:
            pending, self.pending = self.pending, None
        if pending is not None and not self.sim.command(*pending):
            self.refused += 1
            rospy.logwarn_throttle(5.0, 'cmd_vel with NaN/inf ignored (%d so far)' % self.refused)

    def wait_ready(self):
        missing = self.barrier.missing()
        if missing:
            rospy.loginfo('sim: waiting for %s to be ready', ', '.join(missing))
        with self.cond:
            while self.barrier.missing() and not rospy.is_shutdown():
                self.cond.wait(0.2)
        rospy.loginfo('sim: running (%s)', 'lock-step with ' + ', '.join(self.barrier.nodes)
                      if self.barrier.nodes else 'free, no consumers registered')

    def drain(self, ns):
        """At the end: waits until every node, lag or not, has handled everything up to ns."""
        self.barrier.lag = {}
        self.wait_sync(ns)

    def wait_sync(self, ns):
        warned = time.monotonic()
        said = False
        with self.cond:
            while not rospy.is_shutdown():
                blocking = self.barrier.blocking(ns, self.commands)
                if not blocking:
                    break
                self.cond.wait(0.5)
                if time.monotonic() - warned > 10.0:
                    warned = time.monotonic()
                    text = '; '.join('%s %s' % b for b in blocking)
                    rospy.logwarn('sim: t=%.3f s still waiting: %s', ns * 1e-9, text)
                    # for experiment_monitor's reason, should the trial stall for good
                    rospy.set_param('~waiting', '%s (at t=%.3f s)' % (text, ns * 1e-9))
                    said = True
        if said and not rospy.is_shutdown():
            rospy.delete_param('~waiting')

    def run(self):
        self.step_until_done()
        rospy.spin()  # keep serving the last clock and latched topics until shutdown

    def step_until_done(self):
        world, base, laser = self.frames
        self.tf_static.sendTransform(conversions.transform_stamped(self.sim.mount, 0, base, laser))
        self.clock_pub.publish(Clock(clock=rospy.Time(0)))
        self.wait_ready()
        self.publish_time(0)
        self.publish_state(0)
        sim = self.sim
        wall0 = time.monotonic()
        end_steps = math.inf if self.duration <= 0 else int(round(self.duration * sim.physics_rate))
        every = (sim.scan_every, sim.state_every, self.sync_every)
        while not rospy.is_shutdown() and sim.steps < end_steps:
            self.apply_pending()
            collisions = sim.step()
            ns = sim.stamp_ns
            # the order of uav_explorer.sim.schedule, which the in-process engine keeps too; /clock and
            # /tf at every scan instant (40 Hz): every lookup is at a scan's stamp, so it is exact
            for event in schedule.events(sim.steps, *every):
                if event == schedule.COLLISIONS:
                    for ev in collisions:
                        self.publish_collision(ev)
                elif event == schedule.CLOCK:
                    self.publish_time(ns)
                elif event == schedule.STATE:
                    self.publish_state(ns)
                elif event == schedule.SCAN:
                    self.publish_scan()
                elif event == schedule.SYNC and self.barrier.nodes:
                    self.wait_sync(ns)
            if self.rtf > 0:
                ahead = ns * 1e-9 / self.rtf - (time.monotonic() - wall0)
                if ahead > 0:
                    time.sleep(ahead)
        if self.barrier.nodes and not rospy.is_shutdown():
            self.drain(sim.stamp_ns)
        wall = time.monotonic() - wall0
        rospy.loginfo('sim: stopped at t=%.2f s after %.1f s wall (real-time factor %.2f), %d collisions',
                      sim.time, wall, sim.time / max(wall, 1e-9), sim.collisions)


def main():
    init_node('sim')
    node = SimNode()
    try:
        node.run()
    finally:
        node.sim.close()
