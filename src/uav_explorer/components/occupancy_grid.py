"""The `occupancy_grid` component: the paper's two-level grid fed by clouds, with its Region grid and
coverage at every grid period, ROS-free.

Each cloud is ray-cast from the sensor origin at its stamp: hits are occupied, the Cells on the way
free, and beams without return (`ret` = 0) free up to clear_range. Bounds come from the world file.
"""
from uav_explorer.core import lidar
from uav_explorer.core.params import Param, Spec, at_least, between, non_negative, one_of, positive, probability
from uav_explorer.core.status import FRONTIER, OCCUPIED, FREE, STATUS_MASK
from uav_explorer.mapping.grid import OccupancyGrid

PARAMS = Spec('occupancy_grid', [
    Param('world', str, "a world name or path; its bounds are the grid's"),
    Param('brake', str, "the cluttered-world settings: 'auto' (the world's file says), 'true' or 'false'"),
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
          'occupied in the planning mask; 0: only Occupied Cells (cluttered worlds: occupancy_grid_brake.yaml)',
          non_negative),
    Param('known_below', float, "[m] a Region is planned through only if no Cell of its footprint from its centre down "
          "to this far under it is Unknown (the frame and its legs in seen space); 0: off "
          '(cluttered worlds: occupancy_grid_brake.yaml)', non_negative),
    Param('clear_range', float, '[m] how far a beam without return clears', positive),
    Param('grid_period', float, "[s] sim time between Region grid and coverage messages, a multiple of the sim's "
          'sync period', positive),
    Param('marker_period', float, '[s] sim time between region_markers', positive),
    Param('frame_id', str, 'the map frame'),
    Param('sensor_frame', str, 'the frame whose origin is the sensor'),
    Param('tf_timeout', float, "[s] wall time to wait for a cloud's sensor transform", non_negative),
    Param('lockstep', bool, 'acknowledge each cloud on `processed`'),
])


class GridMap:
    """The grid of one trial: clouds in, Region grids and coverage out at multiples of grid_period.

    Raises (from the constructor):
        ValueError: a surface_reach that is not a whole number of Cells, or a bad grid parameter.
    """

    def __init__(self, P, world):
        reach = P['surface_reach'] / P['cell_resolution']
        if abs(reach - round(reach)) > 1e-6:
            raise ValueError('~surface_reach: must be a whole number of Cells (~cell_resolution %g m), got %g m'
                             % (P['cell_resolution'], P['surface_reach']))
        try:
            self.grid = OccupancyGrid(
                world.bounds_min, world.bounds_max, cell_res=P['cell_resolution'],
                region_res=P['region_resolution'], update=P['update'], hit=P['sensor_model/hit'],
                miss=P['sensor_model/miss'], clamp_min=P['sensor_model/min'], clamp_max=P['sensor_model/max'],
                occupied_threshold=P['occupied_threshold'], count_hits=P['counts/hits'],
                count_misses=P['counts/misses'], region_occupied_min=P['region/occupied_min'],
                region_free_fraction=P['region/free_fraction'], keep_obstacles=P['keep_obstacles'],
                surface_reach=int(round(reach)), known_below=P['known_below'])
        except TypeError as e:
            raise ValueError('bad parameter: %s' % e)
        except ValueError as e:
            raise ValueError('bad parameter: %s' % e)
        self.method = P['frontier_method']
        self.radius = P['quadrotor_radius']
        self.margin = P['inflation_margin']
        self.clear_range = P['clear_range']
        self.grid_period = int(round(P['grid_period'] * 1e9))
        self.skipped_points = 0

    def integrate(self, origin, points, returned):
        """One cloud from the sensor origin (3,) [m]. Returns the points skipped (NaN, outside the bounds)."""
        hits, ends, nonfinite = lidar.split_cloud(points, returned, origin, self.clear_range)
        before = self.grid.outside_points
        self.grid.integrate(origin, hits, ends)
        bad = nonfinite + self.grid.outside_points - before
        self.skipped_points += bad
        return bad

    def skip(self, n_points):
        """A cloud that could not be integrated (no sensor transform): its points count as skipped."""
        self.skipped_points += n_points

    def due(self, ns):
        """Whether a Region grid and coverage follow the cloud of stamp ns."""
        return ns % self.grid_period == 0

    def cells(self):
        """The Cell level as a RegionGrid's payload: (states bytes, shape (3,), lower corner (3,), Cell edge)."""
        return self.grid.cell_state().tobytes(), self.grid.cells.shape, self.grid.cells.lo, self.grid.cells.res

    def regions(self):
        """The RegionGrid payload: (data bytes, shape (3,), lower corner (3,), Region edge, data (n,) uint8)."""
        data, shape = self.grid.to_message_arrays(method=self.method, radius=self.radius, margin=self.margin)
        r = self.grid.regions
        return data.tobytes(), shape, r.lo, r.res, data

    def coverage(self, data):
        """The Coverage message's fields for the Region grid payload `data` just made."""
        status = data & STATUS_MASK
        return dict(mesh_coverage=self.grid.mesh_coverage(), cell_coverage=self.grid.cell_coverage(),
                    frontier_regions=int(((data & FRONTIER) > 0).sum()), occupied_regions=int((status == OCCUPIED).sum()),
                    free_regions=int((status == FREE).sum()), scans=self.grid.scans,
                    skipped_points=self.skipped_points)
