"""The `laser_to_cloud` node: LaserScan → world-frame PointCloud2 through tf2 at the scan's stamp.

An adapter of uav_explorer.components.laser_to_cloud (the conversion itself)."""
import rospy
import tf2_ros
from sensor_msgs.msg import PointCloud2

from uav_explorer.components.laser_to_cloud import PARAMS, ScanToCloud, scan_problem
from uav_explorer.ros import conversions
from uav_explorer.ros.common import Acknowledger, init_node, lookup_transform, read_params, tf_inputs
from uav_explorer.ros.door import Door, GuardedListener, scan_numbers


class LaserToCloud:
    """Converts each scan to a cloud in the map frame, through tf2 at the scan's own stamp.

    The cloud carries what mapping needs for free space: the field `ret` is 1 for a hit and 0 for a
    beam that met nothing (+inf, or beyond range_max), whose point is then the beam's far end at
    range_max — so a consumer clears free space along it. The sensor origin is the scan frame's
    origin at the stamp, which consumers look up with tf2 as octomap_server does.

    ROS Parameters: uav_explorer.components.laser_to_cloud.PARAMS; the defaults are
        config/laser_to_cloud.yaml's (docs/nodes.md).

    Subscribed Topics:
        scan (sensor_msgs/LaserScan).

    Published Topics:
        cloud (sensor_msgs/PointCloud2): fields x, y, z, ret (float32), in ~frame_id.
        processed (uav_explorer/Processed): lock-step acks.

    Counters (logged, throttled): `skipped_scans` (no transform, empty or malformed) and
    `invalid_beams` (NaN, -inf, negative or below range_min).
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.frame_id = P['frame_id']
        self.tf_timeout = P['tf_timeout']
        self.core = ScanToCloud()
        self.door = Door()
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = GuardedListener(self.buffer, self.door)
        self.pub = rospy.Publisher('cloud', PointCloud2, queue_size=None, tcp_nodelay=True)
        self.sub = rospy.Subscriber('scan', conversions.NumpyLaserScan, self.on_scan, queue_size=None,
                                    tcp_nodelay=True)
        self.ack = Acknowledger([self.sub] + tf_inputs(self.listener),
                                enabled=P['lockstep'])
        self.skipped_scans = 0

    def on_scan(self, msg):
        if not self.door.admit(msg, 'scan', 'sim', msg.header.stamp, scan_numbers(msg)):
            return  # never acknowledged: the sim waits for the scans it published, not for these
        ns = conversions.stamp_ns(msg.header.stamp)
        try:
            cloud = self.convert(msg)
            if cloud is not None:
                self.pub.publish(cloud)
        finally:
            self.ack.ack(ns)

    def convert(self, msg):
        """Returns: the cloud of one scan, or None if it must be skipped."""
        problem = scan_problem(len(msg.ranges), msg.angle_min, msg.angle_max, msg.angle_increment, msg.range_max)
        if problem:
            return self.skip(msg, problem)
        ranges = conversions.scan_ranges(msg)
        try:
            tf = lookup_transform(self.buffer, self.frame_id, msg.header.frame_id, msg.header.stamp, self.tf_timeout)
        except tf2_ros.TransformException as e:
            return self.skip(msg, 'no transform %s <- %s at %.3f s: %s' % (
                self.frame_id, msg.header.frame_id, msg.header.stamp.to_sec(), e))
        points, returned, invalid = self.core.convert(ranges, msg.angle_min, msg.angle_increment, msg.range_min,
                                                      msg.range_max, conversions.transform_to_matrix(tf))
        if invalid:
            rospy.logwarn_throttle(10.0, 'laser_to_cloud: %d invalid beams skipped so far (NaN, -inf, < range_min)'
                                   % self.core.invalid_beams)
        return conversions.cloud(conversions.stamp_ns(msg.header.stamp), self.frame_id, points, returned)

    def skip(self, msg, why):
        self.skipped_scans += 1
        rospy.logwarn_throttle(5.0, 'laser_to_cloud: scan at %.3f s skipped (%s); %d skipped so far'
                               % (msg.header.stamp.to_sec(), why, self.skipped_scans))
        return None


def main():
    init_node('laser_to_cloud')
    LaserToCloud()
    rospy.spin()
