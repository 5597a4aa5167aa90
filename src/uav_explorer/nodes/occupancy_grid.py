"""The `occupancy_grid` node: the paper's two-level grid (Cells and Regions), frontiers, coverage."""
import rospy
import tf2_ros
from geometry_msgs.msg import Point
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from uav_explorer import conversions, lidar
from uav_explorer.grid import OccupancyGrid
from uav_explorer.msg import Coverage, RegionGrid
from uav_explorer.nodes.common import (Acknowledger, fatal, init_node, load_world_or_exit, lookup_transform,
                                      read_params, tf_inputs)
from uav_explorer.params import Param, Spec, at_least, between, non_negative, one_of, positive, probability

COLORS = {'occupied': ColorRGBA(0.2, 0.4, 1.0, 0.15), 'frontier': ColorRGBA(1.0, 0.5, 0.0, 0.8),
          'inflated': ColorRGBA(0.8, 0.1, 0.1, 0.08)}
#: cube edge as a fraction of the Region: frontiers as small cubes at the Region centres, so the map
#: behind them stays visible
SCALE = {'occupied': 1.0, 'frontier': 0.3, 'inflated': 1.0}


PARAMS = Spec('occupancy_grid', [
    Param('world', str, "a world name or path; its bounds are the grid's"),
    Param('cell_resolution', float, '[m] Cell edge', positive),
    Param('region_resolution', float, '[m] Region edge (the quadrotor\'s size), a multiple of the Cell edge',
          positive),
    Param('update', str, "'logodds' (Bayesian) or 'counts' (the paper's thresholds)", one_of('logodds', 'counts')),
    Param('sensor_model/hit', float, 'P(occupied) of a hit (logodds)', probability),
    Param('sensor_model/miss', float, 'P(occupied) of a pass (logodds)', probability),
    Param('sensor_model/min', float, 'clamping minimum (logodds)', probability),
    Param('sensor_model/max', float, 'clamping maximum (logodds)', probability),
    Param('occupied_threshold', float, 'a Cell is occupied above this probability', probability),
    Param('counts/hits', int, 'hits that make a Cell occupied (counts)', at_least(1)),
    Param('counts/misses', int, 'passes that make a Cell free (counts)', at_least(1)),
    Param('region/occupied_min', int, 'a Region is Occupied with at least this many occupied Cells', at_least(1)),
    Param('region/free_fraction', float, '... else Free with at least this fraction of free Cells',
          between(0.0, 1.0)),
    Param('frontier_method', str, "'canny' (the paper's, per z-slice with OpenCV) or 'neighbour'",
          one_of('canny', 'neighbour')),
    Param('quadrotor_radius', float, '[m] occupied space is inflated by it for planning', non_negative),
    Param('inflation_margin', float, '[m] tracking-error allowance added to the radius', non_negative),
    Param('keep_obstacles', bool, 'a Region once Occupied stays out of the planning mask (not of coverage)'),
    Param('surface_reach', float, '[m] Unknown Cells this near an Occupied one (Chebyshev, whole Cells) count as '
          'occupied in the planning mask; 0: only Occupied Cells (brake:=true loads occupancy_grid_brake.yaml)',
          non_negative),
    Param('clear_range', float, '[m] how far a beam without return clears', positive),
    Param('grid_period', float, "[s] sim time between Region grid and coverage messages, a multiple of the sim's "
          'sync period', positive),
    Param('marker_period', float, '[s] sim time between region_markers', positive),
    Param('frame_id', str, 'the map frame'),
    Param('sensor_frame', str, 'the frame whose origin is the sensor'),
    Param('tf_timeout', float, "[s] wall time to wait for a cloud's sensor transform", non_negative),
    Param('lockstep', bool, 'acknowledge each cloud on `processed`'),
])


