"""Next-best-view strategies (paper §III-C/D, DESIGN.md §6, §8). numpy only, ROS-free.

Each strategy is a class with ``choose(view) -> goal``: the goal is a (3,) int Region index (a tuple)
or None when the strategy has nothing left to propose. A :class:`View` holds what the planner knows at
the moment of choosing; ``view.costs`` are the path costs from the current Region
(:func:`uav_explorer.astar.costs_from`), so every goal a strategy returns is reachable and ranked by
the length of the path that gets there, not by straight-line distance.

Randomness comes only from the ``numpy.random.Generator`` given at construction: the same seed and the
same sequence of views give the same sequence of goals. Ties (equal path costs) go to the lowest flat
(C-order) Region index.
"""
import dataclasses
import itertools
import logging
import math

import numpy as np

from uav_explorer import astar, waypoints
from uav_explorer.params import Param, non_negative, one_of, positive, probability, at_least
from uav_explorer.registry import register
from uav_explorer.status import FREE, OCCUPIED, UNKNOWN  # noqa: F401

LOG = logging.getLogger(__name__)

@dataclasses.dataclass
class View:
    """What a strategy sees when it chooses.

    Attributes:
        status (np.ndarray): (rx, ry, rz) uint8, UNKNOWN=0, FREE=1, OCCUPIED=2.
        frontier (np.ndarray): (rx, ry, rz) bool, Free Regions next to Unknown ones.
        passable (np.ndarray): (rx, ry, rz) bool, Free and not inflated.
        costs (np.ndarray): (rx, ry, rz) float path costs [m] from ``current``, inf where unreachable.
        current (tuple): (3,) int Region of the quadrotor.
        origin (np.ndarray): (3,) min corner of Region (0, 0, 0) [m].
        res (float): Region edge length [m].
        bounds (tuple or None): (lo (3,), hi (3,)) the world's bounds [m], from its file.
        sensor (uav_explorer.lidar.Sensor or None): the LIDAR's fan, range and mount (once a scan came).
        cells (CellMap or None): the 0.1 m Cell map, for a strategy whose class says ``needs_cells = True``.
        pose (tuple or None): (position (3,) [m], yaw [rad]) of the quadrotor at this grid.
    """
    status: np.ndarray
    frontier: np.ndarray
    passable: np.ndarray
    costs: np.ndarray
    current: tuple
    origin: np.ndarray
    res: float
    bounds: tuple = None
    sensor: object = None
    cells: object = None
    pose: tuple = None


@dataclasses.dataclass
class CellMap:
    """The Cell-level map of occupancy_grid (its `cell_grid` topic).

    Attributes:
        states (np.ndarray): (nx, ny, nz) uint8 UNKNOWN / FREE / OCCUPIED per Cell.
        origin (np.ndarray): (3,) min corner of Cell (0, 0, 0) [m].
        res (float): Cell edge [m].
    """
    states: np.ndarray
    origin: np.ndarray
    res: float


def make_view(status, frontier, passable, current, origin, res, allow=None, **extra):
    """A :class:`View` whose ``costs`` come from :func:`astar.costs_from` at ``current``.

    Args are the :class:`View` fields; ``allow`` ((rx, ry, rz) bool or None) are extra traversable
    Regions as in A*; ``extra`` holds the optional fields (bounds, sensor, cells, pose). Returns: View.
    """
    current = tuple(int(v) for v in current)
    costs = astar.costs_from(passable, current, res, allow=allow)
    return View(status=status, frontier=frontier, passable=passable, costs=costs, current=current,
                origin=np.asarray(origin, dtype=np.float64), res=float(res), **extra)


def _inside(region, shape):
    return len(region) == 3 and all(0 <= v < n for v, n in zip(region, shape))


def _flat(view, mask):
    """Flat indices (C order, ascending) of the Regions in mask that are reachable, minus current."""
    mask = mask & np.isfinite(view.costs)
    current = tuple(int(v) for v in view.current)
    if _inside(current, mask.shape):
        mask[current] = False
    return np.flatnonzero(mask)


