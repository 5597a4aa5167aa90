"""The `octomap_server` node: octomap_server's interface, in Python over the OctoMap library."""
import os
import threading

import numpy as np
import octomap
import rospy
import tf2_ros
from geometry_msgs.msg import Point
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import ColorRGBA
from std_srvs.srv import Empty, EmptyResponse
from visualization_msgs.msg import Marker, MarkerArray

from uav_explorer import conversions, geometry, lidar, mapviz, trial
from uav_explorer.nodes.common import (Acknowledger, fatal, init_node, load_world_or_exit, lookup_transform,
                                      read_params, tf_inputs)
from uav_explorer.params import Param, Spec, between, non_negative, positive, probability, vector3
from uav_explorer.octomap_merge import MergedInserter
from uav_explorer.srv import BoundingBoxQuery, BoundingBoxQueryResponse, SaveMap, SaveMapResponse

TREE_DEPTH = 16


PARAMS = Spec('octomap_server', [
    # octomap_server's
    Param('resolution', float, '[m] voxel edge', positive),
    Param('frame_id', str, 'the map frame'),
    Param('sensor_model/max_range', float, '[m] beams are inserted up to here (-1: whole beam)'),
    Param('sensor_model/hit', float, 'P(occupied) of a hit', probability),
    Param('sensor_model/miss', float, 'P(occupied) of a pass', probability),
    Param('sensor_model/min', float, 'clamping minimum', probability),
    Param('sensor_model/max', float, 'clamping maximum', probability),
    Param('occupancy_min_z', float, '[m] voxels shown and projected from here (hides the floor)'),
    Param('occupancy_max_z', float, '[m] ... up to here'),
    Param('latch', bool, 'latch the map topics'),
    Param('color_factor', float, 'hue range of the height colouring', positive),
    # ours
    Param('sensor_frame', str, 'the frame whose origin is the sensor'),
    Param('world', str, 'a world name or path whose bounds become the update box (mapping.launch sets it)',
          optional=True),
    Param('bbx_min', list, '[m] only voxels inside the box are updated (unset: the bounds of ~world, else '
          'unbounded)', vector3, optional=True),
    Param('bbx_max', list, '[m] the other corner of that box', vector3, optional=True),
    Param('clear_range', float, '[m] how far a beam without return clears when max_range is -1', positive),
    Param('publish_period', float, '[s] sim time between map publications, at its multiples (0: every scan)',
          non_negative),
    Param('marker_period', float, '[s] sim time between occupied_cells_vis_array publications (a multiple of '
          'publish_period), plus one when the map is saved', positive),
    Param('insert_batch', int, 'scans merged exactly per tree update (1: each scan on its own)', between(1, 255)),
    Param('tf_timeout', float, "[s] wall time to wait for a cloud's sensor transform", non_negative),
    Param('save_timeout', float, '[s] wall time ~save_map waits for the clouds it is asked for', positive),
    Param('lockstep', bool, 'acknowledge each cloud on `processed`'),
])


