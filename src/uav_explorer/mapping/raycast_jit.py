"""The two hot loops of :mod:`uav_explorer.mapping.raycast`, compiled with numba.

ROS-free. Each kernel computes exactly what its numpy twin in ``raycast`` computes, entry for entry
and in the same order: the same IEEE operations in the same sequence (numba compiles without
fast-math, so no reassociation and no fused multiply-add), the same truncating casts. The numpy
versions build every crossing through a dozen whole-array passes and temporaries; these walk each
ray once and write each entry once, which is what makes a 0.05 m map of a 1081-beam scan cheap.
``test/unit/test_raycast.py`` holds both to equality on random scans.

Compiled on first use and cached next to this file (``cache=True``), so a node pays for the
compilation once per machine rather than at every start.
"""
import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def fill_crossings(uo, du, count, first, shape, strides, lin, tag, tag_out):
    """The cell entered at every interior plane crossing of every ray, as ``raycast._fill_crossings``.

    Per axis a: first the rays going down a (ascending ray order), then the others; per ray its
    planes in increasing order. The cell entered at plane m is m on the way up and m - 1 on the way
    down; the other two coordinates are ``(du[b] / du[a]) * (m - uo[a]) + uo[b]``, truncated and
    bounded by the top face.

    Args:
        uo (np.ndarray): (3,) float64 origin [grid units].
        du (np.ndarray): (3, R) float64 ray directions [grid units].
        count, first (np.ndarray): (3, R) int64 crossings per axis and the first plane crossed.
        shape, strides (np.ndarray): (3,) int64.
        lin (np.ndarray): int64 output, room for ``count.sum()`` entries.
        tag (np.ndarray): (R,) int64 per-ray values copied to ``tag_out`` per entry, or empty.
        tag_out (np.ndarray): int64, like ``lin`` when ``tag`` is given.

    Returns:
        int: entries written.
    """
    n_rays = du.shape[1]
    tagged = tag.shape[0] > 0
    pos = 0
    for a in range(3):
        sa = strides[a]
        for downward in (True, False):
            for r in range(n_rays):
                c = count[a, r]
                if c <= 0 or (du[a, r] < 0) != downward:
                    continue
                # the two other axes, b1 < b2, and their slopes (the same divisions numpy makes)
                b1 = 1 if a == 0 else 0
                b2 = 1 if a == 2 else 2
                k1 = du[b1, r] / du[a, r]
                k2 = du[b2, r] / du[a, r]
                for m in range(c):
                    plane = first[a, r] + m
                    dplane = np.float64(plane) - uo[a]
                    v = (plane - 1 if downward else plane) * sa
                    # two roundings, as numpy's in-place multiply then add; np.int64() truncates as
                    # numpy's unsafe cast does
                    c1 = np.int64(k1 * dplane + uo[b1])
                    c2 = np.int64(k2 * dplane + uo[b2])
                    v += min(c1, shape[b1] - 1) * strides[b1] + min(c2, shape[b2] - 1) * strides[b2]
                    lin[pos] = v
                    if tagged:
                        tag_out[pos] = tag[r]
                    pos += 1
    return pos


