"""Shortest paths on the Region grid (docs/nodes.md, `astar_planner`). numpy/scipy only, ROS-free.

The graph: one node per Region the caller lets the quadrotor occupy (``passable``, optionally
``| allow``), 26-connected, every edge weighted by its Euclidean length ``|d| * res`` [m] (1, sqrt 2 or
sqrt 3 Regions). The seed code used the search depth as the step cost, which makes a diagonal as cheap
as a straight step and the "shortest" path a staircase; this module does not.

A diagonal step is allowed only if every Region it sweeps past is traversable too (the face and
edge neighbours between its ends: no corner cutting). The inflation only guarantees clearance
around Region centres and straight hops between them; a diagonal past a blocked corner let a
trial clip the duck.

Failure is reported, never raised: :func:`astar` returns a :class:`PathResult`, a 2-tuple
``(path, cost)`` (so ``path, cost = astar(...)`` works) whose ``path`` is None and ``cost`` inf when
there is no path, with the reason in ``.reason`` — the planner node copies it to its service answer.
"""
import heapq
import logging
import math

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

LOG = logging.getLogger(__name__)

#: The 26 neighbour offsets (di, dj, dk), (26, 3) int.
OFFSETS = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)
                    if (i, j, k) != (0, 0, 0)], dtype=np.int64)


def _between(d):
    """The offsets a step d passes beside: d with a non-empty proper subset of its non-zero
    components zeroed (none for a straight step, 2 for a 2-D diagonal, 6 for a 3-D one)."""
    axes = [a for a in range(3) if d[a]]
    out = []
    for mask in range(1, 2 ** len(axes) - 1):
        e = [0, 0, 0]
        for b, a in enumerate(axes):
            if mask >> b & 1:
                e[a] = int(d[a])
        out.append(tuple(e))
    return out


#: For each of OFFSETS, the offsets that must be traversable too for the step to be allowed.
BETWEEN = [_between(d) for d in OFFSETS.tolist()]


class PathResult(tuple):
    """The answer of :func:`astar`: unpacks as ``(path, cost)``.

    Attributes:
        path (list of tuple or None): Region indices (i, j, k) from start to goal, both included;
            None when there is no path.
        cost (float): path length [m] (``res`` times the sum of the step lengths); inf without a path.
        reason (str): '' on success, else why there is no path (start/goal outside the grid, not
            passable, not connected).
        expanded (int): nodes A* took off its queue (0 when refused before the search).
    """

    def __new__(cls, path, cost, reason='', expanded=0):
        self = super().__new__(cls, (path, cost))
        self.reason = reason
        self.expanded = expanded
        return self

    @property
    def path(self):
        return self[0]

    @property
    def cost(self):
        return self[1]

    @property
    def ok(self):
        """bool: True when a path was found."""
        return self[0] is not None

    def __repr__(self):
        n = 'None' if self[0] is None else '%d Regions' % len(self[0])
        return 'PathResult(path=%s, cost=%.3f, reason=%r)' % (n, self[1], self.reason)


def traversable(passable, allow=None):
    """The mask the searches run on: ``passable | allow``.

    Args:
        passable (np.ndarray): (rx, ry, rz) bool, Free and not inflated.
        allow (np.ndarray or None): (rx, ry, rz) bool, extra Regions the caller lets the path cross
            (e.g. Unknown ones).

    Returns:
        np.ndarray: (rx, ry, rz) bool.
    """
    mask = np.asarray(passable, dtype=bool)
    if allow is not None:
        allow = np.asarray(allow, dtype=bool)
        if allow.shape != mask.shape:
            raise ValueError('allow has shape %s, passable %s' % (allow.shape, mask.shape))
        mask = mask | allow
    return mask


def _check_end(name, idx, mask):
    """'' when Region idx (3,) is inside the grid and traversable, else the reason."""
    idx = tuple(int(v) for v in idx)
    if len(idx) != 3 or any(v < 0 or v >= n for v, n in zip(idx, mask.shape)):
        return '%s Region %s is outside the grid %s' % (name, idx, mask.shape)
    if not mask[idx]:
        return '%s Region %s is not passable (occupied, inflated or unknown)' % (name, idx)
    return ''