class OccupancyGridNode:
    """Integrates every cloud into the Cell grid and publishes the Region grid for the planners.

    Each cloud is ray-cast from the sensor origin at its stamp (~sensor_frame via tf2): hits are
    occupied, the Cells on the way free, and beams without return (the cloud's `ret` = 0) free up
    to ~clear_range. Bounds come from the world file.

    ROS Parameters: PARAMS above; the defaults are config/occupancy_grid.yaml's (README, "Parameters").

    Subscribed Topics:
        cloud (sensor_msgs/PointCloud2): from laser_to_cloud.

    Published Topics:
        region_grid (uav_explorer/RegionGrid): status, frontier and inflation bits of every Region.
        cell_grid (uav_explorer/RegionGrid at the Cell resolution, states only): just before each
            region_grid of the same stamp, and only while someone subscribes (a strategy with
            ``needs_cells``: 500 kB a message in the seed room).
        coverage (uav_explorer/Coverage): mesh_coverage and cell_coverage (DESIGN.md §5), counters.
        region_markers (visualization_msgs/MarkerArray): occupied, frontier and inflated Regions.
        processed (uav_explorer/Processed).

    Counters (in `coverage`): scans, skipped_points (NaN, outside the bounds, clouds without a
    transform count all their points).
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.world = load_world_or_exit(P['world'])
        reach = P['surface_reach'] / P['cell_resolution']
        if abs(reach - round(reach)) > 1e-6:
            fatal('~surface_reach: must be a whole number of Cells (~cell_resolution %g m), got %g m'
                  % (P['cell_resolution'], P['surface_reach']))
        try:
            self.grid = OccupancyGrid(
                self.world.bounds_min, self.world.bounds_max, cell_res=P['cell_resolution'],
                region_res=P['region_resolution'], update=P['update'], hit=P['sensor_model/hit'],
                miss=P['sensor_model/miss'], clamp_min=P['sensor_model/min'], clamp_max=P['sensor_model/max'],
                occupied_threshold=P['occupied_threshold'], count_hits=P['counts/hits'],
                count_misses=P['counts/misses'], region_occupied_min=P['region/occupied_min'],
                region_free_fraction=P['region/free_fraction'], keep_obstacles=P['keep_obstacles'],
                surface_reach=int(round(reach)))
        except (ValueError, TypeError) as e:
            fatal('bad parameter: %s' % e)
        self.method = P['frontier_method']
        self.radius = P['quadrotor_radius']
        self.margin = P['inflation_margin']
        self.clear_range = P['clear_range']
        self.grid_period = int(round(P['grid_period'] * 1e9))
        self.marker_period = int(round(P['marker_period'] * 1e9))
        self.frame_id = P['frame_id']
        self.sensor_frame = P['sensor_frame']
        self.tf_timeout = P['tf_timeout']
        self.skipped_points = 0
        self.next_markers = 0
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.grid_pub = rospy.Publisher('region_grid', RegionGrid, queue_size=None, latch=True, tcp_nodelay=True)
        self.cell_pub = rospy.Publisher('cell_grid', RegionGrid, queue_size=None, tcp_nodelay=True)
        self.coverage_pub = rospy.Publisher('coverage', Coverage, queue_size=None, latch=True)
        self.marker_pub = rospy.Publisher('region_markers', MarkerArray, queue_size=None)
        self.sub = rospy.Subscriber('cloud', PointCloud2, self.on_cloud, queue_size=None,
                                    tcp_nodelay=True)
        self.ack = Acknowledger([self.sub] + tf_inputs(self.listener), enabled=P['lockstep'])

    def on_cloud(self, msg):
        ns = conversions.stamp_ns(msg.header.stamp)
        produced = None
        try:
            self.integrate(msg)
            if ns % self.grid_period == 0:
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
            self.skipped_points += len(points)
            rospy.logwarn_throttle(5.0, 'occupancy_grid: cloud at %.3f s skipped, no sensor transform: %s'
                                   % (msg.header.stamp.to_sec(), e))
            return
        origin = conversions.transform_to_matrix(tf)[:3, 3]
        hits, ends, nonfinite = lidar.split_cloud(points, returned, origin, self.clear_range)
        before = self.grid.outside_points
        self.grid.integrate(origin, hits, ends)
        bad = nonfinite + self.grid.outside_points - before
        if bad:
            self.skipped_points += bad
            rospy.logwarn_throttle(10.0, 'occupancy_grid: %d points skipped so far (NaN or outside the bounds)'
                                   % self.skipped_points)

    def publish(self, ns):
        if self.cell_pub.get_num_connections() > 0:  # a strategy that reads Cells (nbv_planner asks)
            cells, (cx, cy, cz) = self.grid.cell_state(), self.grid.cells.shape
            self.cell_pub.publish(RegionGrid(header=conversions.header(ns, self.frame_id),
                                             origin=Point(*self.grid.cells.lo), resolution=self.grid.cells.res,
                                             nx=cx, ny=cy, nz=cz, data=cells.tobytes()))
        data, (nx, ny, nz) = self.grid.to_message_arrays(method=self.method, radius=self.radius, margin=self.margin)
        status = (data & RegionGrid.STATUS_MASK).reshape(nx, ny, nz)
        front = ((data & RegionGrid.FRONTIER) > 0).reshape(nx, ny, nz)
        inflated = ((data & RegionGrid.INFLATED) > 0).reshape(nx, ny, nz)
        regions = self.grid.regions
        self.grid_pub.publish(RegionGrid(header=conversions.header(ns, self.frame_id), origin=Point(*regions.lo),
                                         resolution=regions.res, nx=nx, ny=ny, nz=nz, data=data.tobytes()))
        self.coverage_pub.publish(Coverage(
            header=conversions.header(ns, self.frame_id), mesh_coverage=self.grid.mesh_coverage(),
            cell_coverage=self.grid.cell_coverage(), frontier_regions=int(front.sum()),
            occupied_regions=int((status == RegionGrid.OCCUPIED).sum()),
            free_regions=int((status == RegionGrid.FREE).sum()), scans=self.grid.scans,
            skipped_points=self.skipped_points))
        if ns >= self.next_markers and self.marker_pub.get_num_connections() > 0:
            self.next_markers = ns + self.marker_period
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
