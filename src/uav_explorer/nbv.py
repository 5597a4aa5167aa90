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
import logging

import numpy as np

from uav_explorer import astar
from uav_explorer.status import FREE, OCCUPIED, UNKNOWN  # noqa: F401

LOG = logging.getLogger(__name__)

#: Strategy names accepted by :func:`make_strategy` (the launch file's ``strategy`` argument).
STRATEGIES = ('predefined', 'random_walk', 'frontier', 'frontier_random')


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
    """
    status: np.ndarray
    frontier: np.ndarray
    passable: np.ndarray
    costs: np.ndarray
    current: tuple
    origin: np.ndarray
    res: float


def make_view(status, frontier, passable, current, origin, res, allow=None):
    """A :class:`View` whose ``costs`` come from :func:`astar.costs_from` at ``current``.

    Args are the :class:`View` fields; ``allow`` ((rx, ry, rz) bool or None) are extra traversable
    Regions as in A*. Returns: View.
    """
    current = tuple(int(v) for v in current)
    costs = astar.costs_from(passable, current, res, allow=allow)
    return View(status=status, frontier=frontier, passable=passable, costs=costs, current=current,
                origin=np.asarray(origin, dtype=np.float64), res=float(res))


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


class Predefined:
    """The paper's non-autonomous baseline: fly a fixed list of waypoints in order, then loop.

    The current waypoint is kept until the quadrotor stands in its Region, so calling ``choose``
    more often than once per reached goal does not skip waypoints. Waypoints outside the grid, not
    passable or not reachable right now are skipped with a logged reason.

    Args:
        waypoints (array-like): (N, 3) world points [m], e.g. from
            :func:`circle_waypoints` or :func:`seed_code_waypoints`.
    """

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


#: A duck's world-frame footprint half-size (x, y) and height [m] (DESIGN.md §3, rpy [1.5708, 0, 0]).
DUCK_HALF_XY, DUCK_HEIGHT = (0.825, 0.575), 1.54


def duck_box(x, y):
    """The axis-aligned box (lo (3,), hi (3,)) [m] of a duck standing at (x, y) on the floor."""
    return (np.array([x - DUCK_HALF_XY[0], y - DUCK_HALF_XY[1], 0.0]),
            np.array([x + DUCK_HALF_XY[0], y + DUCK_HALF_XY[1], DUCK_HEIGHT]))


#: The targets of config/worlds/single_target.yaml and multiple_targets.yaml.
SINGLE_TARGET = [duck_box(5, 5)]
MULTIPLE_TARGETS = [duck_box(5, 5), duck_box(5, 8), duck_box(8, 5)]


def circle_waypoints(centre_xy=None, radius=None, altitudes=(1.0, 2.0), n_points=16, bounds_lo=(0, 0, 0),
                     bounds_hi=(10, 10, 5), wall_clearance=1.0, targets=None, target_clearance=0.75,
                     vertical_clearance=0.25, start_angle=0.0):
    """The paper's predefined path: one ring of n_points per altitude around the target(s).

    centre_xy defaults to the centroid of the targets' footprints (the bounds' centre without
    targets). radius defaults to the middle of [r_min, r_max]: r_max keeps ``wall_clearance`` from
    the bounds' x/y edges (the walls); r_min encloses every target that reaches up to a ring
    (top + vertical_clearance > altitude) with ``target_clearance`` to its footprint. If no ring fits
    (r_min > r_max), the radius is r_max and, at the altitudes a target reaches, waypoints closer
    than target_clearance to its footprint are dropped: the ring is flown where it is clear and the
    planner's A* takes the quadrotor around the target between the kept waypoints.

    Defaults (Regions of 0.5 m snap the altitudes 1.0 / 2.0 m to the Region centres 1.25 / 2.25 m):

    - single_target (duck at (5, 5)): centre (5, 5), r_min = 1.006 + 0.75, r_max = 5 - 1 = 4,
      radius 2.88 m, 2 x 16 waypoints, the ring 1.9 m clear of the duck and >= 1 m of the walls.
    - multiple_targets (ducks at (5, 5), (5, 8), (8, 5)): centre (6, 6), r_min = 3.98 > r_max = 3,
      so radius 3.0 m; the z=1 ring passes through the ducks at (5, 8) and (8, 5) and keeps 9 of its
      16 waypoints (those >= 0.75 m from both); the z=2 ring flies above the ducks (1.54 m + 0.25 m
      < 2 m) and keeps all 16. No centre/radius gives a low ring clear of all three in this room.

    Args:
        centre_xy (array-like or None): (2,) ring centre [m].
        radius (float or None): ring radius [m].
        altitudes (sequence): ring heights [m], flown in this order.
        n_points (int): waypoints per ring.
        bounds_lo, bounds_hi (array-like): (3,) the map volume [m]; its x/y edges are the walls.
        wall_clearance (float): minimum distance of the ring from the walls [m].
        targets (sequence or None): (lo (3,), hi (3,)) axis-aligned boxes [m] of the targets, e.g.
            ``Surface.aabb()`` of a world's targets or :data:`SINGLE_TARGET`.
        target_clearance (float): minimum xy distance of a waypoint from a target's footprint [m].
        vertical_clearance (float): a ring at z clears a target of height h if z >= h + this [m].
        start_angle (float): angle of each ring's first waypoint about the centre [rad].

    Returns:
        np.ndarray: (N, 3) waypoints [m], ring after ring.

    Raises:
        ValueError: the centre is closer than wall_clearance to a wall, or no waypoint is left.
    """
    lo, hi = np.asarray(bounds_lo, dtype=np.float64), np.asarray(bounds_hi, dtype=np.float64)
    boxes = np.array([np.concatenate([np.ravel(a), np.ravel(b)])
                      for a, b in ([] if targets is None else targets)]).reshape(-1, 6)
    if centre_xy is None:
        centre_xy = ((boxes[:, :2] + boxes[:, 3:5]) / 2).mean(axis=0) if len(boxes) else (lo[:2] + hi[:2]) / 2
    c = np.asarray(centre_xy, dtype=np.float64)
    r_max = min(np.min(c - lo[:2]), np.min(hi[:2] - c)) - wall_clearance
    if r_max <= 0:
        raise ValueError('circle centre %s is within wall_clearance %.2f m of a wall' % (c.tolist(), wall_clearance))
    reaching = boxes[boxes[:, 5] + vertical_clearance > min(altitudes)] if len(boxes) else boxes
    far = np.maximum(np.abs(reaching[:, :2] - c), np.abs(reaching[:, 3:5] - c))  # farthest corner
    r_min = float(np.max(np.hypot(far[:, 0], far[:, 1]))) + target_clearance if len(reaching) else 0.0
    if radius is None:
        radius = (r_min + r_max) / 2 if r_min <= r_max else r_max
        if r_min > r_max:
            LOG.info('circle: no ring of r <= %.2f m encloses the targets (needs %.2f m); low rings '
                     'drop the waypoints next to a target', r_max, r_min)
    angles = start_angle + 2 * np.pi * np.arange(n_points) / n_points
    ring = c + radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    points = []
    for z in altitudes:
        keep = np.ones(n_points, dtype=bool)
        for b in boxes[boxes[:, 5] + vertical_clearance > z] if len(boxes) else ():
            gap = np.maximum(np.maximum(b[:2] - ring, ring - b[3:5]), 0.0)  # point-to-footprint
            keep &= np.hypot(gap[:, 0], gap[:, 1]) >= target_clearance
        if not keep.all():
            LOG.info('circle: ring at z=%.2f m keeps %d of %d waypoints (clear of targets)', z, keep.sum(), n_points)
        points.extend([x, y, z] for x, y in ring[keep])
    if not points:
        raise ValueError('circle: every waypoint is within target_clearance of a target')
    return np.array(points, dtype=np.float64)


def seed_code_waypoints():
    """The seed code's 28 waypoints for the 10 x 10 m room, as reconstructed (DESIGN.md §8).

    A reconstruction in the spirit of the seed (whose code we do not have): 14 waypoints on a square
    at z=1 m (corners (1.5, 1.5) .. (8.5, 8.5), 1 m inside the walls; 4, 3, 4, 3 segments per side),
    then 14 on an inner pattern at z=2 m: a 4 m square (3, 3) .. (7, 7), corners and side midpoints,
    and an X over the duck at (5, 5).

    Returns:
        np.ndarray: (28, 3) waypoints [m].
    """
    a, b = 1.5, 8.5
    square = ([(a + (b - a) * t / 4, a) for t in range(4)] + [(b, a + (b - a) * t / 3) for t in range(3)]
              + [(b - (b - a) * t / 4, b) for t in range(4)] + [(a, b - (b - a) * t / 3) for t in range(3)])
    inner = [(3, 3), (5, 3), (7, 3), (7, 5), (7, 7), (5, 7), (3, 7), (3, 5),
             (4, 4), (5, 5), (6, 6), (6, 4), (5, 5), (4, 6)]
    return np.array([(x, y, 1.0) for x, y in square] + [(x, y, 2.0) for x, y in inner], dtype=np.float64)


class RandomWalk:
    """The random baseline: a Region drawn uniformly from the reachable passable ones (not current).

    Args:
        rng (np.random.Generator): the only source of randomness.
    """

    def __init__(self, rng):
        self.rng = rng

    def choose(self, view):
        """Returns a uniformly drawn reachable passable Region, or None if there is none."""
        cand = _flat(view, np.asarray(view.passable, dtype=bool).copy())
        if cand.size == 0:
            return None
        return _region(view, cand[self.rng.integers(cand.size)])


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

    Args:
        min_distance (float): start of the preferred band [m] of path cost.
        skip_visited (bool): drop frontiers already visited (see above).
    """

    def __init__(self, min_distance=1.5, skip_visited=True):
        self.min_distance = float(min_distance)
        self.skip_visited = bool(skip_visited)
        self.visited = set()

    def candidates(self, view):
        """(K,) flat indices of the reachable frontier Regions (not visited, with skip_visited)."""
        self.visited.add(tuple(int(v) for v in view.current))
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

    def __init__(self, rng, min_distance=1.5, sigma=1.0, mode='gaussian', p_random=0.3, skip_visited=True):
        super().__init__(min_distance, skip_visited)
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
                self.visited.add(tuple(int(v) for v in view.current))
                return self.random_walk.choose(view)
            return super().choose(view)
        cand = self.candidates(view)
        scores = view.costs.ravel()[cand]
        if self.sigma > 0 and cand.size:
            scores = scores + self.rng.normal(0.0, self.sigma, cand.size)
        return self.pick(view, cand, scores)


