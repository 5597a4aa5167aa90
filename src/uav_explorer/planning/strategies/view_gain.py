"""``view_gain``: the information-gain view planner (issue 14): pick the pose — position, height and
yaw — whose LIDAR scan would newly see the most, discounted by the way there. ROS-free.

As NBVP, AEP and FUEL score candidate poses, and with Isler et al.'s (2016) proximity idea:

1. Candidates: up to ``candidates`` Regions drawn (seeded) among the reachable passable ones within
   ``max_cost`` of path, at the Region layers nearest ``heights``; at each, ``yaws`` headings.
2. Gain: from the laser's origin at that position (the body at the Region centre, the laser on its
   mount), ``rays`` horizontal rays round the full circle are walked through the 0.1 m Cell map up to
   ``gain_range``, each stopping at the first Occupied Cell (occlusion) or the map's edge; the Unknown
   Cells a ray passes before that count 1, or ``surface_weight`` when they touch an Occupied Cell
   (a surface being reconstructed: what the model still misses). A heading's gain is the sum over the
   rays inside the scan fan turned by that heading — the LIDAR's blind sector sees nothing. Rays
   diverge, so counting per ray double-counts only the few Cells next to the origin.
3. Utility = gain · exp(−λ · (path cost + ``yaw_cost`` · |turn|)), the turn from the quadrotor's yaw
   (NBVP's exp(−λc), with FUEL's yaw term as metres of path).

The best candidate is returned as a Goal pose; with no candidate whose gain reaches ``min_gain`` (or
before the Cell map and sensor are known) it returns None, and the explorer's fallback takes over.

The scan plane of a 2-D LIDAR is a band at the laser's height, so the candidate heights are a real
decision: a surface seen only from below its top is found by the low layer, not the high one.
"""
import math

import numba
import numpy as np

from uav_explorer.core.params import Param, at_least, non_negative, positive
from uav_explorer.planning.registry import register
from uav_explorer.planning.view import Goal
from uav_explorer.core.status import OCCUPIED, UNKNOWN


def _heights(v):
    if not v or not all(isinstance(h, (int, float)) and not isinstance(h, bool) for h in v):
        return 'must be a non-empty list of heights [m]'
    return None


@numba.njit(cache=True, nogil=True)
def _cell_gain(states, i, j, m, surface_weight):
    """An Unknown Cell's gain: surface_weight if a face neighbour is Occupied, else 1; known: 0."""
    if states[i, j, m] != UNKNOWN:
        return 0.0
    nx, ny, nz = states.shape
    if ((i > 0 and states[i - 1, j, m] == OCCUPIED) or (i + 1 < nx and states[i + 1, j, m] == OCCUPIED)
            or (j > 0 and states[i, j - 1, m] == OCCUPIED) or (j + 1 < ny and states[i, j + 1, m] == OCCUPIED)
            or (m > 0 and states[i, j, m - 1] == OCCUPIED) or (m + 1 < nz and states[i, j, m + 1] == OCCUPIED)):
        return surface_weight
    return 1.0


@numba.njit(cache=True, nogil=True)
def ray_gains(states, surface_weight, lo, res, origins, dirs, max_range, step):
    """Per origin and ray, the summed gain of the Cells the ray passes before an Occupied one.

    Args:
        states (np.ndarray): (nx, ny, nz) uint8 UNKNOWN / FREE / OCCUPIED.
        surface_weight (float): gain of an Unknown Cell touching an Occupied one (others 1, known 0);
            worked out only for the Cells a ray visits.
        lo (np.ndarray): (3,) min corner of Cell (0, 0, 0) [m]. res (float): Cell edge [m].
        origins (np.ndarray): (P, 3) ray origins [m]. dirs (np.ndarray): (R, 3) unit directions.
        max_range, step (float): [m] how far, and the walk's step (under the Cell edge).

    Returns:
        np.ndarray: (P, R) float64 gains. A Cell is counted once per ray.
    """
    n_p, n_r = origins.shape[0], dirs.shape[0]
    nx, ny, nz = states.shape
    out = np.zeros((n_p, n_r))
    n_steps = int(max_range / step)
    for p in range(n_p):
        for r in range(n_r):
            total = 0.0
            # the origin's own Cell is no news (the quadrotor is in it)
            last = ((int(math.floor((origins[p, 0] - lo[0]) / res)) * ny
                     + int(math.floor((origins[p, 1] - lo[1]) / res))) * nz
                    + int(math.floor((origins[p, 2] - lo[2]) / res)))
            for k in range(1, n_steps + 1):
                t = k * step
                i = int(math.floor((origins[p, 0] + t * dirs[r, 0] - lo[0]) / res))
                j = int(math.floor((origins[p, 1] + t * dirs[r, 1] - lo[1]) / res))
                m = int(math.floor((origins[p, 2] + t * dirs[r, 2] - lo[2]) / res))
                if i < 0 or j < 0 or m < 0 or i >= nx or j >= ny or m >= nz:
                    break
                if states[i, j, m] == OCCUPIED:
                    break
                cell = (i * ny + j) * nz + m
                if cell != last:
                    total += _cell_gain(states, i, j, m, surface_weight)
                    last = cell
            out[p, r] = total
    return out