@numba.njit(cache=True, nogil=True)
def unique_cells(lin, mark, exclude, out):
    """Distinct values of ``lin`` without ``exclude``, as ``raycast.unique_cells``: each value's last
    occurrence is kept, in the order of ``lin``.

    Walks ``lin`` backwards marking what it has seen in a byte per cell (a 0.05 m room map has 4 M
    cells: bytes stay in cache where raycast's int32 slots do not), then restores every mark it set.

    Args:
        lin (np.ndarray): (K,) int64 in [0, mark.size).
        mark (np.ndarray): uint8 scratch, one per cell, all zero (and left all zero).
        exclude (np.ndarray): (M,) int64 values to drop.
        out (np.ndarray): int64, room for K entries.

    Returns:
        int: entries written to ``out``.
    """
    for e in exclude:
        mark[e] = 1
    k = 0
    for j in range(lin.shape[0] - 1, -1, -1):
        v = lin[j]
        if mark[v] == 0:
            mark[v] = 1
            out[k] = v
            k += 1
    for i in range(k // 2):
        out[i], out[k - 1 - i] = out[k - 1 - i], out[i]
    for i in range(k):
        mark[out[i]] = 0
    for e in exclude:
        mark[e] = 0
    return k


@numba.njit(cache=True, nogil=True)
def tally(cells, state, counts, new):
    """One scan's cells into a batch's tallies (``octomap_merge.MergedInserter.add_scan``): each cell's
    count goes up by one; cells not yet touched in the batch are marked and listed, in order.

    Args:
        cells (np.ndarray): (K,) int64 distinct cell indices.
        state (np.ndarray): uint8 per cell, 0 = untouched in this batch (set to 1 here).
        counts (np.ndarray): uint8 per cell.
        new (np.ndarray): int64 output, room for K.

    Returns:
        int: cells written to ``new``.
    """
    k = 0
    for c in cells:
        if state[c] == 0:
            state[c] = 1
            new[k] = c
            k += 1
        counts[c] += 1
    return k


@numba.njit(cache=True, nogil=True)
def pure_groups(touched, counts, other, vals, skip_low, l_min, l_max, out, offsets):
    """The voxels of one update direction of a batch flush, grouped by their count
    (``octomap_merge.MergedInserter.flush``): voxels with ``counts > 0`` and ``other == 0``, except
    those the mirror shows already clamped in the update's direction (``vals <= l_min`` when
    ``skip_low``, else ``vals >= l_max``; NaN is never clamped); then, for each count 1..255 in
    ascending order, those voxels in the order of ``touched`` -- what numpy's
    ``cells[k == value] for value in np.unique(k)`` gives.

    Args:
        touched (np.ndarray): (T,) int64 voxels; counts, other (np.ndarray): (T,) uint8 their tallies.
        vals (np.ndarray): float32 mirror per voxel, or empty (no skipping).
        skip_low (bool): the update lowers the value (misses).
        l_min, l_max (np.float32): the clamping bounds.
        out (np.ndarray): (T,) int64 output; offsets (np.ndarray): (257,) int64 output: the voxels
            of count v are ``out[offsets[v]:offsets[v + 1]]``.
    """
    keep = np.zeros(touched.shape[0], dtype=np.bool_)
    bins = np.zeros(257, dtype=np.int64)
    mirrored = vals.shape[0] > 0
    for i in range(touched.shape[0]):
        if counts[i] == 0 or other[i] != 0:
            continue
        if mirrored:
            v = vals[touched[i]]
            if (v <= l_min) if skip_low else (v >= l_max):
                continue
        keep[i] = True
        bins[counts[i] + 1] += 1
    for v in range(256):
        bins[v + 1] += bins[v]
    offsets[:] = bins
    for i in range(touched.shape[0]):
        if keep[i]:
            out[bins[counts[i]]] = touched[i]
            bins[counts[i]] += 1


@numba.njit(cache=True, nogil=True)
def mirror_pure(touched, h, m, vals, hit_log, miss_log, lo, hi):
    """The flush's pure voxels (only hits or only misses in the batch) on the float32 mirror, as
    ``octomap_merge.MergedInserter._mirror``: value (0 if unknown) + float32(count * log), clamped
    to [lo, hi], all in float32 as octomap's updateNodeLogOdds."""
    for i in range(touched.shape[0]):
        if h[i] != 0 and m[i] != 0:
            continue
        if h[i] > 0:
            u = np.float32(np.float64(h[i]) * hit_log)
        else:
            u = np.float32(np.float64(m[i]) * miss_log)
        c = touched[i]
        v = vals[c]
        if np.isnan(v):
            v = np.float32(0.0)
        v = v + u
        vals[c] = min(max(v, lo), hi)


@numba.njit(cache=True, nogil=True)
def apply_logodds(free, occupied, logodds, state, l_miss, l_min, l_hit, l_max, l_occ, free_state, occ_state,
                  changed, old_out, new_out):
    """One scan's log-odds update of the Cell grid (``grid.OccupancyGrid._apply``), in float32 as
    numpy does it: free Cells + l_miss, at least l_min; occupied Cells + l_hit, at most l_max; a
    Cell's state is ``occ_state`` above l_occ, else ``free_state``. The Cells whose state changed are
    listed (free ones first, each set in its order) with their old and new states.

    Args:
        free, occupied (np.ndarray): int64 disjoint, distinct Cell indices.
        logodds (np.ndarray): float32 per Cell; state (np.ndarray): uint8 per Cell (both updated).
        l_miss, l_min, l_hit, l_max, l_occ (np.float32): the sensor model.
        free_state, occ_state (np.uint8): the state codes.
        changed (np.ndarray): int64 output; old_out, new_out (np.ndarray): uint8 outputs (room for all).

    Returns:
        int: Cells whose state changed.
    """
    k = _update_cells(free, logodds, state, l_miss, l_min, True, l_occ, free_state, occ_state, changed, old_out,
                      new_out, 0)
    return _update_cells(occupied, logodds, state, l_hit, l_max, False, l_occ, free_state, occ_state, changed,
                         old_out, new_out, k)


@numba.njit(cache=True, nogil=True)
def _update_cells(cells, logodds, state, add, bound, lower, l_occ, free_state, occ_state, changed, old_out, new_out,
                  k):
    """apply_logodds for one set: + add, kept >= bound (lower) or <= bound; changes listed from k."""
    for c in cells:
        v = logodds[c] + add
        if (v < bound) if lower else (v > bound):
            v = bound
        logodds[c] = v
        new = occ_state if v > l_occ else free_state
        if state[c] != new:
            changed[k], old_out[k], new_out[k] = c, state[c], new
            state[c] = new
            k += 1
    return k


_EMPTY = np.empty(0, dtype=np.int64)
