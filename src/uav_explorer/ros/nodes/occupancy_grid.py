"""The `occupancy_grid` node: the paper's two-level grid (Cells and Regions), frontiers, coverage.

An adapter of uav_explorer.components.occupancy_grid."""
import rospy
import tf2_ros
from geometry_msgs.msg import Point
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from uav_explorer.components.occupancy_grid import PARAMS, GridMap
from uav_explorer.msg import Coverage, RegionGrid
from uav_explorer.ros import conversions
from uav_explorer.ros.common import (Acknowledger, fatal, init_node, load_world_or_exit, lookup_transform,
                                     read_params, robot_frame, tf_inputs)
from uav_explorer.ros.door import Door, GuardedListener

COLORS = {'occupied': ColorRGBA(0.2, 0.4, 1.0, 0.15), 'frontier': ColorRGBA(1.0, 0.5, 0.0, 0.8),
          'inflated': ColorRGBA(0.8, 0.1, 0.1, 0.08)}
#: cube edge as a fraction of the Region: frontiers as small cubes at the Region centres, so the map
#: behind them stays visible
SCALE = {'occupied': 1.0, 'frontier': 0.3, 'inflated': 1.0}


class OccupancyGridNode:
    """Integrates every cloud into the Cell grid and publishes the Region grid for the planners.

    Each cloud is ray-cast from the sensor origin at its stamp (~sensor_frame via tf2), as
    uav_explorer.components.occupancy_grid.GridMap does it. Bounds come from the world file.

    ROS Parameters: uav_explorer.components.occupancy_grid.PARAMS; the defaults are
        config/occupancy_grid.yaml's, with config/occupancy_grid_brake.yaml in a cluttered world
        (docs/nodes.md).

    Subscribed Topics:
        cloud (sensor_msgs/PointCloud2): from laser_to_cloud.

    Published Topics:
        region_grid (uav_explorer/RegionGrid): status, frontier and inflation bits of every Region.
        cell_grid (uav_explorer/RegionGrid at the Cell resolution, states only): just before each
            region_grid of the same stamp, and only while someone subscribes (a strategy with
            ``needs_cells``: 500 kB a message in the seed room).
        coverage (uav_explorer/Coverage): mesh_coverage and cell_coverage (docs/design.md), counters.
        region_markers (visualization_msgs/MarkerArray): occupied, frontier and inflated Regions.
        processed (uav_explorer/Processed).

    Counters (in `coverage`): scans, skipped_points (NaN, outside the bounds, clouds without a
    transform count all their points).
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.world = load_world_or_exit(P['world'])
        try:
            self.map = GridMap(P, self.world)
        except ValueError as e:
            fatal(str(e))
        self.grid = self.map.grid
        self.marker_period = int(round(P['marker_period'] * 1e9))
        self.frame_id = P['frame_id']
        self.sensor_frame = robot_frame(P['sensor_frame'])
        self.tf_timeout = P['tf_timeout']
        self.next_markers = 0
        self.door = Door()
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = GuardedListener(self.buffer, self.door)
        self.grid_pub = rospy.Publisher('region_grid', RegionGrid, queue_size=None, latch=True, tcp_nodelay=True)
        self.cell_pub = rospy.Publisher('cell_grid', RegionGrid, queue_size=None, tcp_nodelay=True)
        self.coverage_pub = rospy.Publisher('coverage', Coverage, queue_size=None, latch=True)
        self.marker_pub = rospy.Publisher('region_markers', MarkerArray, queue_size=None)
        self.sub = rospy.Subscriber('cloud', PointCloud2, self.on_cloud, queue_size=None,
                                    tcp_nodelay=True)
        self.ack = Acknowledger([self.sub] + tf_inputs(self.listener), enabled=P['lockstep'])

    def on_cloud(self, msg):
        if not self.door.admit(msg, 'cloud', 'laser_to_cloud', msg.header.stamp):
            return  # never acknowledged (see laser_to_cloud)
        ns = conversions.stamp_ns(msg.header.stamp)
        produced = None
        try:
            self.integrate(msg)
            if self.map.due(ns):
                self.publish(ns)
                produced = ns
        finally:
            self.ack.ack(ns, produced_ns=produced)

    def integrate(self, msg):
        try:
            points, returned = conversions.cloud_arrays(msg)
        except ValueError as e:
            rospy.logwarn_throttle(5.0, 'occupancy_grid: malformed cloud skipped: %s' % e)
            return
        try:
            tf = lookup_transform(self.buffer, self.frame_id, self.sensor_frame, msg.header.stamp, self.tf_timeout)
        except tf2_ros.TransformException as e:
            self.map.skip(len(points))
            rospy.logwarn_throttle(5.0, 'occupancy_grid: cloud at %.3f s skipped, no sensor transform: %s'
                                   % (msg.header.stamp.to_sec(), e))
            return
        origin = conversions.transform_to_matrix(tf)[:3, 3]
        if self.map.integrate(origin, points, returned):
            rospy.logwarn_throttle(10.0, 'occupancy_grid: %d points skipped so far (NaN or outside the bounds)'
                                   % self.map.skipped_points)

    def publish(self, ns):
        if self.cell_pub.get_num_connections() > 0:  # a strategy that reads Cells (nbv_planner asks)
            data, (cx, cy, cz), lo, res = self.map.cells()
            self.cell_pub.publish(RegionGrid(header=conversions.header(ns, self.frame_id), origin=Point(*lo),
                                             resolution=res, nx=cx, ny=cy, nz=cz, data=data))
        data, (nx, ny, nz), lo, res, flat = self.map.regions()
        self.grid_pub.publish(RegionGrid(header=conversions.header(ns, self.frame_id), origin=Point(*lo),
                                         resolution=res, nx=nx, ny=ny, nz=nz, data=data))
        self.coverage_pub.publish(Coverage(header=conversions.header(ns, self.frame_id), **self.map.coverage(flat)))
        if ns >= self.next_markers and self.marker_pub.get_num_connections() > 0:
            self.next_markers = ns + self.marker_period
            status = (flat & RegionGrid.STATUS_MASK).reshape(nx, ny, nz)
            front = ((flat & RegionGrid.FRONTIER) > 0).reshape(nx, ny, nz)
            inflated = ((flat & RegionGrid.INFLATED) > 0).reshape(nx, ny, nz)
            self.marker_pub.publish(self.markers(ns, status, front, inflated))

    def markers(self, ns, status, front, inflated):
        out = MarkerArray()
        centers = self.grid.region_centers()
        for i, (name, mask) in enumerate((('occupied', status == RegionGrid.OCCUPIED), ('frontier', front),
                                          ('inflated', inflated))):
            m = Marker(header=conversions.header(ns, self.frame_id), ns=name, id=i, type=Marker.CUBE_LIST,
                       action=Marker.ADD, pose=conversions.pose_msg((0, 0, 0)), color=COLORS[name])
            m.scale.x = m.scale.y = m.scale.z = self.grid.regions.res * SCALE[name]
            m.points = [Point(*c) for c in centers[mask]]
            out.markers.append(m)
        return out


def main():
    init_node('occupancy_grid')
    OccupancyGridNode()
    rospy.spin()