def _region(view, flat_index):
    return tuple(int(v) for v in np.unravel_index(int(flat_index), view.costs.shape))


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
        if not _inside(region, shape):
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
            LOG.info('predefined: skipping waypoint %d %s (Region %s): %s', self.index,
                     np.round(point, 2).tolist(), region, reason)
            self._advance()
        LOG.warning('predefined: no usable waypoint among %d', len(self.waypoints))
        return None


@register('random_walk')
class RandomWalk:
    """The random baseline: a Region drawn uniformly from the reachable passable ones (not current).

    Args:
        rng (np.random.Generator): the only source of randomness.
    """

    @classmethod
    def from_params(cls, params, rng, world):
        return cls(rng)

    def __init__(self, rng):
        self.rng = rng

    def choose(self, view):
        """Returns a uniformly drawn reachable passable Region, or None if there is none."""
        cand = _flat(view, np.asarray(view.passable, dtype=bool).copy())
        if cand.size == 0:
            return None
        return _region(view, cand[self.rng.integers(cand.size)])


@register('frontier')
class Frontier:
    """Yamauchi's frontier exploration with the paper's distance preference.

    Among reachable frontier Regions, those at a path cost >= ``min_distance`` are preferred (flying
    to a frontier next to the quadrotor reveals little); the one with the lowest score (path cost)
    in that band wins; if the band is empty, the nearest frontier overall.

    With a horizontal 2-D LIDAR a frontier whose Unknown neighbours are above or below it is not
    cleared by flying there, and pure Yamauchi then returns to it forever. With ``skip_visited``
    (our addition; off gives the paper's rule) frontier Regions the quadrotor has already stood in
    (its Region at every ``choose``) are dropped; when only such Regions are left, no frontier is
    worth flying to: ``choose`` returns None and the planner falls back to a random walk (and comes
    back to frontiers as soon as fresh ones appear). Returning to them instead kept a 570 s trial
    circling a handful of unresolvable frontiers for 500 s.

    A goal counts as reached within the planner's arrival tolerance (0.3 m), so the quadrotor can
    arrive at a frontier from the Region beside it and never stand in it: on office/frontier_random/2
    it then flew between two such frontiers, (0.75, 7.75, 2.25) and (0.75, 6.25, 2.25), arriving
    0.27 m short of each from x = 1.02, for the last 370 s of the trial. With ``visit_radius`` > 0
    the Regions whose centres are that near the quadrotor are visited too (the cluttered-world
    setting sets the arrival tolerance; 0, the default, is the rule docs/reproduction was recorded with).

    Args:
        min_distance (float): start of the preferred band [m] of path cost.
        skip_visited (bool): drop frontiers already visited (see above).
        visit_radius (float): [m] Regions whose centres are this near the quadrotor count as visited
            too (needs ``view.pose``); 0: only the Region it stands in.
    """

    PARAMS = [Param('min_distance', float, '[m] start of the preferred band of path cost', non_negative),
              Param('visit_radius', float, '[m] frontier Regions whose centres come this near the quadrotor count '
                    'as visited; 0: only the one it stands in (brake:=true: the arrival tolerance)', non_negative)]

    @classmethod
    def from_params(cls, params, rng, world):
        return cls(min_distance=params['min_distance'], visit_radius=params['visit_radius'])

    def __init__(self, min_distance=1.5, skip_visited=True, visit_radius=0.0):
        self.min_distance = float(min_distance)
        self.skip_visited = bool(skip_visited)
        self.visit_radius = float(visit_radius)
        self.visited = set()

    def visit(self, view):
        """Adds the Region the quadrotor stands in, and with visit_radius those whose centres are that
        near its position, to the visited set."""
        self.visited.add(tuple(int(v) for v in view.current))
        if self.visit_radius > 0 and view.pose is not None:
            p = np.asarray(view.pose[0], dtype=np.float64)
            origin = np.asarray(view.origin, dtype=np.float64)
            reach = int(math.ceil(self.visit_radius / view.res))
            base = np.floor((p - origin) / view.res).astype(np.int64)
            for d in itertools.product(range(-reach, reach + 1), repeat=3):
                r = base + np.array(d)
                if np.linalg.norm(origin + (r + 0.5) * view.res - p) <= self.visit_radius:
                    self.visited.add(tuple(int(v) for v in r))

    def candidates(self, view):
        """(K,) flat indices of the reachable frontier Regions (not visited, with skip_visited)."""
        self.visit(view)
        mask = np.asarray(view.frontier, dtype=bool) & np.asarray(view.passable, dtype=bool)
        cand = _flat(view, mask)
        shape = view.costs.shape
        seen = [r for r in self.visited if _inside(r, shape)]
        if self.skip_visited and seen and cand.size:
            seen = np.ravel_multi_index(np.array(seen).T, shape)
            cand = cand[~np.isin(cand, seen)]
        return cand

    def pick(self, view, cand, scores):
        """The candidate with the lowest score in the preferred band (band on true path cost).

        Args:
            view (View): as in :meth:`choose`.
            cand (np.ndarray): (K,) flat Region indices.
            scores (np.ndarray): (K,) selection scores [m] (path costs, possibly noisy).

        Returns:
            tuple or None: the chosen Region.
        """
        if cand.size == 0:
            return None
        cost = view.costs.ravel()[cand]
        band = cost >= self.min_distance
        if band.any():
            cand, scores = cand[band], scores[band]
        return _region(view, cand[int(np.argmin(scores))])

    def choose(self, view):
        """Returns the chosen frontier Region, or None if no frontier is reachable."""
        cand = self.candidates(view)
        return self.pick(view, cand, view.costs.ravel()[cand])


