"""FUEL's frontier information structure on the Cell map's scan layers, kept up to date incrementally.
ROS-free; the bookkeeping of :mod:`uav_explorer.planning.strategies.fuel` (docs/fuel.md).

A *scan layer* is the Cell layer the LIDAR's plane lies in when the body hovers at the centre of a
Region layer (the path planner flies between Region centres): one per Region layer. A level 2-D scan
sees nothing else, so frontiers are looked for there alone, and "next to Unknown" means a face
neighbour in the same layer: a Free Cell whose only Unknown neighbours are above or below stays so
whatever a level scan at its height does (FUEL, with a 3-D camera, counts all six).

Clusters (:class:`Cluster`) are grown from frontier Cells by region growing (8-connected in their
layer), and one whose Cells reach farther than ``size_xy`` from its mean (x, y) is split in two along
its principal axis (PCA), again until none does — FUEL's ``splitHorizontally``. On each update only
what may have changed is redone (FUEL's ``searchFrontiers``): the box of the Cells that changed since
the last update, grown by one Cell, is scanned; a cluster with a Cell there that is no longer a
frontier, or touched by a new frontier Cell (it would grow, or join another), is removed, and its
Cells that are still frontiers are grown again together with the new ones — so a cluster that grows
past the size limit splits, two joined by new frontier Cells merge, and one whose Cells all became
known disappears. Every other cluster is kept as it was, with its id and its viewpoints.
"""
import math

import numba
import numpy as np

from uav_explorer.core.status import FREE, UNKNOWN


@numba.njit(cache=True, nogil=True)
def _is_frontier(states, i, j, k):
    """A Free Cell with an Unknown face neighbour in its layer (k indexes the scan layers)."""
    if states[i, j, k] != FREE:
        return False
    nx, ny = states.shape[0], states.shape[1]
    return ((i > 0 and states[i - 1, j, k] == UNKNOWN) or (i + 1 < nx and states[i + 1, j, k] == UNKNOWN)
            or (j > 0 and states[i, j - 1, k] == UNKNOWN) or (j + 1 < ny and states[i, j + 1, k] == UNKNOWN))


@numba.njit(cache=True, nogil=True)
def frontier_layers(states):
    """(nx, ny, L) bool: the frontier Cells of (nx, ny, L) scan-layer states (for tests and checks)."""
    nx, ny, nl = states.shape
    out = np.zeros(states.shape, np.bool_)
    for i in range(nx):
        for j in range(ny):
            for k in range(nl):
                out[i, j, k] = _is_frontier(states, i, j, k)
    return out


@numba.njit(cache=True, nogil=True)
def _stale(states, labels, boxes, n_ids):
    """Which clusters the changes remove: (n_ids,) bool.

    A cluster is stale when one of its Cells inside a box is no longer a frontier, or a frontier Cell
    of no cluster inside a box is 8-adjacent to one of its Cells. boxes: (B, 5) int (layer, i0, i1,
    j0, j1), half-open, the Cells whose frontier state may have changed.
    """
    nx, ny = states.shape[0], states.shape[1]
    stale = np.zeros(n_ids, np.bool_)
    for b in range(boxes.shape[0]):
        k, i0, i1, j0, j1 = boxes[b, 0], boxes[b, 1], boxes[b, 2], boxes[b, 3], boxes[b, 4]
        for i in range(i0, i1):
            for j in range(j0, j1):
                lab = labels[i, j, k]
                f = _is_frontier(states, i, j, k)
                if lab >= 0:
                    if not f:
                        stale[lab] = True
                elif f:
                    for di in range(-1, 2):
                        for dj in range(-1, 2):
                            a, c = i + di, j + dj
                            if 0 <= a < nx and 0 <= c < ny and labels[a, c, k] >= 0:
                                stale[labels[a, c, k]] = True
    return stale


@numba.njit(cache=True, nogil=True)
def _bfs(states, labels, i, j, k, cells, n):
    """Grows one component from the frontier Cell (i, j, k) into cells[n:]; returns the new end."""
    nx, ny, nl = states.shape
    labels[i, j, k] = -2
    cells[n] = (i * ny + j) * nl + k
    head = n
    n += 1
    while head < n:
        f = cells[head] // nl
        head += 1
        ci, cj = f // ny, f % ny
        for di in range(-1, 2):
            for dj in range(-1, 2):
                a, e = ci + di, cj + dj
                if 0 <= a < nx and 0 <= e < ny and labels[a, e, k] == -1 and _is_frontier(states, a, e, k):
                    labels[a, e, k] = -2
                    cells[n] = (a * ny + e) * nl + k
                    n += 1
    return n