@register('view_gain')
class ViewGain:
    """The information-gain view planner (see the module docstring).

    Args:
        rng (np.random.Generator): draws the candidates.
        heights (sequence): [m] candidate heights above the world's floor.
        yaws (int): headings per candidate, evenly spaced from 0.
        candidates (int): candidate positions per decision.
        max_cost (float): [m] of path cost, the farthest candidate.
        lam (float): [1/m] the λ of exp(−λ · cost).
        yaw_cost (float): [m/rad] a turn's cost as metres of path.
        surface_weight (float): the gain of an Unknown Cell touching an Occupied one (others: 1).
        rays (int): rays round the full circle (the gain's angular resolution).
        gain_range (float): [m] how far a ray counts (the LIDAR reaches 30 m; nearer views see better).
        min_gain (float): below this, no goal.
        fallback (str): the strategy nbv_planner falls back to when this one has no goal (in place of
            its ``~fallback``): ``frontier``, which flies to the map's edge when nothing near is news.
        floor (float): [m] z of the world's floor (its bounds' min).
    """

    needs_cells = True
    PARAMS = [
        Param('heights', list, '[m] candidate heights above the floor (a 2-D scan plane sees a band: height '
              'is a decision; unset: every metre from 1 m to 1 m under the top)', _heights, optional=True),
        Param('yaws', int, 'headings per candidate position, evenly spaced', at_least(1)),
        Param('candidates', int, 'candidate positions drawn per decision', at_least(1)),
        Param('max_cost', float, '[m] farthest path cost of a candidate', positive),
        Param('lam', float, '[1/m] lambda of gain * exp(-lambda * cost)', non_negative),
        Param('yaw_cost', float, '[m/rad] a turn counted as metres of path', non_negative),
        Param('surface_weight', float, 'gain of an Unknown Cell touching an Occupied one (others count 1)',
              at_least(1.0)),
        Param('rays', int, 'rays round the full circle for the gain', at_least(8)),
        Param('gain_range', float, '[m] how far a ray counts', positive),
        Param('min_gain', float, 'a best gain below this means no goal (the fallback takes over)', non_negative),
        Param('fallback', str, "the strategy when view_gain has no goal; overrides ~fallback ('': hover)"),
    ]

    @staticmethod
    def world_heights(floor, top):
        """[m] the default candidate heights above the floor: every metre from 1 m to 1 m under the top
        (a 3 m office: 1, 2; a 5 m warehouse, whose top shelf holds a duck at 3 m: 1, 2, 3, 4). A 0.5 m
        plane below them was the default while its confirmatory test ran; the test's office claim did not
        hold on fresh seeds, so by its pre-registered rule it went back to being a variant
        (config/variants/view_gain_low_plane_*.yaml; docs/height_band_confirmatory/STUDY.md)."""
        return [float(h) for h in np.arange(1.0, max(top - floor - 1.0, 1.0) + 1e-9, 1.0)]

    @classmethod
    def from_params(cls, params, rng, world):
        floor, top = float(world.bounds_min[2]), float(world.bounds_max[2])
        params = dict(params)
        if params.get('heights') is None:
            params['heights'] = cls.world_heights(floor, top)
        for h in params['heights']:
            if not 0.0 < h < top - floor:
                raise ValueError('~view_gain/heights: %g m is outside the world %s (0 .. %g m above its floor)'
                                 % (h, world.name, top - floor))
        return cls(rng, floor=floor, **params)

    def __init__(self, rng, heights=(1.0, 2.0), yaws=8, candidates=40, max_cost=12.0, lam=0.25, yaw_cost=0.5,
                 surface_weight=4.0, rays=180, gain_range=8.0, min_gain=5.0, fallback='frontier', floor=0.0):
        self.rng = rng
        self.fallback_name = str(fallback)  # nbv_planner builds it in place of ~fallback
        self.heights = [float(h) for h in heights]
        self.yaws = int(yaws)
        self.candidates = int(candidates)
        self.max_cost, self.lam, self.yaw_cost = float(max_cost), float(lam), float(yaw_cost)
        self.surface_weight = float(surface_weight)
        self.rays = int(rays)
        self.gain_range = float(gain_range)
        self.min_gain = float(min_gain)
        self.floor = float(floor)
        angles = 2 * np.pi * np.arange(self.rays) / self.rays
        self.dirs = np.stack([np.cos(angles), np.sin(angles), np.zeros(self.rays)], axis=1)
        self.last = None  # (candidates (K, 3) world positions, utilities (K, yaws)) of the last choose

    def fan_bins(self, sensor):
        """The ray bins (of ``rays`` round the circle, heading 0) the scan fan covers, in the body frame."""
        body = sensor.directions() @ np.asarray(sensor.mount)[:3, :3].T
        azimuth = np.arctan2(body[:, 1], body[:, 0]) % (2 * np.pi)
        return np.unique(np.floor(azimuth / (2 * np.pi) * self.rays + 0.5).astype(int) % self.rays)

    def candidate_regions(self, view):
        """(K,) flat indices of the candidate Regions (reachable, passable, in the height layers)."""
        res, origin = view.res, view.origin
        nz = view.passable.shape[2]
        layers = sorted({int(np.clip(np.floor((self.floor + h - origin[2]) / res), 0, nz - 1)) for h in self.heights})
        layer = np.zeros(view.passable.shape, dtype=bool)
        layer[:, :, layers] = True
        mask = view.passable & layer & np.isfinite(view.costs) & (view.costs <= self.max_cost)
        cand = np.flatnonzero(mask)
        if cand.size > self.candidates:
            cand = np.sort(self.rng.choice(cand, self.candidates, replace=False))
        return cand

    def choose(self, view):
        """The best pose as a Goal, or None (no Cell map or sensor yet, no candidate, too little gain)."""
        if view.cells is None or view.sensor is None:
            return None
        cand = self.candidate_regions(view)
        if cand.size == 0:
            return None
        regions = np.array(np.unravel_index(cand, view.passable.shape)).T
        centres = view.origin + (regions + 0.5) * view.res
        mount = np.asarray(view.sensor.mount)
        origins = centres + mount[:3, 3]  # the laser sits below the body; level flight, so no rotation of it
        states = np.ascontiguousarray(view.cells.states, dtype=np.uint8)
        gains = ray_gains(states, self.surface_weight, np.asarray(view.cells.origin, dtype=np.float64),
                          float(view.cells.res), origins, self.dirs, self.gain_range, 0.5 * float(view.cells.res))
        fan = self.fan_bins(view.sensor)
        headings = 2 * np.pi * np.arange(self.yaws) / self.yaws
        shift = np.floor(headings / (2 * np.pi) * self.rays + 0.5).astype(int)
        per_yaw = np.stack([gains[:, (fan + s) % self.rays].sum(axis=1) for s in shift], axis=1)  # (K, yaws)
        yaw_now = 0.0 if view.pose is None or view.pose[1] is None else float(view.pose[1])
        turn = np.abs((headings - yaw_now + np.pi) % (2 * np.pi) - np.pi)
        cost = view.costs.ravel()[cand][:, None] + self.yaw_cost * turn[None, :]
        utility = per_yaw * np.exp(-self.lam * cost)
        self.last = (centres, utility)
        best = np.unravel_index(int(np.argmax(utility)), utility.shape)
        if per_yaw[best] < self.min_gain:
            return None
        x, y, z = centres[best[0]]
        return Goal(float(x), float(y), float(z), float(headings[best[1]]))