class OctomapServer:
    """Builds an OctoMap from clouds, as octomap_server does, and publishes and saves it.

    Every cloud is inserted by ray casting from the sensor origin at the cloud's stamp (the
    origin of ~sensor_frame, looked up with tf2): hits mark their voxel occupied and the voxels
    on the way free; points of the cloud's `ret` = 0 (beams that met nothing, see laser_to_cloud)
    and hits beyond sensor_model/max_range clear free space only. Insertions of ~insert_batch
    consecutive scans are merged exactly (uav_explorer.octomap_merge): the map equals inserting
    each scan on its own, at a fraction of the cost; the map is always flushed before it is
    published or saved.

    ROS Parameters: PARAMS above (octomap_server's names first, then ours); the defaults are
        config/octomap_server.yaml's (README, "Parameters").

    Subscribed Topics:
        cloud_in (sensor_msgs/PointCloud2): remapped to laser_to_cloud's `cloud` in mapping.launch.

    Published Topics:
        occupied_cells_vis_array (visualization_msgs/MarkerArray): one CUBE_LIST per tree depth,
            height-coloured; octomap_point_cloud_centers (sensor_msgs/PointCloud2);
        projected_map (nav_msgs/OccupancyGrid); processed (uav_explorer/Processed).

    Services:
        ~save_map (uav_explorer/SaveMap): write a .bt to `path` (temp file + rename), once every
            cloud up to `stamp` is in (waiting up to ~save_timeout); failure returns success false
            with the reason, and the map is kept.
        ~reset (std_srvs/Empty): clear the map.
        ~clear_bbx (uav_explorer/BoundingBoxQuery): set every voxel in the box free.

    Counters (logged, throttled): skipped_clouds (no transform, malformed), nonfinite_points.
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.res = P['resolution']
        self.frame_id = P['frame_id']
        self.sensor_frame = P['sensor_frame']
        self.max_range = P['sensor_model/max_range']
        self.clear_range = P['clear_range']
        self.z_range = (P['occupancy_min_z'], P['occupancy_max_z'])
        self.color_factor = P['color_factor']
        self.publish_period = int(round(P['publish_period'] * 1e9))
        self.marker_period = int(round(P['marker_period'] * 1e9))
        if self.publish_period > 0 and self.marker_period % self.publish_period:
            fatal('~marker_period: must be a multiple of ~publish_period (%g s), got %g s'
                  % (P['publish_period'], P['marker_period']))
        self.tf_timeout = P['tf_timeout']
        bbx = (P['bbx_min'], P['bbx_max'])
        if (bbx[0] is None) != (bbx[1] is None):
            fatal('~bbx_min, ~bbx_max: set both or neither')
        if bbx[0] is None and P['world'] is not None:
            w = load_world_or_exit(P['world'])
            bbx = (w.bounds_min, w.bounds_max)
        self.bbx = None if bbx[0] is None else tuple(np.array(b, dtype=np.float64) for b in bbx)
        self.tree = octomap.OcTree(self.res)
        self.tree.setProbHit(P['sensor_model/hit'])
        self.tree.setProbMiss(P['sensor_model/miss'])
        self.tree.setClampingThresMin(P['sensor_model/min'])
        self.tree.setClampingThresMax(P['sensor_model/max'])
        self.batch = P['insert_batch']
        self.inserter = self._new_inserter()
        # clouds and services run on different threads; the tree is not thread-safe
        self.lock = threading.RLock()
        self.handled = threading.Condition(self.lock)  # notified when a cloud has been handled
        self.handled_ns = -1  # stamp of the newest cloud handled (inserted or skipped)
        self.save_timeout = P['save_timeout']
        self.skipped_clouds = 0
        self.nonfinite_points = 0
        self.latch = latch = P['latch']
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.marker_pub = rospy.Publisher('occupied_cells_vis_array', MarkerArray, queue_size=None, latch=latch)
        self.centers_pub = rospy.Publisher('octomap_point_cloud_centers', PointCloud2, queue_size=None, latch=latch)
        self.map_pub = rospy.Publisher('projected_map', OccupancyGrid, queue_size=None, latch=latch)
        self.sub = rospy.Subscriber('cloud_in', PointCloud2, self.on_cloud, queue_size=None,
                                    tcp_nodelay=True)
        rospy.Service('~save_map', SaveMap, self.on_save)
        rospy.Service('~reset', Empty, self.on_reset)
        rospy.Service('~clear_bbx', BoundingBoxQuery, self.on_clear_bbx)
        self.ack = Acknowledger([self.sub] + tf_inputs(self.listener), enabled=P['lockstep'])

    def _new_inserter(self):
        lo, hi = self.bbx if self.bbx is not None else (None, None)
        return MergedInserter(self.tree, batch=self.batch, max_range=self.max_range, lo=lo, hi=hi)

    def on_cloud(self, msg):
        ns = conversions.stamp_ns(msg.header.stamp)
        try:
            with self.lock:
                self.insert(msg)
                if self.publish_period <= 0 or ns % self.publish_period == 0:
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
        reach = self.max_range if self.max_range > 0 else self.clear_range
        hits, ends, nonfinite = lidar.split_cloud(points, returned, origin, reach)
        if nonfinite:
            self.nonfinite_points += nonfinite
            rospy.logwarn_throttle(10.0, 'octomap_server: %d non-finite points skipped so far' % self.nonfinite_points)
        self.inserter.add_scan(origin, hits, ends)

    def occupied(self):
        """(N, 3) occupied voxel centres at the map resolution (after a flush)."""
        return self.inserter.occupied_centers()  # from the inserter's exact mirror: ms, not a leaf walk

    def listened(self, pub):
        """As octomap_server: build only what somebody listens to (or what is latched)."""
        return self.latch or pub.get_num_connections() > 0

    def publish(self, ns):
        wanted = [self.listened(pub) for pub in (self.marker_pub, self.centers_pub, self.map_pub)]
        wanted[0] = wanted[0] and (self.marker_period <= 0 or ns % self.marker_period == 0)
        if not any(wanted):
            return
        centers = self.occupied()
        shown = self.shown(centers)
        h = conversions.header(ns, self.frame_id)
        if wanted[0]:
            self.marker_pub.publish(self.markers(h, shown))
        if wanted[1]:
            self.centers_pub.publish(conversions.cloud(ns, self.frame_id, centers, np.ones(len(centers), bool)))
        if wanted[2]:
            self.map_pub.publish(self.projected(ns, centers))

    def shown(self, centers):
        """The voxels drawn and projected: those within occupancy_min_z .. occupancy_max_z."""
        zmin, zmax = self.z_range
        return centers[(centers[:, 2] >= zmin) & (centers[:, 2] <= zmax)]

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
        free = np.asarray(self.tree.extractPointCloud()[1]).reshape(-1, 3)
        if self.bbx is not None:
            lo, hi = self.bbx
        else:
            both = np.vstack([centers, free]) if len(free) else centers
            lo, hi = (both.min(axis=0), both.max(axis=0) + self.res) if len(both) else (np.zeros(3), np.ones(3))
        grid = mapviz.project(centers, free, lo, hi, self.res, *self.z_range)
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
        """Writes the map as a .bt file: encoded in memory, written atomically, then read back and
        compared, so a full disk or a short write is a failure with the reason, never a map that
        looks saved."""
        path = os.path.abspath(os.path.expanduser(req.path))
        folder = os.path.dirname(path)
        if not req.path or not os.path.isdir(folder):
            return SaveMapResponse(False, 'cannot save to %r: no such directory %s' % (req.path, folder))
        try:
            data = self.inserter.binary()
        except ValueError as e:
            return SaveMapResponse(False, 'cannot save %s: %s' % (path, e))
        try:
            trial.write_atomic(path, data)
            with open(path, 'rb') as f:
                back = f.read()
            if back != data:
                raise OSError('read back %d bytes of the %d written' % (len(back), len(data)))
        except OSError as e:
            return SaveMapResponse(False, '%scannot save %s (%d bytes): %s' % (trial.disk_full(e), path,
                                                                             len(data), e))
        rospy.loginfo('octomap_server: map saved to %s (%d leaves)', path, self.tree.getNumLeafNodes())
        if self.handled_ns >= 0 and self.listened(self.marker_pub):  # the final map, e.g. for a bag
            self.marker_pub.publish(self.markers(conversions.header(self.handled_ns, self.frame_id),
                                                 self.shown(self.occupied())))
        return SaveMapResponse(True, 'saved %s' % path)

    def on_reset(self, _req):
        with self.lock:
            return self.reset()

    def reset(self):
        self.inserter.clear()
        rospy.loginfo('octomap_server: map reset')
        return EmptyResponse()

    def on_clear_bbx(self, req):
        with self.lock:
            return self.clear_bbx(req)

    def clear_bbx(self, req):
        lo = np.array([req.min.x, req.min.y, req.min.z])
        hi = np.array([req.max.x, req.max.y, req.max.z])
        n = self.inserter.clear_box(lo, hi)
        rospy.loginfo('octomap_server: cleared %d voxels in %s..%s', n, lo.tolist(), hi.tolist())
        return BoundingBoxQueryResponse()


def main():
    init_node('octomap_server')
    OctomapServer()
    rospy.spin()