@numba.njit(cache=True, nogil=True)
def _grow(states, labels, boxes, seeds):
    """Region growing from the unlabelled frontier Cells at the seeds, then in the boxes.

    Every Cell grown is labelled -2 (the caller gives the real ids). Returns (cells (N,) int64 flat
    indices ``(i * ny + j) * L + k`` in growing order, starts (C + 1,) int64: component c is
    ``cells[starts[c]:starts[c + 1]]``).
    """
    nx, ny, nl = states.shape
    cells = np.empty(nx * ny * nl, np.int64)
    starts = [0]
    n = 0
    for s in range(seeds.shape[0]):
        i, j, k = seeds[s, 0], seeds[s, 1], seeds[s, 2]
        if labels[i, j, k] == -1 and _is_frontier(states, i, j, k):
            n = _bfs(states, labels, i, j, k, cells, n)
            starts.append(n)
    for b in range(boxes.shape[0]):
        k = boxes[b, 0]
        for i in range(boxes[b, 1], boxes[b, 2]):
            for j in range(boxes[b, 3], boxes[b, 4]):
                if labels[i, j, k] == -1 and _is_frontier(states, i, j, k):
                    n = _bfs(states, labels, i, j, k, cells, n)
                    starts.append(n)
    return cells[:n].copy(), np.array(starts, np.int64)


def split(xy, size_xy):
    """FUEL's horizontal split: index arrays into xy (N, 2) [m], each part within size_xy of its mean.

    A part with a point farther than size_xy from its mean (x, y) is cut in two by the line through
    the mean across its first principal axis (the eigenvector of the largest eigenvalue of the
    covariance), and each half again. Returns: list of (n,) int arrays, ascending.
    """
    span = xy.max(axis=0) - xy.min(axis=0)
    if span[0] * span[0] + span[1] * span[1] <= size_xy * size_xy:
        return [np.arange(len(xy))]  # no point of it can be farther than its box's diagonal from its mean
    out = []
    stack = [np.arange(len(xy))]
    while stack:
        idx = stack.pop()
        d = xy[idx] - xy[idx].mean(axis=0)
        dx, dy = d[:, 0], d[:, 1]
        if len(idx) < 2 or np.max(dx * dx + dy * dy) <= size_xy * size_xy:
            out.append(idx)
            continue
        # the first principal axis of the 2 x 2 covariance, in closed form
        theta = 0.5 * math.atan2(2.0 * float(dx @ dy), float(dx @ dx - dy @ dy))
        side = dx * math.cos(theta) + dy * math.sin(theta) >= 0
        if side.all() or not side.any():  # cannot happen for a spread part; never loop
            out.append(idx)
            continue
        stack += [idx[~side], idx[side]]  # the positive half is popped (and numbered) first
    return sorted(out, key=lambda a: int(a[0]))


class Cluster:
    """One frontier cluster in one scan layer.

    Attributes:
        id (int): unique over the trial; a cluster grown again gets a new one.
        layer (int): index into the scan layers (= its Region layer's index among them).
        cells (np.ndarray): (N, 2) int Cell indices (i, j) in that layer.
        xy (np.ndarray): (N, 2) [m] their centres. mean (np.ndarray): (2,) [m].
        box (tuple): (i0, i1, j0, j1) half-open Cell box.
        views (dict or None): its viewpoint candidates, made and filled by the strategy.
    """

    __slots__ = ('id', 'layer', 'cells', 'xy', 'mean', 'box', 'views')

    def __init__(self, cid, layer, cells, xy):
        self.id, self.layer, self.cells, self.xy = int(cid), int(layer), cells, xy
        self.mean = xy.mean(axis=0)
        lo, hi = cells.min(axis=0), cells.max(axis=0)
        self.box = (int(lo[0]), int(hi[0]) + 1, int(lo[1]), int(hi[1]) + 1)
        self.views = None

    def __len__(self):
        return len(self.cells)

    def __repr__(self):
        return 'Cluster(id=%d, layer=%d, %d Cells, mean=(%.2f, %.2f))' % (
            self.id, self.layer, len(self.cells), self.mean[0], self.mean[1])


