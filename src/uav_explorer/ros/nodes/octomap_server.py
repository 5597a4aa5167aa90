"""The `octomap_server` node: octomap_server's interface over uav_explorer.components.octomap_server."""
import threading

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import ColorRGBA
from std_srvs.srv import Empty, EmptyResponse
from visualization_msgs.msg import Marker, MarkerArray

from uav_explorer.components.octomap_server import PARAMS, OctomapMap
from uav_explorer.core import geometry
from uav_explorer.mapping import mapviz
from uav_explorer.ros import conversions
from uav_explorer.ros.common import (Acknowledger, fatal, init_node, load_world_or_exit, lookup_transform,
                                     read_params, robot_frame, tf_inputs)
from uav_explorer.ros.door import Door, GuardedListener
from octomap_msgs.msg import Octomap
from octomap_msgs.srv import BoundingBoxQuery, BoundingBoxQueryResponse, GetOctomap, GetOctomapResponse
from uav_explorer.srv import SaveMap, SaveMapResponse

TREE_DEPTH = 16


class OctomapServer:
    """Builds an OctoMap from clouds, as octomap_server does, and publishes and saves it.

    Every cloud is inserted from the sensor origin at its stamp (the origin of ~sensor_frame, looked
    up with tf2), as uav_explorer.components.octomap_server.OctomapMap does it.

    ROS Parameters: uav_explorer.components.octomap_server.PARAMS (octomap_server's names first, then
        ours); the defaults are config/octomap_server.yaml's (docs/nodes.md).

    Subscribed Topics:
        cloud_in (sensor_msgs/PointCloud2): remapped to laser_to_cloud's `cloud` in mapping.launch.

    Published Topics:
        octomap_binary, octomap_full (octomap_msgs/Octomap, latched): the map as octomap_server sends
            it, for octomap_rviz_plugins and the like; occupied_cells_vis_array
            (visualization_msgs/MarkerArray): one CUBE_LIST per tree depth, height-coloured;
            octomap_point_cloud_centers (sensor_msgs/PointCloud2); projected_map (nav_msgs/OccupancyGrid);
            processed (uav_explorer/Processed). Each is built only while someone listens (or ~latch).

    Services:
        ~save_map (uav_explorer/SaveMap): write a .bt to `path` (temp file + rename), once every
            cloud up to `stamp` is in (waiting up to ~save_timeout); failure returns success false
            with the reason, and the map is kept.
        octomap_binary, octomap_full (octomap_msgs/GetOctomap): the map (octomap_server's, so
            octomap_saver saves it); as the last flush left it, so asking never changes a trial.
        ~reset (std_srvs/Empty): clear the map.
        ~clear_bbx (octomap_msgs/BoundingBoxQuery): set every voxel in the box free.

    Counters (logged, throttled): skipped_clouds (no transform, malformed), nonfinite_points.
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.frame_id = P['frame_id']
        self.sensor_frame = robot_frame(P['sensor_frame'])
        self.color_factor = P['color_factor']
        self.tf_timeout = P['tf_timeout']
        world = load_world_or_exit(P['world']) if P['world'] is not None else None
        try:
            self.map = OctomapMap(P, world)
        except ValueError as e:
            fatal(str(e))
        self.res = self.map.res
        # clouds and services run on different threads; the tree is not thread-safe
        self.lock = threading.RLock()
        self.handled = threading.Condition(self.lock)  # notified when a cloud has been handled
        self.handled_ns = -1  # stamp of the newest cloud handled (inserted or skipped)
        self.save_timeout = P['save_timeout']
        self.skipped_clouds = 0
        self.latch = latch = P['latch']
        self.door = Door()
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = GuardedListener(self.buffer, self.door)
        self.marker_pub = rospy.Publisher('occupied_cells_vis_array', MarkerArray, queue_size=None, latch=latch)
        self.centers_pub = rospy.Publisher('octomap_point_cloud_centers', PointCloud2, queue_size=None, latch=latch)
        self.map_pub = rospy.Publisher('projected_map', OccupancyGrid, queue_size=None, latch=latch)
        self.octomap_pubs = {binary: rospy.Publisher(name, Octomap, queue_size=None, latch=True)
                             for binary, name in ((True, 'octomap_binary'), (False, 'octomap_full'))}
        self.sub = rospy.Subscriber('cloud_in', PointCloud2, self.on_cloud, queue_size=None,
                                    tcp_nodelay=True)
        rospy.Service('~save_map', SaveMap, self.on_save)
        rospy.Service('octomap_binary', GetOctomap, lambda req: self.on_get_octomap(True))
        rospy.Service('octomap_full', GetOctomap, lambda req: self.on_get_octomap(False))
        rospy.Service('~reset', Empty, self.on_reset)
        rospy.Service('~clear_bbx', BoundingBoxQuery, self.on_clear_bbx)
        self.ack = Acknowledger([self.sub] + tf_inputs(self.listener), enabled=P['lockstep'])

    def on_cloud(self, msg):
        # a cloud's points are not checked: NaN is an organised cloud's "no point" (skipped, counted)
        if not self.door.admit(msg, 'cloud_in', 'laser_to_cloud', msg.header.stamp):
            return
        ns = conversions.stamp_ns(msg.header.stamp)
        try:
            with self.lock:
                self.insert(msg)
                if self.map.publish_due(ns):
                    self.publish(ns)
        finally:
            with self.lock:
                self.handled_ns = max(self.handled_ns, ns)
                self.handled.notify_all()
            self.ack.ack(ns)

    def insert(self, msg):
        try:
            points, returned = conversions.cloud_arrays(msg)
            tf = lookup_transform(self.buffer, self.frame_id, self.sensor_frame, msg.header.stamp, self.tf_timeout)
            if msg.header.frame_id != self.frame_id:
                cloud_tf = lookup_transform(self.buffer, self.frame_id, msg.header.frame_id, msg.header.stamp,
                                            self.tf_timeout)
                points = geometry.apply(conversions.transform_to_matrix(cloud_tf), points)
        except (ValueError, tf2_ros.TransformException) as e:
            self.skipped_clouds += 1
            rospy.logwarn_throttle(5.0, 'octomap_server: cloud at %.3f s skipped (%s); %d so far'
                                   % (msg.header.stamp.to_sec(), e, self.skipped_clouds))
            return
        origin = conversions.transform_to_matrix(tf)[:3, 3]
        if self.map.insert(origin, points, returned):
            rospy.logwarn_throttle(10.0, 'octomap_server: %d non-finite points skipped so far'
                                   % self.map.nonfinite_points)

    def listened(self, pub):
        """As octomap_server: build only what somebody listens to (or what is latched)."""
        return self.latch or pub.get_num_connections() > 0

    def octomap(self, ns, binary):
        """The octomap_msgs/Octomap of the map (as the last flush left it), stamped ns; None if it cannot
        be encoded."""
        try:
            tree_id, res, data = self.map.message(binary)
        except ValueError as e:
            rospy.logwarn_throttle(10.0, 'octomap_server: no %s map: %s' % ('binary' if binary else 'full', e))
            return None
        return Octomap(header=conversions.header(ns, self.frame_id), binary=binary, id=tree_id, resolution=res,
                       data=np.frombuffer(data, dtype=np.int8).tolist())

    def on_get_octomap(self, binary):
        with self.lock:
            msg = self.octomap(max(self.handled_ns, 0), binary)
        if msg is None:
            raise rospy.ServiceException('the map cannot be encoded')
        return GetOctomapResponse(map=msg)

    def publish(self, ns):
        for binary, pub in self.octomap_pubs.items():
            if self.latch or pub.get_num_connections() > 0:
                msg = self.octomap(ns, binary)
                if msg is not None:
                    pub.publish(msg)
        wanted = [self.listened(pub) for pub in (self.marker_pub, self.centers_pub, self.map_pub)]
        wanted[0] = wanted[0] and self.map.markers_due(ns)
        if not any(wanted):
            return
        centers = self.map.occupied()
        shown = self.map.shown(centers)
        h = conversions.header(ns, self.frame_id)
        if wanted[0]:
            self.marker_pub.publish(self.markers(h, shown))
        if wanted[1]:
            self.centers_pub.publish(conversions.cloud(ns, self.frame_id, centers, np.ones(len(centers), bool)))
        if wanted[2]:
            self.map_pub.publish(self.projected(ns, centers))

    def markers(self, h, shown):
        markers = MarkerArray()
        for depth in range(TREE_DEPTH + 1):
            m = Marker(header=h, ns='map', id=depth, type=Marker.CUBE_LIST, pose=conversions.pose_msg((0, 0, 0)))
            size = self.res * 2 ** (TREE_DEPTH - depth)
            m.scale.x = m.scale.y = m.scale.z = size
            if depth == TREE_DEPTH and len(shown):
                m.action = Marker.ADD
                m.points = [Point(*c) for c in shown]
                lo = shown[:, 2].min()
                hi = shown[:, 2].max()
                m.colors = [ColorRGBA(r, g, b, 1.0) for r, g, b in
                            mapviz.height_colors(shown[:, 2], lo, hi, self.color_factor)]
            else:
                m.action = Marker.DELETE
            markers.markers.append(m)
        return markers

    def projected(self, ns, centers):
        grid, lo = self.map.projected(centers)
        msg = OccupancyGrid(header=conversions.header(ns, self.frame_id))
        msg.info.map_load_time = msg.header.stamp
        msg.info.resolution = self.res
        msg.info.height, msg.info.width = grid.shape
        msg.info.origin = conversions.pose_msg((lo[0], lo[1], 0.0))
        msg.data = grid.ravel().tolist()
        return msg

    def on_save(self, req):
        want = conversions.stamp_ns(req.stamp)
        with self.lock:
            if not self.handled.wait_for(lambda: self.handled_ns >= want or rospy.is_shutdown(), self.save_timeout):
                return SaveMapResponse(False, 'not saved: clouds up to %.3f s were asked for, after %.0f s of '
                                       'wall time only those up to %.3f s have come'
                                       % (want * 1e-9, self.save_timeout, self.handled_ns * 1e-9))
            return self.save(req)

    def save(self, req):
        """Writes the map as a .bt file (uav_explorer.components.octomap_server.OctomapMap.save): a
        full disk or a short write is a failure with the reason, never a map that looks saved."""
        ok, message = self.map.save(req.path)
        if not ok:
            return SaveMapResponse(False, message)
        rospy.loginfo('octomap_server: map saved to %s (%d leaves)', message[len('saved '):], self.map.leaves())
        if self.handled_ns >= 0 and self.listened(self.marker_pub):  # the final map, e.g. for a bag
            self.marker_pub.publish(self.markers(conversions.header(self.handled_ns, self.frame_id),
                                                 self.map.shown(self.map.occupied())))
        return SaveMapResponse(True, message)

    def on_reset(self, _req):
        with self.lock:
            return self.reset()

    def reset(self):
        self.map.reset()
        rospy.loginfo('octomap_server: map reset')
        return EmptyResponse()

    def on_clear_bbx(self, req):
        with self.lock:
            return self.clear_bbx(req)

    def clear_bbx(self, req):
        lo = np.array([req.min.x, req.min.y, req.min.z])
        hi = np.array([req.max.x, req.max.y, req.max.z])
        n = self.map.clear_box(lo, hi)
        rospy.loginfo('octomap_server: cleared %d voxels in %s..%s', n, lo.tolist(), hi.tolist())
        return BoundingBoxQueryResponse()


def main():
    init_node('octomap_server')
    OctomapServer()
    rospy.spin()