@register('frontier_random')
class FrontierRandom(Frontier):
    """Frontier exploration with randomness, in the paper's and in the seed code's sense.

    ``mode='gaussian'`` (the paper's text): N(0, sigma) noise [m] is added to each candidate's path
    cost before the lowest is taken; the preferred band is still decided on the true cost. sigma=0
    gives exactly :class:`Frontier`. ``mode='seed_code'`` (what the seed code did, DESIGN.md §8): with
    probability ``p_random`` a :class:`RandomWalk` goal instead of the frontier goal.

    Args:
        rng (np.random.Generator): the only source of randomness.
        min_distance (float): [m], as in :class:`Frontier`.
        sigma (float): noise standard deviation [m] ('gaussian').
        mode (str): 'gaussian' or 'seed_code'.
        p_random (float): probability of a random-walk step ('seed_code'), 0..1.
        skip_visited (bool): as in :class:`Frontier`.
    """

    MODES = ('gaussian', 'seed_code')
    PARAMS = Frontier.PARAMS + [
        Param('sigma', float, '[m] Gaussian noise on the frontier scores (gaussian mode)', non_negative),
        Param('mode', str, "'gaussian' (the paper's text) or 'seed_code' (random-walk steps)", one_of(*MODES)),
        Param('p_random', float, 'probability of a random-walk step (seed_code mode)', probability),
    ]

    @classmethod
    def from_params(cls, params, rng, world):
        return cls(rng, min_distance=params['min_distance'], sigma=params['sigma'], mode=params['mode'],
                   p_random=params['p_random'], visit_radius=params['visit_radius'])

    def __init__(self, rng, min_distance=1.5, sigma=1.0, mode='gaussian', p_random=0.3, skip_visited=True,
                 visit_radius=0.0):
        super().__init__(min_distance, skip_visited, visit_radius)
        if mode not in self.MODES:
            raise ValueError('frontier_random mode %r: expected one of %s' % (mode, ', '.join(self.MODES)))
        if sigma < 0 or not 0 <= p_random <= 1:
            raise ValueError('frontier_random needs sigma >= 0 and 0 <= p_random <= 1 (got %r, %r)'
                             % (sigma, p_random))
        self.rng = rng
        self.sigma = float(sigma)
        self.mode = mode
        self.p_random = float(p_random)
        self.random_walk = RandomWalk(rng)
        self.random_steps = 0  # how many goals came from the random walk ('seed_code')

    def choose(self, view):
        """Returns the chosen Region, or None if nothing is reachable."""
        if self.mode == 'seed_code':
            if self.rng.random() < self.p_random:
                self.random_steps += 1
                self.visit(view)
                return self.random_walk.choose(view)
            return super().choose(view)
        cand = self.candidates(view)
        scores = view.costs.ravel()[cand]
        if self.sigma > 0 and cand.size:
            scores = scores + self.rng.normal(0.0, self.sigma, cand.size)
        return self.pick(view, cand, scores)