class FrontierClusters:
    """The frontier clusters of a Cell map's scan layers, updated from one map to the next.

    Args:
        size_xy (float): [m] FUEL's cluster_size_xy, the split limit.

    Attributes:
        clusters (dict): id -> Cluster, in the order they were made.
        removed, added (list of int): the ids the last update removed and made.
    """

    def __init__(self, size_xy):
        self.size_xy = float(size_xy)
        self.clusters = {}
        self.next_id = 0
        self.key = None       # (shape, origin, res, layers) the state below belongs to
        self.prev = None      # (nx, ny, L) uint8 the scan layers at the last update
        self.labels = None    # (nx, ny, L) int32 cluster id per Cell, -1 none
        self.removed, self.added = [], []

    def update(self, states, origin, res, layers):
        """Bring the clusters up to the map.

        Args:
            states (np.ndarray): (nx, ny, nz) uint8 Cell states. origin (3,) [m], res [m]: the Cell map's.
            layers (sequence of int): the scan layers' Cell layer indices (each in range(nz)).

        Returns:
            bool: whether anything changed (clusters removed or added).
        """
        layers = tuple(int(m) for m in layers)
        key = (states.shape, tuple(float(v) for v in origin), float(res), layers)
        scan = np.ascontiguousarray(states[:, :, list(layers)], dtype=np.uint8)
        nx, ny, nl = scan.shape
        self.removed, self.added = [], []
        if key != self.key:  # a new map (or first call): everything is new
            self.key, self.origin, self.res = key, np.asarray(origin, np.float64), float(res)
            self.removed = list(self.clusters)
            self.clusters = {}
            self.labels = np.full(scan.shape, -1, np.int32)
            boxes = np.array([(k, 0, nx, 0, ny) for k in range(nl)], np.int64).reshape(-1, 5)
        else:
            changed = self.prev != scan
            boxes = []
            for k in range(nl):
                rows = np.flatnonzero(changed[:, :, k].any(axis=1))
                if rows.size == 0:
                    continue
                cols = np.flatnonzero(changed[rows[0]:rows[-1] + 1, :, k].any(axis=0))
                # a Cell's frontier state depends on its four neighbours: one Cell round the change
                boxes.append((k, max(rows[0] - 1, 0), min(rows[-1] + 2, nx),
                              max(cols[0] - 1, 0), min(cols[-1] + 2, ny)))
            boxes = np.array(boxes, np.int64).reshape(-1, 5)
        self.prev = scan
        if len(boxes) == 0:
            return False
        seeds = np.zeros((0, 3), np.int64)
        if self.clusters:
            stale = np.flatnonzero(_stale(scan, self.labels, boxes, self.next_id))
            gone = [int(c) for c in stale if int(c) in self.clusters]
            if gone:
                parts = []
                for cid in gone:
                    cl = self.clusters.pop(cid)
                    self.labels[cl.cells[:, 0], cl.cells[:, 1], cl.layer] = -1
                    parts.append(np.column_stack([cl.cells, np.full(len(cl.cells), cl.layer)]))
                seeds = np.concatenate(parts).astype(np.int64)
                self.removed = gone
        flat, starts = _grow(scan, self.labels, boxes, seeds)
        # each component's Cells in index order (flat order is (i, j) order within a layer), so that
        # nothing downstream hangs on the order the growing met them
        flat = flat[np.lexsort((flat, np.repeat(np.arange(len(starts) - 1), np.diff(starts))))]
        ij = np.column_stack([(flat // nl) // ny, (flat // nl) % ny])
        ks = flat % nl
        xys = self.origin[:2] + (ij + 0.5) * self.res
        for c in range(len(starts) - 1):
            sel = slice(int(starts[c]), int(starts[c + 1]))
            cells, xy, k = ij[sel], xys[sel], int(ks[starts[c]])
            for part in split(xy, self.size_xy):
                cl = Cluster(self.next_id, k, cells[part], xy[part])
                self.next_id += 1
                self.labels[cl.cells[:, 0], cl.cells[:, 1], k] = cl.id
                self.clusters[cl.id] = cl
                self.added.append(cl.id)
        return bool(self.removed or self.added)
