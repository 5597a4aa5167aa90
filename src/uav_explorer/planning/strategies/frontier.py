"""``frontier`` and ``frontier_random``: Yamauchi's frontier exploration with the paper's distance
preference (paper §III-D), and its randomised variant. numpy only, ROS-free.

Randomness comes only from the ``numpy.random.Generator`` given at construction. Ties (equal path
costs) go to the lowest flat (C-order) Region index.
"""
import itertools
import math

import numpy as np

from uav_explorer.core.params import Param, non_negative, one_of, probability
from uav_explorer.planning.registry import register
from uav_explorer.planning.strategies.random_walk import RandomWalk
from uav_explorer.planning.view import inside, reachable, region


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
        cand = reachable(view, mask)
        shape = view.costs.shape
        seen = [r for r in self.visited if inside(r, shape)]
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
        return region(view, cand[int(np.argmin(scores))])

    def choose(self, view):
        """Returns the chosen frontier Region, or None if no frontier is reachable."""
        cand = self.candidates(view)
        return self.pick(view, cand, view.costs.ravel()[cand])


@register('frontier_random')
class FrontierRandom(Frontier):
    """Frontier exploration with randomness, in the paper's and in the seed code's sense.

    ``mode='gaussian'`` (the paper's text): N(0, sigma) noise [m] is added to each candidate's path
    cost before the lowest is taken; the preferred band is still decided on the true cost. sigma=0
    gives exactly :class:`Frontier`. ``mode='seed_code'`` (what the seed code did, docs/departures.md): with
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
