"""Batched OctoMap integration: many scans' voxel updates merged into few ``updateNodes`` calls.

ROS-free. ``OcTree.insertPointCloud`` spends ~340 ns on every voxel of every scan, and successive
scans (40 Hz) update largely the same voxels. A voxel that only gets misses (or only hits) over a
batch of scans ends at exactly clamp(L + m * miss_log) -- the result of m sequential clamped updates,
because clamping is monotone -- so one ``updateNodes(centres, m * miss_log)`` per distinct m replaces
m updates of each voxel. Voxels with both hits and misses within the batch (rare: grazing surfaces)
get their updates scan by scan, in order. The leaf values then equal those of inserting the scans
one by one, up to float32 rounding of the summed update (~1e-7).

Per-scan semantics are octomap's ``insertPointCloud`` (``OccupancyOcTreeBase::computeUpdate``):

- a hit within ``max_range`` (or any hit if ``max_range < 0``) marks its voxel occupied and the voxels
  on the way free (from the origin's voxel, without the hit's);
- a hit beyond ``max_range`` clears the voxels up to the point at ``max_range`` on its beam, without
  that point's voxel, and marks nothing occupied;
- ``clear_ends`` (beams without a return, already cut to the range the caller wants) clear every
  voxel on the way including their end voxel;
- within one scan each voxel is updated at most once, and occupied wins over free.

Coordinates are rounded to float32 first, as octomap's point clouds are. The voxel sets come from
:mod:`uav_explorer.mapping.raycast` (exact traversal) on a grid aligned with the OcTree's (boundaries at
multiples of the resolution). They match octomap's own key-space DDA except on rays that graze a voxel
edge or corner within rounding (measured: 0-2 voxels of 1.5 M known after 60 random scans).

Bounds: only voxels inside the inserter's grid are updated. The grid is the explicit ``lo``/``hi``
box, intersected with the tree's bounding box when ``tree.useBBXLimit(True)`` is on (octomap's
inclusive key range). Inside the grid, every voxel of every beam is updated. octomap's own BBX mode
differs: it skips beams whose hit lies outside the box, and beams beyond max_range, entirely.

The inserter also mirrors every leaf's log-odds in a float32 array, bit for bit what octomap
computes, so :meth:`MergedInserter.occupied_centers` costs a few ms where walking the tree's leaves
costs tens to hundreds. ``OcTree.writeBinary()`` converts the tree to maximum likelihood and prunes it
in place (C++ ``AbstractOccupancyOcTree::writeBinary``); save through :meth:`MergedInserter.save`,
which keeps the mirror in step.
"""
import logging

import numpy as np

from uav_explorer.mapping import raycast, raycast_jit
LOG = logging.getLogger(__name__)

_NONE = np.zeros((0, 3))
_NO_VALUES = np.zeros(0, np.float32)


def _points(a):
    """(N, 3) float64 rounded through float32, finite rows only."""
    a = np.asarray(a, dtype=np.float32).reshape(-1, 3).astype(np.float64)
    ok = np.isfinite(a).all(axis=1)
    return a if ok.all() else a[ok]


def tree_grid(tree, lo=None, hi=None):
    """The grid of voxels an inserter may update: ``lo``/``hi`` intersected with the tree's BBX.

    Args:
        tree (octomap.OcTree): its resolution and, when ``bbxSet()``, its BBX.
        lo, hi (array-like or None): (3,) box [m]; voxels are inside when they overlap it.

    Returns:
        raycast.GridSpec: whose ``lo`` is a multiple of the resolution, so its cells are the tree's.

    Raises:
        ValueError: neither bounds nor a tree BBX, or an empty intersection.
    """
    res = tree.getResolution()
    first, last = None, None  # inclusive voxel index range
    if lo is not None or hi is not None:
        if lo is None or hi is None:
            raise ValueError('MergedInserter: give both lo and hi')
        first = np.floor(np.asarray(lo, dtype=np.float64) / res + 1e-9).astype(np.int64)
        last = np.ceil(np.asarray(hi, dtype=np.float64) / res - 1e-9).astype(np.int64) - 1
    if tree.bbxSet():
        bfirst = np.floor(tree.getBBXMin() * (1.0 / res)).astype(np.int64)  # as octomap coordToKey
        blast = np.floor(tree.getBBXMax() * (1.0 / res)).astype(np.int64)
        first = bfirst if first is None else np.maximum(first, bfirst)
        last = blast if last is None else np.minimum(last, blast)
    if first is None:
        raise ValueError('MergedInserter: needs bounds (lo, hi) or a tree with useBBXLimit(True)')
    if np.any(last < first):
        raise ValueError('MergedInserter: the bounds and the tree BBX do not overlap')
    return raycast.GridSpec(first * res, res, last - first + 1)


