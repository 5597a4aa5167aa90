"""``nbvp``: the receding-horizon next-best-view planner of Bircher et al. (ICRA 2016), on the Region
grid and the LIDAR's scan plane. ROS-free. docs/nbvp.md says how it follows the paper and where not.

On every decision:

1. A tree is grown in known free space from the quadrotor's Region. Seeds first: the rest of the last
   decision's best branch (all of it but the edge that was flown), each node re-attached to its
   nearest node of the new tree and re-checked against the new map, its gain recomputed. Then
   samples: a position drawn in a disc of ``horizon`` round the root (x, y) and over the passable
   Region layers (z), inside the world's bounds, with a yaw drawn round the full circle. The nearest
   node is extended towards it by at most ``extension_range``; the new node is the centre of the
   Region it lands in (the path planner flies between Region centres), and the edge is kept only if
   its straight segment touches passable Regions alone (corners too, as A* forbids cutting them) and
   its Region is a new one that A* reaches.
2. A node's gain: the Unknown Cells its LIDAR scan would newly see from that pose at its yaw — the
   rays of view_gain's caster inside the scan fan turned by the yaw (the blind sector sees nothing).
3. A branch's value: the sum over its nodes n of gain(n) · exp(−λ · cost(n)), cost(n) the edge
   lengths from the root (NBVP's degressive sum). The tree grows until it holds
   ``initial_iterations`` nodes and a branch is worth more than ``min_gain``, at most to
   ``cutoff_iterations`` nodes or ``max_samples`` samples — counts, never a clock, so a seed and a
   map give one answer on any machine.
4. The best branch's FIRST node is returned as a Goal (the receding horizon: fly one edge, then plan
   again); the rest of the branch is kept to seed the next tree. With no branch worth more than
   ``min_gain`` it returns None and the explorer's fallback takes over.
"""
import math

import numba
import numpy as np

from uav_explorer.core.params import Param, at_least, non_negative, positive
from uav_explorer.planning.registry import register
from uav_explorer.planning.strategies.view_gain import ViewGain, ray_gains
from uav_explorer.planning.view import Goal, inside

#: [Regions] slack of the segment-box test: a segment that touches a Region's face, edge or corner
#: crosses it
TOUCH = 1e-9


@numba.njit(cache=True, nogil=True)
def segment_clear(free, a, b):
    """Whether the straight segment a -> b touches only free Regions.

    Args:
        free (np.ndarray): (rx, ry, rz) bool, the Regions an edge may touch.
        a, b (np.ndarray): (3,) float64 ends in Region units (``(p - origin) / res``).

    Returns:
        bool: every Region whose closed box the segment meets (face, edge or corner) is free and in
        the grid — a diagonal past a blocked corner is refused, as A* refuses it.
    """
    nx, ny, nz = free.shape
    lo = np.empty(3, np.int64)
    hi = np.empty(3, np.int64)
    for ax in range(3):
        lo[ax] = int(math.floor(min(a[ax], b[ax]) - TOUCH))
        hi[ax] = int(math.floor(max(a[ax], b[ax]) + TOUCH))
    for i in range(lo[0], hi[0] + 1):
        for j in range(lo[1], hi[1] + 1):
            for k in range(lo[2], hi[2] + 1):
                if 0 <= i < nx and 0 <= j < ny and 0 <= k < nz and free[i, j, k]:
                    continue
                # slab test of the segment against the closed box [i, i+1] x [j, j+1] x [k, k+1]
                t0, t1 = 0.0, 1.0
                box = (i, j, k)
                for ax in range(3):
                    d = b[ax] - a[ax]
                    blo, bhi = box[ax] - TOUCH, box[ax] + 1.0 + TOUCH
                    if abs(d) < 1e-12:
                        if a[ax] < blo or a[ax] > bhi:
                            t0, t1 = 1.0, 0.0
                            break
                        continue
                    ta, tb = (blo - a[ax]) / d, (bhi - a[ax]) / d
                    if ta > tb:
                        ta, tb = tb, ta
                    t0, t1 = max(t0, ta), min(t1, tb)
                    if t0 > t1:
                        break
                if t0 <= t1:
                    return False
    return True