def astar(passable, start, goal, res=1.0, allow=None):
    """A* from one Region to another through traversable Regions, 26-connected.

    Step cost is the Euclidean step length times ``res``; the heuristic is the Euclidean distance
    between Region centres times ``res`` (admissible and consistent), so the cost equals the
    Dijkstra shortest-path cost. Ties in f are broken towards larger g (deeper nodes first), which
    cuts the expansions on open grids.

    Args:
        passable (np.ndarray): (rx, ry, rz) bool, Regions the quadrotor may occupy.
        start (array-like): (3,) int Region index.
        goal (array-like): (3,) int Region index.
        res (float): Region edge length [m].
        allow (np.ndarray or None): (rx, ry, rz) bool, extra traversable Regions (e.g. Unknown).

    Returns:
        PathResult: ``(path, cost)``; path a list of (3,) int tuples start..goal, or None with
        ``.reason`` set and cost inf.
    """
    mask = traversable(passable, allow)
    if mask.ndim != 3:
        raise ValueError('passable must be 3-D, got shape %s' % (mask.shape,))
    for name, idx in (('start', start), ('goal', goal)):
        reason = _check_end(name, idx, mask)
        if reason:
            return PathResult(None, math.inf, reason)
    start = tuple(int(v) for v in start)
    goal = tuple(int(v) for v in goal)
    if start == goal:
        return PathResult([start], 0.0, '', 0)

    # A False border of one Region lets the inner loop skip bounds checks.
    rx, ry, rz = mask.shape
    sy, sz = ry + 2, rz + 2
    syz = sy * sz
    free = bytes(np.pad(mask, 1).astype(np.uint8).tobytes())
    ok = bytearray(free)  # traversable and not yet closed
    flat = lambda d: int(d[0] * syz + d[1] * sz + d[2])  # noqa: E731
    nbrs = [(flat(d), float(math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2) * res), tuple(flat(e) for e in between))
            for d, between in zip(OFFSETS.tolist(), BETWEEN)]
    s = (start[0] + 1) * syz + (start[1] + 1) * sz + start[2] + 1
    t = (goal[0] + 1) * syz + (goal[1] + 1) * sz + goal[2] + 1
    gx, gy, gz = goal[0] + 1, goal[1] + 1, goal[2] + 1

    g_score = {s: 0.0}
    parent = {s: -1}
    heap = [(math.dist(start, goal) * res, 0.0, s)]
    pop, push, sqrt = heapq.heappop, heapq.heappush, math.sqrt
    expanded = 0
    while heap:
        _, neg_g, n = pop(heap)
        g = -neg_g
        if g > g_score[n]:
            continue  # a stale entry: n was reached more cheaply later
        expanded += 1
        if n == t:
            break
        ok[n] = 0  # closed; with a consistent heuristic a closed node is never improved
        for off, c, between in nbrs:
            m = n + off
            if not ok[m]:
                continue
            if between and not all(free[n + b] for b in between):
                continue
            ng = g + c
            old = g_score.get(m)
            if old is None or ng < old:
                g_score[m] = ng
                parent[m] = n
                x, r = divmod(m, syz)
                y, z = divmod(r, sz)
                push(heap, (ng + sqrt((x - gx) ** 2 + (y - gy) ** 2 + (z - gz) ** 2) * res, -ng, m))
    else:
        return PathResult(None, math.inf, 'goal Region %s is not connected to start Region %s through '
                          'passable Regions' % (goal, start), expanded)

    path = []
    n = t
    while n != -1:
        x, r = divmod(n, syz)
        y, z = divmod(r, sz)
        path.append((x - 1, y - 1, z - 1))
        n = parent[n]
    path.reverse()
    return PathResult(path, g_score[t], '', expanded)


