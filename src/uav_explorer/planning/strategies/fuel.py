"""``fuel``: the exploration planner of Zhou et al., "FUEL: Fast UAV Exploration using Incremental
Frontier Structure and Hierarchical Planning" (RA-L 2021), on the Cell map's scan layers and the Region
grid. ROS-free. docs/fuel.md says how it follows the paper and where not.

On every decision:

1. The frontier information structure is brought up to the Cell map
   (:mod:`uav_explorer.planning.strategies.fuel_frontiers`): only the clusters the changes since the
   last decision touch are removed and grown again; the others keep their ids and viewpoints.
2. Viewpoints: round a cluster's mean, on ``candidate_rnum`` + 1 circles from ``candidate_rmin`` to
   ``candidate_rmax`` every ``candidate_dphi`` degrees, in the cluster's Region layer (a level scan
   sees only its own layer), each snapped to its Region's centre. A candidate counts while its Region
   is passable and reachable (finite ``view.costs``). Its yaw faces the cluster (the mean direction to
   its Cells); its coverage is how many of the cluster's Cells its scan fan would see: view_gain's ray
   caster through the layer, the cluster's Cells counted, Unknown and Occupied Cells stopping a ray,
   the blind sector casting none; each ray's count is weighted by the arc between rays at the
   cluster's distance, so the figure estimates Cells, not ray hits. A candidate is scored once, when
   it first counts; one whose Region the quadrotor stood in facing its way is spent.
   The best ``top_views`` at or above ``min_coverage`` are the cluster's viewpoints.
3. The global tour: an asymmetric TSP from the quadrotor through each cluster's best viewpoint
   (FUEL's cost: time = max(path / ``v_max``, turn / ``yaw_rate``); the path from ``view.costs`` out
   of the current Region, between viewpoints from a Dijkstra search on the passable Regions up to
   ``path_limit``; back to the start costs nothing), solved by LKH-3 (elkai) with ``tsp_runs`` runs,
   at most ``max_tour`` clusters (the nearest).
4. The local refinement: over the first ``refined_num`` clusters of the tour (up to the first beyond
   ``refined_radius`` once two are in), each with its viewpoints within ``max_decay`` of its best, a
   shortest-path search picks one viewpoint per cluster; the first is returned as a Goal.

None (the explorer's fallback takes over) when no cluster has a viewpoint. When the solver raises or
the tour problem is degenerate, the nearest viewpoint is returned instead, and that is logged once.
Nothing here is random and nothing reads a clock: the same views give the same goals on any machine.
"""
import logging
import math

import numba
import numpy as np
from scipy.sparse.csgraph import dijkstra

from uav_explorer.core.params import Param, at_least, between, non_negative, positive
from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN
from uav_explorer.planning import astar
from uav_explorer.planning.registry import register
from uav_explorer.planning.strategies.fuel_frontiers import FrontierClusters
from uav_explorer.planning.strategies.view_gain import ViewGain, ray_gains
from uav_explorer.planning.view import Goal

LOG = logging.getLogger(__name__)

#: tour times go to the solver as integer centiseconds (LKH's weights are integers; FUEL scales by 100)
SCALE = 100
#: a weight above this (about 28 h of flight) means the problem is broken
MAX_WEIGHT = 10_000_000
#: [rad] a candidate whose Region the quadrotor stands in, turned this near its yaw, has been seen from
SPENT_TURN = math.pi / 4


def solve_tour(weights, runs):
    """An asymmetric TSP by LKH-3 (elkai): the order of the nodes of a cycle.

    Args:
        weights (np.ndarray): (n, n) int, n >= 3; weights[i, j] the cost of going from i to j.
        runs (int): LKH's RUNS (its own run count; its trials per run are bounded by n).

    Returns:
        list of int: the n nodes in tour order, starting anywhere (the cycle, not closed).
    """
    import elkai  # here, so that a missing solver is a failure of one decision, not of the import
    return elkai.DistanceMatrix(np.asarray(weights).tolist()).solve_tsp(runs=int(runs))[:-1]