class Tree:
    """The tree of one decision (``NBVP.last`` after ``choose``), nodes in insertion order, 0 the root.

    Attributes:
        pos (np.ndarray): (N, 3) node positions [m] (Region centres). yaw (np.ndarray): (N,) [rad].
        parent (np.ndarray): (N,) int, -1 for the root. cost (np.ndarray): (N,) [m] edge lengths from
            the root. gain (np.ndarray): (N,) Cells newly seen at the node. value (np.ndarray): (N,)
            the branch value up to the node (sum of gain · exp(−λ · cost) from the root).
        seeded (int): nodes 1..seeded came from the last decision's best branch.
        samples (int): samples drawn (the remembered nodes not counted).
        best (int): the node that ends the best branch (-1 without one). first (int): its first node.
    """

    def __init__(self, capacity):
        self.pos = np.zeros((capacity, 3))
        self.yaw = np.zeros(capacity)
        self.parent = np.full(capacity, -1, np.int64)
        self.cost = np.zeros(capacity)
        self.gain = np.zeros(capacity)
        self.value = np.zeros(capacity)
        self.n = 0
        self.regions = set()  # flat indices of the Regions holding a node
        self.seeded = self.samples = 0
        self.best = self.first = -1

    def add(self, pos, yaw, parent, cost, gain, value, flat):
        n = self.n
        self.pos[n], self.yaw[n], self.parent[n] = pos, yaw, parent
        self.cost[n], self.gain[n], self.value[n] = cost, gain, value
        self.regions.add(flat)
        self.n = n + 1
        if parent >= 0 and (self.best < 0 or value > self.value[self.best]):
            self.best = n
        return n

    def branch(self, node):
        """The nodes from the root's child to `node` (the root not included)."""
        out = []
        while node > 0:
            out.append(node)
            node = int(self.parent[node])
        return out[::-1]

    def trim(self):
        """The arrays cut to the nodes there are (for whoever inspects ``last``)."""
        for name in ('pos', 'yaw', 'parent', 'cost', 'gain', 'value'):
            setattr(self, name, getattr(self, name)[:self.n])
        return self