def region_graph(mask, res=1.0):
    """The 26-connected Region graph of a mask, built without Python loops over Regions.

    Args:
        mask (np.ndarray): (rx, ry, rz) bool, traversable Regions.
        res (float): Region edge length [m].

    Returns:
        tuple: (graph, nodes) — graph a (V, V) scipy.sparse.csr_matrix of edge lengths [m], both
        directions stored (symmetric; use ``directed=True``, which skips scipy's symmetrising copy);
        nodes (V,) int flat indices (C order, ascending) of the traversable Regions, node v being
        Region ``np.unravel_index(nodes[v], mask.shape)``.
    """
    mask = np.asarray(mask, dtype=bool)
    nodes = np.flatnonzero(mask)
    # In the grid padded by one False Region every neighbour index is valid; padding keeps the C
    # order, and the padded flat offsets of OFFSETS increase, so each row's columns come out sorted.
    # int32 throughout: the CSR arrays scipy wants, and half the memory traffic.
    padded = np.pad(mask, 1).ravel()
    pshape = tuple(n + 2 for n in mask.shape)
    pnodes = np.flatnonzero(padded).astype(np.int32)
    label = np.full(padded.size, -1, dtype=np.int32)
    label[pnodes] = np.arange(pnodes.size, dtype=np.int32)
    offsets = (OFFSETS @ np.array([pshape[1] * pshape[2], pshape[2], 1])).astype(np.int32)
    lengths = np.sqrt((OFFSETS ** 2).sum(axis=1)) * res
    nbr = pnodes[:, None] + offsets[None, :]                  # (V, 26) padded flat indices
    valid = padded.take(nbr)
    strides = np.array([pshape[1] * pshape[2], pshape[2], 1])
    for o, between in enumerate(BETWEEN):
        for e in between:   # no corner cutting, as in astar()
            valid[:, o] &= padded.take(pnodes + int(np.dot(e, strides)))
    sel = np.flatnonzero(valid)
    indices = label.take(nbr.ravel().take(sel))
    data = lengths.take(sel % len(offsets))
    indptr = np.zeros(pnodes.size + 1, dtype=np.int32)
    np.cumsum(np.count_nonzero(valid, axis=1), out=indptr[1:])
    graph = csr_matrix((data, indices, indptr), shape=(pnodes.size, pnodes.size))
    return graph, nodes


def costs_from(passable, start, res=1.0, allow=None):
    """Shortest 26-connected path cost from one Region to every Region (scipy Dijkstra).

    Args:
        passable (np.ndarray): (rx, ry, rz) bool.
        start (array-like): (3,) int Region index.
        res (float): Region edge length [m].
        allow (np.ndarray or None): (rx, ry, rz) bool, extra traversable Regions, as in :func:`astar`.

    Returns:
        np.ndarray: (rx, ry, rz) float64 path costs [m]; 0 at start, inf where unreachable. All inf
        (and a debug log) when start is outside the grid or not traversable — the same refusal as
        :func:`astar`, so a goal ranked finite here is one A* will find.
    """
    mask = traversable(passable, allow)
    costs = np.full(mask.shape, np.inf)
    reason = _check_end('start', start, mask)
    if reason:
        LOG.debug('costs_from: %s', reason)
        return costs
    graph, nodes = region_graph(mask, res)
    source = int(np.searchsorted(nodes, np.ravel_multi_index(tuple(int(v) for v in start), mask.shape)))
    costs.flat[nodes] = dijkstra(graph, directed=True, indices=source)
    return costs


def nearest_passable(passable, idx, max_radius=2):
    """The traversable Region nearest to idx (Euclidean in Region units), for snapping a start.

    Args:
        passable (np.ndarray): (rx, ry, rz) bool.
        idx (array-like): (3,) int Region index, may lie outside the grid.
        max_radius (int): search a cube of this half-width [Regions].

    Returns:
        tuple or None: (3,) int Region index, idx itself if traversable, None if none is near.
    """
    mask = np.asarray(passable, dtype=bool)
    idx = np.asarray(idx, dtype=np.int64)
    lo = np.maximum(idx - max_radius, 0)
    hi = np.minimum(idx + max_radius + 1, mask.shape)
    if np.any(hi <= lo):
        return None
    sub = np.argwhere(mask[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]]) + lo
    if sub.size == 0:
        return None
    best = sub[np.argmin(((sub - idx) ** 2).sum(axis=1))]
    return tuple(int(v) for v in best)


def point_to_region(point, origin, res):
    """Region index (3,) int of a world point (3,) [m] (may lie outside the grid)."""
    return tuple(int(v) for v in np.floor((np.asarray(point, dtype=np.float64) - origin) / res))


def path_to_points(path, origin, res):
    """Region centres of a path.

    Args:
        path (sequence): N Region indices (3,) int.
        origin (array-like): (3,) min corner of Region (0, 0, 0) [m].
        res (float): Region edge length [m].

    Returns:
        np.ndarray: (N, 3) float64 world points [m], ``origin + (idx + 0.5) * res``.
    """
    idx = np.asarray(path, dtype=np.float64).reshape(-1, 3)
    return np.asarray(origin, dtype=np.float64) + (idx + 0.5) * res