@numba.njit(cache=True, nogil=True)
def _coverages(layer, lo, res, origins, facing, off_lo, off_hi, fan, fan_centre, dirs, ranges, step):
    """Per origin p, the counted Cells crossed by its rays that point at its cluster and lie in its fan.

    Args:
        layer (np.ndarray): (nx, ny, 1) uint8 one scan layer: the Cells to count UNKNOWN, the ones a ray
            passes FREE, the ones that stop it OCCUPIED (view_gain's ray_gains does the walking).
        lo (np.ndarray): (3,) its min corner [m]. res (float): Cell edge [m].
        origins (np.ndarray): (P, 3) the laser's origins [m]. facing (np.ndarray): (P,) [rad] the fan's
            centre in the map frame. off_lo, off_hi (np.ndarray): (P,) [rad] the cluster's angular extent
            from the facing. fan (np.ndarray): (R,) bool, the ray bins the fan covers at body yaw 0.
        fan_centre (float): [rad] the fan's centre in the body frame. dirs (np.ndarray): (R, 3) the rays.
        ranges (np.ndarray): (P,) [m]. step (float): [m] the walk's step.

    Returns:
        np.ndarray: (P,) float64 Cells counted, one per ray that crosses them.
    """
    n_r = dirs.shape[0]
    dth = 2 * math.pi / n_r
    out = np.zeros(origins.shape[0])
    sel = np.empty(n_r, np.int64)
    for p in range(origins.shape[0]):
        first = int(math.floor(facing[p] / dth + 0.5))
        body = int(math.floor((facing[p] - fan_centre) / dth + 0.5))
        n = 0
        for rel in range(-(n_r // 2), n_r - n_r // 2):
            a = rel * dth
            if a < off_lo[p] - dth or a > off_hi[p] + dth:
                continue
            b = (first + rel) % n_r
            if fan[(b - body) % n_r]:
                sel[n] = b
                n += 1
        if n:
            out[p] = ray_gains(layer, 1.0, lo, res, origins[p:p + 1], dirs[sel[:n]], ranges[p], step).sum()
    return out


def _wrap(a):
    """Angles to [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


@register('fuel')
class Fuel:
    """FUEL's frontier structure, viewpoints and hierarchical tour (see the module docstring).

    Args (keyword only; their defaults are config/nbv_planner.yaml's ``fuel:`` block):
        rng (np.random.Generator): kept for the registry's interface; FUEL draws nothing.
        cluster_min (int): clusters of fewer Cells get no viewpoints.
        cluster_size_xy (float): [m] a cluster reaching farther from its mean is split.
        candidate_rmin, candidate_rmax (float): [m] the viewpoint circles' radii.
        candidate_rnum (int): intervals between them (rnum + 1 circles). candidate_dphi (float): [deg].
        min_coverage (float): Cells a viewpoint must see. top_views (int): viewpoints kept per cluster.
        max_decay (float): refinement keeps the viewpoints covering more than this times the best.
        refined_num (int), refined_radius (float): [m] the clusters the refinement looks at.
        min_candidate_dist (float): [m] viewpoints this near the quadrotor are passed over when others exist.
        v_max (float): [m/s]. yaw_rate (float): [rad/s]. rays (int): rays round the circle.
        max_tour (int): clusters in the tour at most. tsp_runs (int): the solver's runs.
        path_limit (float): [m] how far the Dijkstra search between viewpoints goes.
        fallback (str): the strategy nbv_planner uses when this one has no goal.
    """

    needs_cells = True
    PARAMS = [
        Param('cluster_min', int, 'frontier Cells a cluster needs before it gets viewpoints', at_least(1)),
        Param('cluster_size_xy', float, '[m] a cluster with a Cell farther from its mean (x, y) is split along '
              'its principal axis', positive),
        Param('candidate_rmin', float, '[m] radius of the innermost viewpoint circle round a cluster', positive),
        Param('candidate_rmax', float, '[m] radius of the outermost viewpoint circle (>= candidate_rmin)', positive),
        Param('candidate_rnum', int, 'intervals between the innermost and outermost circles (rnum + 1 circles)',
              at_least(1)),
        Param('candidate_dphi', float, '[deg] angle between viewpoints on a circle', between(1.0, 180.0)),
        Param('min_coverage', float, 'Cells of its cluster a viewpoint must see', non_negative),
        Param('top_views', int, 'viewpoints kept per cluster, the best first', at_least(1)),
        Param('max_decay', float, 'the refinement keeps the viewpoints covering more than this times the best',
              between(0.0, 1.0)),
        Param('refined_num', int, 'clusters of the tour whose viewpoints the local refinement chooses', at_least(1)),
        Param('refined_radius', float, '[m] the refinement stops at the first cluster beyond this (once it has two)',
              non_negative),
        Param('min_candidate_dist', float, '[m] viewpoints nearer the quadrotor are passed over while others exist',
              non_negative),
        Param('v_max', float, '[m/s] speed of the tour cost: time = max(path / v_max, turn / yaw_rate)', positive),
        Param('yaw_rate', float, '[rad/s] turn rate of the tour cost', positive),
        Param('rays', int, 'rays round the full circle for the coverage', at_least(8)),
        Param('max_tour', int, 'clusters in the global tour at most (the nearest): bounds the TSP', at_least(2)),
        Param('tsp_runs', int, "LKH's runs per tour (its trials per run are bounded by the clusters)", at_least(1)),
        Param('path_limit', float, '[m] how far the path search between viewpoints goes; a longer leg is '
              'costed by its lower bound', positive),
        Param('fallback', str, "the strategy when fuel has no goal; overrides ~fallback ('': hover)"),
    ]

    @classmethod
    def from_params(cls, params, rng, world):
        if params['candidate_rmax'] < params['candidate_rmin']:
            raise ValueError('~fuel/candidate_rmax: %g m is under candidate_rmin (%g m)'
                             % (params['candidate_rmax'], params['candidate_rmin']))
        return cls(rng, **params)

    def __init__(self, rng, *, cluster_min, cluster_size_xy, candidate_rmin, candidate_rmax, candidate_rnum,
                 candidate_dphi, min_coverage, top_views, max_decay, refined_num, refined_radius,
                 min_candidate_dist, v_max, yaw_rate, rays, max_tour, tsp_runs, path_limit, fallback):
        self.rng = rng
        self.fallback_name = str(fallback)  # nbv_planner builds it in place of ~fallback
        self.cluster_min = int(cluster_min)
        self.min_coverage = float(min_coverage)
        self.top_views = int(top_views)
        self.max_decay = float(max_decay)
        self.refined_num, self.refined_radius = int(refined_num), float(refined_radius)
        self.min_candidate_dist = float(min_candidate_dist)
        self.v_max, self.yaw_rate = float(v_max), float(yaw_rate)
        self.rays = int(rays)
        self.max_tour, self.tsp_runs = int(max_tour), int(tsp_runs)
        self.path_limit = float(path_limit)
        radii = np.unique(candidate_rmin + (candidate_rmax - candidate_rmin) * np.arange(candidate_rnum + 1)
                          / candidate_rnum)
        phis = np.arange(-np.pi, np.pi - 1e-9, math.radians(candidate_dphi))
        r, p = np.meshgrid(radii, phis, indexing='ij')
        self.ring = np.stack([(r * np.cos(p)).ravel(), (r * np.sin(p)).ravel()], axis=1)  # (S, 2) [m]
        angles = 2 * np.pi * np.arange(self.rays) / self.rays
        self.dirs = np.stack([np.cos(angles), np.sin(angles), np.zeros(self.rays)], axis=1)
        self.frontiers = FrontierClusters(cluster_size_xy)
        self.region_layers = np.zeros(0, np.int64)  # the Region layer of each scan layer
        self._warned = False
        self._sensor = None
        self._grid = None
        self.last = None  # what the last choose decided (tour, refined viewpoints, why), for tests and logs

    # -- the sensor ----------------------------------------------------------------------------------------

    def _fan(self, sensor):
        """(fan mask over the ray bins at body yaw 0, the fan centre's body-frame azimuth [rad])."""
        if self._sensor is not sensor:
            mask = np.zeros(self.rays, bool)
            mask[ViewGain.fan_bins(self, sensor)] = True  # view_gain's bins: it only reads self.rays
            body = sensor.directions() @ np.asarray(sensor.mount)[:3, :3].T
            centre = math.atan2(body[:, 1].sum(), body[:, 0].sum())
            self._sensor, self._fan_cache = sensor, (mask, centre)
        return self._fan_cache

    # -- viewpoints ----------------------------------------------------------------------------------------

    def _candidates(self, cl, view, mount):
        """A cluster's candidate viewpoints: Regions on the circles round its mean, at its layer, with
        the geometry their scoring needs (worked out once: a kept cluster keeps them)."""
        shape = view.passable.shape
        k = int(self.region_layers[cl.layer])
        ij = np.floor((cl.mean + self.ring - view.origin[:2]) / view.res).astype(np.int64)
        ok = (ij[:, 0] >= 0) & (ij[:, 0] < shape[0]) & (ij[:, 1] >= 0) & (ij[:, 1] < shape[1])
        flat = np.unique(np.ravel_multi_index((ij[ok, 0], ij[ok, 1], np.full(int(ok.sum()), k)), shape))
        centres = view.origin + (np.array(np.unravel_index(flat, shape)).T + 0.5) * view.res
        origins = centres + mount[:3, 3]  # level flight: the mount's offset is not turned
        dx = cl.xy[None, :, 0] - origins[:, 0, None]  # (C, N)
        dy = cl.xy[None, :, 1] - origins[:, 1, None]
        dist = np.hypot(dx, dy)
        inv = 1.0 / np.maximum(dist, 1e-9)
        facing = np.arctan2((dy * inv).sum(axis=1), (dx * inv).sum(axis=1))  # FUEL: the mean direction
        off = _wrap(np.arctan2(dy, dx) - facing[:, None])
        return dict(flat=flat, centres=centres, origins=np.ascontiguousarray(origins), facing=facing,
                    off_lo=off.min(axis=1), off_hi=off.max(axis=1), reach=dist.max(axis=1),
                    spread=np.hypot(cl.mean[0] - origins[:, 0], cl.mean[1] - origins[:, 1]),
                    coverage=np.full(len(flat), np.nan), spent=np.zeros(len(flat), bool))

    def _score(self, cl, v, todo, layer, cells, fan):
        """Coverage of the candidates `todo` of a cluster (see the module docstring, step 2)."""
        o = v['origins'][todo]
        layer[cl.cells[:, 0], cl.cells[:, 1], 0] = UNKNOWN  # the Cells to count
        try:
            lo = np.array([cells.origin[0], cells.origin[1], o[0, 2] - 0.5 * cells.res])
            hits = _coverages(layer, lo, float(cells.res), o, v['facing'][todo], v['off_lo'][todo],
                              v['off_hi'][todo], fan[0], fan[1], self.dirs, v['reach'][todo] + cells.res,
                              0.5 * float(cells.res))
        finally:
            layer[cl.cells[:, 0], cl.cells[:, 1], 0] = FREE
        # a ray's hits stand for the arc between rays at the cluster's distance: Cells, not ray hits
        v['coverage'][todo] = hits * v['spread'][todo] * (2 * np.pi / self.rays) / cells.res

    def _viewpoints(self, cl, view, ctx):
        """(K,) indices into the cluster's candidates: its viewpoints now, the best first."""
        if cl.views is None:
            cl.views = self._candidates(cl, view, ctx['mount'])
        v = cl.views
        if len(v['flat']) == 0:
            return np.zeros(0, np.int64)
        valid = view.passable.flat[v['flat']] & np.isfinite(view.costs.flat[v['flat']])
        if ctx['yaw'] is not None:
            here = (v['flat'] == ctx['current']) & (np.abs(_wrap(v['facing'] - ctx['fan'][1] - ctx['yaw']))
                                                     <= SPENT_TURN)
            v['spent'] |= here
        todo = valid & np.isnan(v['coverage']) & ~v['spent']
        if todo.any():
            self._score(cl, v, todo, ctx['layer'](cl.layer), ctx['cells'], ctx['fan'])
        with np.errstate(invalid='ignore'):
            keep = np.flatnonzero(valid & ~v['spent'] & (v['coverage'] >= self.min_coverage))
        keep = keep[np.lexsort((v['flat'][keep], -v['coverage'][keep]))]
        return keep[:self.top_views]

    # -- costs ---------------------------------------------------------------------------------------------

    def _time(self, length, yaw_a, yaw_b):
        """FUEL's cost: the time of a leg, max(path / v_max, turn / yaw_rate) [s]."""
        return np.maximum(np.asarray(length) / self.v_max, np.abs(_wrap(np.asarray(yaw_b) - yaw_a)) / self.yaw_rate)

    def _search(self, view, ctx, sources):
        """Runs the Dijkstra search (up to path_limit) from the Regions `sources` (flat indices, passable)
        not searched from yet in this decision, all in one call."""
        if ctx['graph'] is None:
            ctx['graph'] = astar.region_graph(view.passable, view.res)
        graph, nodes = ctx['graph']
        rows = ctx['rows']
        todo = [int(f) for f in np.unique(sources) if int(f) not in rows]
        if todo:
            found = dijkstra(graph, directed=True, indices=np.searchsorted(nodes, todo), limit=self.path_limit)
            rows.update(zip(todo, found))

    def _legs(self, view, ctx, src, dst, src_xyz, dst_xyz):
        """(len(src), len(dst)) path lengths [m] between Regions (flat indices, all passable): the Dijkstra
        search on the passable Regions up to path_limit (from the smaller side: the graph is
        undirected); beyond it, the lower bound max(path_limit, straight line, difference of the costs
        from the current Region)."""
        flip = len(np.unique(dst)) < len(np.unique(src))
        a, b = (dst, src) if flip else (src, dst)
        self._search(view, ctx, a)
        nodes = ctx['graph'][1]
        cols = np.searchsorted(nodes, b)
        found = np.array([ctx['rows'][int(f)][cols] for f in a]).reshape(len(a), len(b))
        if flip:
            found = found.T
        c = view.costs.flat
        bound = np.maximum(np.linalg.norm(src_xyz[:, None, :] - dst_xyz[None, :, :], axis=2),
                           np.abs(c[src][:, None] - c[dst][None, :]))
        return np.where(np.isfinite(found), found, np.maximum(bound, self.path_limit))

    # -- the decision --------------------------------------------------------------------------------------

    def choose(self, view):
        """The next viewpoint as a Goal, or None (no Cell map or sensor yet, or no cluster has a viewpoint)."""
        self.last = None
        if view.cells is None or view.sensor is None:
            return None
        cells = view.cells
        mount = np.asarray(view.sensor.mount, dtype=np.float64)
        shape = view.passable.shape
        kz = np.arange(shape[2])
        m = np.floor((view.origin[2] + (kz + 0.5) * view.res + mount[2, 3] - cells.origin[2]) / cells.res)
        m = m.astype(np.int64)
        ok = (m >= 0) & (m < cells.states.shape[2])
        self.region_layers = kz[ok]
        self.frontiers.update(cells.states, cells.origin, cells.res, m[ok])
        grid = (shape, tuple(float(v) for v in view.origin), float(view.res))
        if grid != self._grid:  # another Region grid: the candidates' Regions are not its Regions
            self._grid = grid
            for cl in self.frontiers.clusters.values():
                cl.views = None
        scan = self.frontiers.prev
        layers = {}

        def layer(k):  # the blocking map of scan layer k: Free passes, Unknown and Occupied stop a ray
            if k not in layers:
                layers[k] = np.where(scan[:, :, k:k + 1] == FREE, FREE, OCCUPIED).astype(np.uint8)
            return layers[k]

        pos = None if view.pose is None else view.pose[0]
        current = tuple(int(v) for v in view.current)
        here = view.origin + (np.array(current) + 0.5) * view.res
        pos = here if pos is None else np.asarray(pos, dtype=np.float64)
        yaw = None if view.pose is None or view.pose[1] is None else float(view.pose[1])
        fan = self._fan(view.sensor)
        ctx = dict(mount=mount, cells=cells, fan=fan, layer=layer, yaw=yaw, graph=None, rows={},
                   current=int(np.ravel_multi_index(current, shape)) if all(0 <= c < n for c, n in zip(current, shape))
                   else -1)
        yaw_now = 0.0 if yaw is None else yaw

        # the clusters nearest first (straight line to their mean, ties: the older one); the first
        # max_tour with a viewpoint make the tour, so a decision scores no more than it needs
        clusters = [cl for cl in self.frontiers.clusters.values() if len(cl) >= self.cluster_min]
        z = view.origin[2] + (self.region_layers[[cl.layer for cl in clusters]] + 0.5) * view.res if clusters else []
        near = sorted(range(len(clusters)), key=lambda i: (
            math.hypot(clusters[i].mean[0] - pos[0], clusters[i].mean[1] - pos[1], z[i] - pos[2]), clusters[i].id))
        entries = []  # (cluster, viewpoint indices, representative index)
        for i in near:
            cl = clusters[i]
            idx = self._viewpoints(cl, view, ctx)
            if idx.size:
                far = np.linalg.norm(cl.views['centres'][idx] - pos, axis=1) >= self.min_candidate_dist
                entries.append((cl, idx, int(idx[np.argmax(far)] if far.any() else idx[0])))
                if len(entries) == self.max_tour:
                    break
        self.last = dict(tour=[], refined=[], why='', clusters=len(self.frontiers.clusters), matrix=None)
        if not entries:
            self.last['why'] = 'no cluster has a viewpoint'
            return None

        def body_yaw(cl, i):
            return float(_wrap(cl.views['facing'][i] - fan[1]))

        def xyz(e):
            return e[0].views['centres'][e[2]]

        flat = np.array([e[0].views['flat'][e[2]] for e in entries])
        t0 = self._time(view.costs.flat[flat], yaw_now, [body_yaw(e[0], e[2]) for e in entries])
        n = len(entries)
        if n == 1:
            order = [0]
        else:
            centres = np.array([xyz(e) for e in entries])
            yaws = np.array([body_yaw(e[0], e[2]) for e in entries])
            legs = self._legs(view, ctx, flat, flat, centres, centres)
            times = self._time(legs, yaws[:, None], yaws[None, :])
            np.fill_diagonal(times, 0.0)
            matrix = np.zeros((n + 1, n + 1))
            matrix[0, 1:] = t0
            matrix[1:, 1:] = times  # the column back to the start stays 0: the tour is open (FUEL's ATSP)
            weights = np.rint(matrix * SCALE)
            self.last['matrix'] = weights
            if not (np.all(np.isfinite(weights)) and weights.min() >= 0 and weights.max() <= MAX_WEIGHT):
                return self._nearest(entries, view, body_yaw, 'the tour problem is degenerate (weights outside '
                                     '0 .. %d)' % MAX_WEIGHT)
            try:
                tour = [int(i) for i in solve_tour(weights.astype(np.int64), self.tsp_runs)]
            except Exception as e:  # the solver's own failure: fly on, never crash
                return self._nearest(entries, view, body_yaw, 'the TSP solver failed (%s: %s)' % (type(e).__name__, e))
            if sorted(tour) != list(range(n + 1)):
                return self._nearest(entries, view, body_yaw, 'the TSP solver returned %r, not a tour of %d nodes'
                                     % (tour, n + 1))
            start = tour.index(0)
            order = [i - 1 for i in tour[start + 1:] + tour[:start]]
        self.last['tour'] = [entries[i][0].id for i in order]
        return self._refine([entries[i] for i in order], view, ctx, pos, yaw_now, body_yaw)

    def _refine(self, tour, view, ctx, pos, yaw_now, body_yaw):
        """FUEL's local refinement: one viewpoint for each of the next few clusters by a shortest-path
        search from the quadrotor through them; the first is the goal."""
        chosen = []
        for e in tour[:self.refined_num]:
            chosen.append(e)
            if np.linalg.norm(e[0].views['centres'][e[2]] - pos) > self.refined_radius and len(chosen) >= 2:
                break
        groups = []
        for cl, idx, _ in chosen:
            cov = cl.views['coverage'][idx]
            keep = cov > self.max_decay * cov[0]
            keep[0] = True
            g = idx[keep]
            far = np.linalg.norm(cl.views['centres'][g] - pos, axis=1) >= self.min_candidate_dist
            groups.append(g[far] if far.any() else g)
        if len(groups) > 1:
            groups[-1] = groups[-1][:1]  # FUEL: only the first viewpoint of the last cluster
        sides = []  # each transition's smaller side: one Dijkstra call for all of them
        for a in range(1, len(groups)):
            fa, fb = chosen[a - 1][0].views['flat'][groups[a - 1]], chosen[a][0].views['flat'][groups[a]]
            sides.append(fb if len(np.unique(fb)) < len(np.unique(fa)) else fa)
        if sides:
            self._search(view, ctx, np.concatenate(sides))
        c = view.costs.flat
        cl0 = chosen[0][0]
        yaws = np.array([body_yaw(cl0, i) for i in groups[0]])
        best = self._time(c[cl0.views['flat'][groups[0]]], yaw_now, yaws)
        parents = []
        for a in range(1, len(groups)):
            ca, cb = chosen[a - 1][0], chosen[a][0]
            ga, gb = groups[a - 1], groups[a]
            legs = self._legs(view, ctx, ca.views['flat'][ga], cb.views['flat'][gb], ca.views['centres'][ga],
                              cb.views['centres'][gb])
            yb = np.array([body_yaw(cb, i) for i in gb])
            total = best[:, None] + self._time(legs, yaws[:, None], yb[None, :])
            parents.append(np.argmin(total, axis=0))
            best, yaws = total[parents[-1], np.arange(len(gb))], yb
        pick = int(np.argmin(best))
        picks = [pick]
        for p in reversed(parents):
            pick = int(p[pick])
            picks.append(pick)
        picks.reverse()
        self.last['refined'] = [(e[0].id, int(g[i])) for e, g, i in zip(chosen, groups, picks)]
        first, i = chosen[0][0], int(groups[0][picks[0]])
        return self._goal(first, i, body_yaw)

    def _nearest(self, entries, view, body_yaw, why):
        """The fallback of a failed tour: the viewpoint of lowest path cost (each cluster's viewpoint
        the tour would use, as min_candidate_dist has it; ties: more coverage, then the older cluster)."""
        if not self._warned:
            LOG.warning('fuel: %s; flying to the nearest viewpoint instead (said once per trial)', why)
            self._warned = True
        self.last['why'] = why
        costs = [float(view.costs.flat[e[0].views['flat'][e[2]]]) for e in entries]
        cover = [float(e[0].views['coverage'][e[2]]) for e in entries]
        best = min(range(len(entries)), key=lambda i: (costs[i], -cover[i], entries[i][0].id))
        cl, _, i = entries[best]
        self.last['tour'] = [cl.id]
        return self._goal(cl, i, body_yaw)

    def _goal(self, cl, i, body_yaw):
        x, y, z = cl.views['centres'][i]
        goal = Goal(float(x), float(y), float(z), body_yaw(cl, i))
        self.last['goal'] = goal
        return goal
