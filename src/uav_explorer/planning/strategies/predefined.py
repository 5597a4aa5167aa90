"""``predefined``: the paper's non-autonomous baseline (paper §III-C): a fixed list of waypoints, flown
in order, then again. numpy only, ROS-free."""
import logging

import numpy as np

from uav_explorer.core.params import Param, at_least, one_of, positive
from uav_explorer.planning import astar
from uav_explorer.planning.registry import register
from uav_explorer.planning.strategies import waypoints
from uav_explorer.planning.view import inside

LOG = logging.getLogger(__name__)


@register('predefined')
class Predefined:
    """The paper's non-autonomous baseline: fly a fixed list of waypoints in order, then loop.

    The current waypoint is kept until the quadrotor stands in its Region, so calling ``choose``
    more often than once per reached goal does not skip waypoints. Waypoints outside the grid, not
    passable or not reachable right now are skipped with a logged reason.

    Args:
        waypoints (array-like): (N, 3) world points [m], e.g. from
            :func:`circle_waypoints` or :func:`seed_code_waypoints`.
    """

    PARAMS = [
        Param('pattern', str, "'circle' (rings round the world's targets) or 'seed_code' (the seed code's 28 "
              'waypoints)', one_of('circle', 'seed_code')),
        Param('radius', float, '[m] of the circle (unset: chosen from the world)', positive, optional=True),
        Param('altitudes', list, '[m] heights of the circle (unset: chosen from the world)', optional=True),
        Param('n_points', int, 'waypoints per circle (unset: chosen from the world)', at_least(3), optional=True),
    ]

    @classmethod
    def from_params(cls, params, rng, world):
        """The circle round the world's targets inside its bounds, or the seed code's waypoints."""
        if params['pattern'] == 'seed_code':
            return cls(waypoints.seed_code_waypoints())
        extra = {k: params[k] for k in ('radius', 'altitudes', 'n_points') if params.get(k) is not None}
        return cls(waypoints.circle_waypoints(targets=[s.aabb() for s in world.surfaces() if s.target],
                                              bounds_lo=world.bounds_min, bounds_hi=world.bounds_max, **extra))

    def __init__(self, waypoints):
        self.waypoints = np.asarray(waypoints, dtype=np.float64).reshape(-1, 3)
        if len(self.waypoints) == 0:
            raise ValueError('Predefined needs at least one waypoint')
        self.index = 0
        self.laps = 0

    def _advance(self):
        self.index += 1
        if self.index == len(self.waypoints):
            self.index = 0
            self.laps += 1

    def _reason(self, view, region):
        shape = view.passable.shape
        if not inside(region, shape):
            return 'outside the grid %s' % (shape,)
        if not view.passable[region]:
            return 'not passable (status %d)' % view.status[region]
        if not np.isfinite(view.costs[region]):
            return 'not reachable from Region %s' % (view.current,)
        return ''

    def choose(self, view):
        """Returns the current waypoint's Region, or None when no waypoint is usable."""
        for _ in range(len(self.waypoints) + 1):
            point = self.waypoints[self.index]
            region = astar.point_to_region(point, view.origin, view.res)
            if region == tuple(view.current):
                self._advance()  # reached
                continue
            reason = self._reason(view, region)
            if not reason:
                return region
            LOG.info('skipping waypoint %d %s (Region %s): %s', self.index,
                     np.round(point, 2).tolist(), region, reason)
            self._advance()
        LOG.warning('no usable waypoint among %d', len(self.waypoints))
        return None
