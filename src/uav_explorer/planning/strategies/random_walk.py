"""``random_walk``: the paper's random baseline: a reachable Region drawn uniformly. numpy only, ROS-free.

Randomness comes only from the ``numpy.random.Generator`` given at construction: the same seed and the
same sequence of views give the same sequence of goals.
"""
import numpy as np

from uav_explorer.planning.registry import register
from uav_explorer.planning.view import reachable, region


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
        cand = reachable(view, np.asarray(view.passable, dtype=bool).copy())
        if cand.size == 0:
            return None
        return region(view, cand[self.rng.integers(cand.size)])