@register('nbvp')
class NBVP:
    """The receding-horizon next-best-view planner (see the module docstring).

    Args:
        rng (np.random.Generator): every sample and yaw.
        initial_iterations (int): nodes the tree grows to before it may stop (NBVP's initial iterations).
        cutoff_iterations (int): nodes at most; no branch worth ``min_gain`` by then: no goal.
        max_samples (int): samples at most per decision (a refused one counts too).
        extension_range (float): [m] the longest edge.
        horizon (float): [m] radius round the root (x, y) the samples are drawn in.
        lam (float): [1/m] the λ of gain · exp(−λ · cost).
        gain_range (float): [m] how far a ray counts. rays (int): rays round the full circle.
        surface_weight (float): the gain of an Unknown Cell touching an Occupied one (others: 1).
        min_gain (float): a best branch worth no more than this means no goal.
        fallback (str): the strategy nbv_planner falls back to (in place of its ``~fallback``).
    """

    needs_cells = True
    PARAMS = [
        Param('initial_iterations', int, 'nodes the tree grows to before it may stop (NBVP: initial_iterations)',
              at_least(1)),
        Param('cutoff_iterations', int, 'nodes at most; no branch worth min_gain by then: no goal '
              '(NBVP: cuttoff_iterations)', at_least(1)),
        Param('max_samples', int, 'samples drawn at most per decision, refused ones too (bounds the work '
              'where free space is cramped)', at_least(1)),
        Param('extension_range', float, '[m] the longest edge of the tree (NBVP: extension_range)', positive),
        Param('horizon', float, '[m] radius round the quadrotor (x, y) the tree samples in', positive),
        Param('lam', float, '[1/m] lambda of gain * exp(-lambda * cost) (NBVP: degressive_coeff)', non_negative),
        Param('gain_range', float, '[m] how far a ray counts', positive),
        Param('rays', int, 'rays round the full circle for the gain', at_least(8)),
        Param('surface_weight', float, 'gain of an Unknown Cell touching an Occupied one (others count 1)',
              at_least(1.0)),
        Param('min_gain', float, 'a best branch worth no more than this means no goal (the fallback takes '
              'over; NBVP: zero_gain)', non_negative),
        Param('fallback', str, "the strategy when nbvp has no goal; overrides ~fallback ('': hover)"),
    ]

    @classmethod
    def from_params(cls, params, rng, world):
        if params['cutoff_iterations'] < params['initial_iterations']:
            raise ValueError('~nbvp/cutoff_iterations: must be >= initial_iterations (%d), got %d'
                             % (params['initial_iterations'], params['cutoff_iterations']))
        if params['max_samples'] < params['cutoff_iterations']:
            raise ValueError('~nbvp/max_samples: must be >= cutoff_iterations (%d), got %d'
                             % (params['cutoff_iterations'], params['max_samples']))
        return cls(rng, **params)

    def __init__(self, rng, *, initial_iterations, cutoff_iterations, max_samples, extension_range, horizon, lam,
                 gain_range, rays, surface_weight, min_gain, fallback):  # defaults: config/nbv_planner.yaml only
        self.rng = rng
        self.fallback_name = str(fallback)  # nbv_planner builds it in place of ~fallback
        self.initial = int(initial_iterations)
        self.cutoff = int(cutoff_iterations)
        self.max_samples = int(max_samples)
        self.extension = float(extension_range)
        self.horizon = float(horizon)
        self.lam = float(lam)
        self.gain_range = float(gain_range)
        self.rays = int(rays)  # ViewGain.fan_bins reads it
        self.surface_weight = float(surface_weight)
        self.min_gain = float(min_gain)
        angles = 2 * np.pi * np.arange(self.rays) / self.rays
        self.dirs = np.stack([np.cos(angles), np.sin(angles), np.zeros(self.rays)], axis=1)
        self.memory = []  # (x, y, z, yaw) of the last best branch but its first node, root side first
        self.last = None  # the Tree of the last choose

    # -- one decision ----------------------------------------------------------------------------------

    def choose(self, view):
        """The first node of the best branch as a Goal, or None (no Cell map or sensor yet, or no branch
        worth more than min_gain)."""
        if view.cells is None or view.sensor is None:
            self.memory = []
            return None
        self._prepare(view)
        tree = Tree(self.cutoff + 1)
        root = view.origin + (np.asarray(view.current) + 0.5) * view.res
        yaw_now = 0.0 if view.pose is None or view.pose[1] is None else float(view.pose[1])
        tree.add(root, yaw_now, -1, 0.0, 0.0, 0.0, self._flat(view.current))
        for x, y, z, yaw in self.memory:  # NBVP: the remainder of the last best branch, re-checked
            if tree.n > self.cutoff:
                break
            tree.seeded += self._extend(tree, np.array([x, y, z]), yaw)
        self.memory = []
        layers = np.flatnonzero(self.free.any(axis=(0, 1)))
        while ((tree.n - 1 < self.initial or tree.best < 0 or tree.value[tree.best] <= self.min_gain)
               and tree.n - 1 < self.cutoff and tree.samples < self.max_samples):
            tree.samples += 1
            u = self.rng.random(4)
            r, turn = self.horizon * math.sqrt(u[0]), 2 * math.pi * u[1]
            s = u[2] * len(layers)
            layer = min(int(s), len(layers) - 1)
            target = np.array([root[0] + r * math.cos(turn), root[1] + r * math.sin(turn),
                               view.origin[2] + (layers[layer] + s - layer) * view.res])
            if np.any(target < self.lo) or np.any(target > self.hi):
                continue
            self._extend(tree, target, -math.pi + 2 * math.pi * u[3])
        self.last = tree.trim()
        if tree.best < 0 or tree.value[tree.best] <= self.min_gain:
            return None
        branch = tree.branch(tree.best)
        tree.first = branch[0]
        self.memory = [tuple(float(v) for v in tree.pos[n]) + (float(tree.yaw[n]),) for n in branch[1:]]
        x, y, z = tree.pos[tree.first]
        return Goal(float(x), float(y), float(z), float(tree.yaw[tree.first]))

    def _prepare(self, view):
        """What every node of this decision needs: the free mask, the bounds, the Cells, the fan."""
        self.view = view
        self.free = np.asarray(view.passable, dtype=bool).copy()
        if inside(view.current, self.free.shape):
            self.free[tuple(view.current)] = True  # the quadrotor's own Region (Unknown with allow_unknown)
        self.reached = np.isfinite(view.costs)
        grid_lo, grid_hi = view.origin, view.origin + np.array(self.free.shape) * view.res
        if view.bounds is None:
            self.lo, self.hi = grid_lo, grid_hi
        else:
            self.lo = np.maximum(np.asarray(view.bounds[0], dtype=np.float64), grid_lo)
            self.hi = np.minimum(np.asarray(view.bounds[1], dtype=np.float64), grid_hi)
        self.states = np.ascontiguousarray(view.cells.states, dtype=np.uint8)
        self.cell_lo = np.asarray(view.cells.origin, dtype=np.float64)
        self.cell_res = float(view.cells.res)
        self.fan = ViewGain.fan_bins(self, view.sensor)  # the fan's ray bins at yaw 0, as view_gain's
        self.laser = np.asarray(view.sensor.mount, dtype=np.float64)[:3, 3]

    def _flat(self, region):
        nx, ny, nz = self.free.shape
        return (int(region[0]) * ny + int(region[1])) * nz + int(region[2])

    def _extend(self, tree, target, yaw):
        """Grows the tree from its node nearest `target` towards it; True if a node was added."""
        view = self.view
        d2 = ((tree.pos[:tree.n] - target) ** 2).sum(axis=1)
        parent = int(np.argmin(d2))
        start = tree.pos[parent]
        d = target - start
        length = math.sqrt(float(d2[parent]))
        if length < 1e-9:
            return False
        step = min(length, self.extension)
        # the Region the step lands in; shortened by half Regions until its centre is in range
        while True:
            region = np.floor((start + d * (step / length) - view.origin) / view.res).astype(np.int64)
            centre = view.origin + (region + 0.5) * view.res
            edge = float(np.linalg.norm(centre - start))
            if edge <= self.extension + 1e-9 or step <= 0.0:
                break
            step = max(step - 0.5 * view.res, 0.0)
        if edge < 1e-9 or edge > self.extension + 1e-9 or not inside(tuple(region), self.free.shape):
            return False
        r = tuple(int(v) for v in region)
        flat = self._flat(r)
        if flat in tree.regions or not self.free[r] or not self.reached[r]:
            return False
        if not segment_clear(self.free, (start - view.origin) / view.res, (centre - view.origin) / view.res):
            return False
        gain = self.gain(centre, yaw)
        cost = tree.cost[parent] + edge
        tree.add(centre, yaw, parent, cost, gain, tree.value[parent] + gain * math.exp(-self.lam * cost), flat)
        return True

    def gain(self, position, yaw):
        """Cells newly seen by the scan from a body `position` [m] at `yaw` [rad]: view_gain's rays in
        the fan turned by the yaw (call after a choose, which sets the map and the sensor)."""
        shift = int(math.floor(yaw / (2 * math.pi) * self.rays + 0.5))
        dirs = self.dirs[(self.fan + shift) % self.rays]
        origin = (np.asarray(position, dtype=np.float64) + self.laser)[None, :]  # level flight: no rotation
        return float(ray_gains(self.states, self.surface_weight, self.cell_lo, self.cell_res, origin, dirs,
                               self.gain_range, 0.5 * self.cell_res).sum())