def make_strategy(name, rng, **params):
    """A strategy by name, as the node's ``~strategy`` parameter says.

    Args:
        name (str): one of :data:`STRATEGIES`.
        rng (np.random.Generator): seeded by the node's ``~seed``.
        **params: the strategy's keyword arguments. ``predefined`` takes ``waypoints`` ((N, 3) [m]),
            or ``pattern='seed_code'`` for :func:`seed_code_waypoints`, or else the keyword arguments
            of :func:`circle_waypoints` (default: the single-duck room).

    Returns:
        object: a strategy with ``choose(view)``.

    Raises:
        ValueError: unknown name (the message lists the valid ones) or bad parameters.
    """
    if name == 'predefined':
        if 'waypoints' not in params:
            pattern = params.pop('pattern', 'circle')
            if pattern not in ('circle', 'seed_code'):
                raise ValueError("predefined pattern %r: expected 'circle' or 'seed_code'" % pattern)
            if pattern == 'seed_code':
                params = dict(waypoints=seed_code_waypoints(), **params)
            else:
                params = {'waypoints': _build(name, circle_waypoints, **dict({'targets': SINGLE_TARGET}, **params))}
        return _build(name, Predefined, **params)
    if name == 'random_walk':
        return _build(name, RandomWalk, rng, **params)
    if name == 'frontier':
        return _build(name, Frontier, **params)
    if name == 'frontier_random':
        return _build(name, FrontierRandom, rng, **params)
    raise ValueError('unknown strategy %r: expected one of %s' % (name, ', '.join(STRATEGIES)))


def _build(name, cls, *args, **params):
    try:
        return cls(*args, **params)
    except TypeError as e:
        raise ValueError('strategy %r: bad parameters %s: %s' % (name, sorted(params), e)) from None