class MergedInserter:
    """Integrates scans into an OcTree in batches (see the module docstring for the semantics).

    Call :meth:`flush` before the tree is read, published or saved; it also runs by itself every
    ``batch`` scans.

    Args:
        tree (octomap.OcTree): the map; its sensor model (hit, miss, clamping) is used as it is.
        batch (int): scans per flush, 1..255.
        max_range (float): [m]; hits farther than this only clear free space up to it; < 0: no limit.
        lo, hi (array-like or None): (3,) bounds of the updated volume [m] (see :func:`tree_grid`).
        lazy_eval (bool): pass lazy_eval to updateNodes and run ``updateInnerOccupancy()`` after each
            flush. Cheaper per voxel, but the python binding cannot prune the tree afterwards
            (``prune()`` is not exposed): free space stays at full resolution (~5x the leaves on the
            room benchmark, no faster overall). False prunes as it goes, like
            ``insertPointCloud(lazy_eval=False)``; the leaf values are the same either way.

    Attributes:
        spec (raycast.GridSpec): the voxels that may be updated.
        pending (int): scans added since the last flush.
    """

    def __init__(self, tree, batch=20, max_range=-1.0, lo=None, hi=None, lazy_eval=False):
        if not 1 <= int(batch) <= 255:
            raise ValueError('MergedInserter: batch must be in 1..255, got %r' % (batch,))
        self.tree = tree
        self.batch = int(batch)
        self.max_range = float(max_range)
        self.lazy_eval = bool(lazy_eval)
        self.spec = tree_grid(tree, lo, hi)
        n = self.spec.size
        self._hits = np.zeros(n, np.uint8)
        self._misses = np.zeros(n, np.uint8)
        self._state = np.zeros(n, np.uint8)  # 1: touched in this batch, 2: touched and mixed
        self._touched = []
        self._scans = []
        self.pending = 0
        # The leaf log-odds mirrored in float32, as octomap computes them (NaN: unknown); only sound
        # when this inserter is the tree's only writer from empty.
        self._values = np.full(n, np.nan, np.float32) if tree.size() == 0 else None
        # clamping bounds as octomap stores them (float32), for skipping updates that change nothing
        self._l_min = np.float32(tree.getClampingThresMinLog())
        self._l_max = np.float32(tree.getClampingThresMaxLog())
        LOG.debug('merged inserter on %r, batch %d', self.spec, self.batch)

    def scan_sets(self, origin, hits, clear_ends=None):
        """One scan's voxel update sets (octomap's per-scan semantics), without touching the tree.

        Args:
            origin (array-like): (3,) sensor origin [m].
            hits (array-like): (N, 3) beam returns [m].
            clear_ends (array-like or None): (M, 3) ends of no-return beams [m].

        Returns:
            (free, occupied): (F,), (O,) int64 disjoint linear indices into ``spec``.
        """
        spec = self.spec
        o = _points(origin).reshape(3)
        hits = _points(hits)
        clear = _NONE if clear_ends is None else _points(clear_ends)
        cut = _NONE
        if self.max_range >= 0 and len(hits):
            d = hits - o
            far = np.sqrt(np.einsum('ij,ij->i', d, d)) > self.max_range
            if far.any():
                dirs = d[far] / np.linalg.norm(d[far], axis=1, keepdims=True)
                cut = _points(o + dirs * self.max_range)
                hits = hits[~far]
        free, occupied = raycast.scan_cells(o, hits, clear, spec)
        if len(cut):
            more = raycast.traverse(o, cut, spec, include_end=False)
            free = raycast.unique_cells(np.concatenate([free, more]), spec.size, exclude=occupied)
        return free, occupied

    def add_scan(self, origin, hits, clear_ends=None):
        """Adds one scan; flushes when ``batch`` scans are pending.

        Args:
            origin (array-like): (3,) sensor origin, world frame [m].
            hits (array-like): (N, 3) beam returns, world frame [m].
            clear_ends (array-like or None): (M, 3) far ends of beams without a return [m].
        """
        free, occupied = self.scan_sets(origin, hits, clear_ends)
        state = self._state
        for cells, counts in ((free, self._misses), (occupied, self._hits)):
            # cells are unique within a scan: new = cells[state[cells] == 0]; state[new] = 1;
            # counts[cells] += 1 -- in one pass
            new = np.empty(len(cells), dtype=np.int64)
            k = raycast_jit.tally(np.asarray(cells, dtype=np.int64), state, counts, new)
            self._touched.append(new[:k].copy())
        self._scans.append((free, occupied))
        self.pending += 1
        if self.pending >= self.batch:
            self.flush()

    def flush(self):
        """Applies every pending scan to the tree.

        Returns:
            int: number of voxel updates sent to the tree.
        """
        if not self.pending:
            return 0
        touched = np.concatenate(self._touched)
        if self.spec.size <= 32 * len(touched):
            touched = np.flatnonzero(self._state)  # sorted for free: the tree is walked in order
        else:
            touched.sort()
        h, m = self._hits[touched], self._misses[touched]
        tree, n_updates = self.tree, 0
        hit_log, miss_log = tree.getProbHitLog(), tree.getProbMissLog()
        vals = self._values
        for counts, other, log in ((m, h, miss_log), (h, m, hit_log)):
            if raycast.JIT:
                out, offsets = np.empty(len(touched), np.int64), np.empty(257, np.int64)
                raycast_jit.pure_groups(touched, counts, other, vals if vals is not None else _NO_VALUES, log < 0,
                                        self._l_min, self._l_max, out, offsets)
                for value in np.flatnonzero(np.diff(offsets)):
                    sel = out[offsets[value]:offsets[value + 1]]
                    self._update(sel, float(value) * log)
                    n_updates += len(sel)
                continue
            pure = (counts > 0) & (other == 0)
            if vals is not None:
                # A voxel already clamped in the update's direction does not change (octomap itself
                # returns early for it, after the tree descent we save): most free space, once seen.
                v = vals[touched]
                pure &= ~(v <= self._l_min) if log < 0 else ~(v >= self._l_max)
            cells, k = touched[pure], counts[pure]
            for value in np.unique(k):
                sel = cells[k == value]
                self._update(sel, float(value) * log)
                n_updates += len(sel)
        mixed = touched[(h > 0) & (m > 0)]
        if len(mixed):
            self._state[mixed] = 2
            for free, occupied in self._scans:
                for cells, log in ((occupied, hit_log), (free, miss_log)):
                    sel = cells[self._state[cells] == 2]
                    self._update(sel, log)
                    n_updates += len(sel)
        if self._values is not None:
            self._mirror(touched, h, m, mixed, hit_log, miss_log)
        if self.lazy_eval:
            tree.updateInnerOccupancy()
        self._hits[touched] = 0
        self._misses[touched] = 0
        self._state[touched] = 0
        LOG.debug('flush: %d scans, %d voxels (%d mixed), %d updates', self.pending, len(touched),
                  len(mixed), n_updates)
        self._touched, self._scans, self.pending = [], [], 0
        return n_updates

    def _mirror(self, touched, h, m, mixed, hit_log, miss_log):
        """Replays the flush on the float32 mirror exactly as octomap's updateNodeLogOdds does it:
        a new leaf starts at 0; value += float32(update); then clamp."""
        tree = self.tree
        lo = np.float32(tree.getClampingThresMinLog())
        hi = np.float32(tree.getClampingThresMaxLog())
        vals = self._values

        def apply(cells, update):
            v = vals[cells]
            v = np.where(np.isnan(v), np.float32(0), v) + update
            vals[cells] = np.minimum(np.maximum(v, lo), hi)

        if raycast.JIT:
            raycast_jit.mirror_pure(touched, h, m, vals, hit_log, miss_log, lo, hi)
        else:
            pure = (h == 0) | (m == 0)
            counts = np.where(h > 0, h, m)[pure].astype(np.float64)
            log = np.where(h > 0, hit_log, miss_log)[pure]
            apply(touched[pure], (counts * log).astype(np.float32))  # the same double product as _update
        if len(mixed):
            for free, occupied in self._scans:
                for cells, log in ((occupied, hit_log), (free, miss_log)):
                    apply(cells[self._state[cells] == 2], np.float32(log))

    def occupied_centers(self):
        """Centres of the tree's occupied voxels, from the mirror (a few ms instead of a walk over
        every leaf). Flushes first.

        Returns:
            np.ndarray: (M, 3) float64 voxel centres [m], (k + 0.5) * res.

        Raises:
            RuntimeError: the tree was not empty when the inserter was made (no mirror).
        """
        return self.spec.centers(self.occupied_cells())

    def occupied_cells(self):
        """Linear indices (into ``spec``) of the occupied voxels; see :meth:`occupied_centers`."""
        if self._values is None:
            raise RuntimeError('MergedInserter: no occupancy mirror (the tree was not empty at the start)')
        self.flush()
        return np.flatnonzero(self._values >= np.float32(self.tree.getOccupancyThresLog()))

    def save(self, path):
        """Flushes and writes the map: ``.ot`` (full log-odds, leaves the tree as it is) or ``.bt``
        (binary; octomap turns the tree into its maximum-likelihood map first, and so does the mirror).

        Args:
            path (str): file name.

        Returns:
            bool: octomap's success flag.
        """
        self.flush()
        if str(path).endswith('.ot'):
            return self.tree.write(str(path).encode())
        ok = self.tree.writeBinary(str(path).encode())
        if self._values is not None:
            v, tree = self._values, self.tree
            occupied = v >= np.float32(tree.getOccupancyThresLog())
            known = ~np.isnan(v)
            v[known & occupied] = np.float32(tree.getClampingThresMaxLog())
            v[known & ~occupied] = np.float32(tree.getClampingThresMinLog())
        return ok

    def binary(self, flush=True):
        """The map as the bytes of a ``.bt`` file (its maximum-likelihood map, pruned), leaving the
        live tree and its log-odds as they are: octomap's writeBinary of a copy made in memory
        from the full tree (no temporary file). With flush False, the tree as it stands (the scans of
        the batch under way not yet in), which changes nothing of what comes later."""
        if flush:
            self.flush()
        copy = type(self.tree).read(self.tree.write())
        data = copy.writeBinary() if copy is not None else None
        if not data:
            raise ValueError('the OctoMap library could not encode the map')
        return data

    def full(self):
        """The tree as it stands as the bytes of an ``.ot`` file (every log-odds), without a flush."""
        data = self.tree.write()
        if not data:
            raise ValueError('the OctoMap library could not encode the map')
        return data

    def clear_box(self, lo, hi):
        """Sets every known voxel whose centre lies in [lo, hi] free (clamped minimum), in the tree
        and the mirror (the ``~clear_bbx`` service). Returns the number of voxels cleared."""
        self.flush()
        if self._values is None:
            raise RuntimeError('clear_box needs the mirror (an inserter made on an empty tree)')
        known = np.flatnonzero(~np.isnan(self._values))
        c = self.spec.centers(known)
        cells = known[np.all((c >= np.asarray(lo)) & (c <= np.asarray(hi)), axis=1)]
        l_min = np.float32(self.tree.getClampingThresMinLog())
        self._update(cells, -1e3)
        self._values[cells] = l_min
        return len(cells)

    def clear(self):
        """Clears the tree, the pending scans and the mirror (the ``~reset`` service)."""
        self.discard()
        self.tree.clear()
        self._values = np.full(self.spec.size, np.nan, np.float32)

    def _update(self, cells, log_odds):
        if len(cells):
            self.tree.updateNodes(self.spec.centers(cells), float(log_odds), self.lazy_eval)

    def discard(self):
        """Drops the pending scans without applying them (e.g. after ``tree.clear()``)."""
        for cells in self._touched:
            self._hits[cells] = 0
            self._misses[cells] = 0
            self._state[cells] = 0
        self._touched, self._scans, self.pending = [], [], 0
