"""Exact, vectorised 3-D voxel traversal of a regular grid (a "3-D DDA").

ROS-free (numpy only). A scan is many segments from one sensor origin; :func:`traverse` returns every
cell that those segments pass through with positive length, clipped to the grid box, and
:func:`scan_cells` turns one scan into octomap's ``insertPointCloud`` update sets.

Method. In grid units (``u = (p - lo) / res``, cells are unit cubes) a segment enters a new cell
exactly where it crosses an integer plane, so the traversed set is the segment's first cell plus the
cell entered at each interior plane crossing. Each crossing is computed independently from its plane
index (the other two coordinates follow from the ray's slopes), so all rays of a scan are handled by a
fixed number of whole-array operations over per-ray crossing counts, with no per-ray loop and no
sort. Duplicates are removed by scattering into a scratch array of one slot per cell (see
:class:`_Scratch`), O(entries) instead of ``np.unique``'s O(entries log entries). Every large
intermediate lives in buffers reused across calls: a fresh 100 kB+ numpy array is a fresh mmap, and
its page faults cost more than the arithmetic.

Exactness: the set equals a brute-force slab test except where a segment touches a cell with zero
length (it runs exactly through a cell edge or corner, or lies in a cell face), a measure-zero set of
rays; there the half-open convention ``[i, i+1)`` of :meth:`GridSpec.index` decides.
"""
import logging
import math
import threading

import numpy as np

from uav_explorer.mapping import raycast_jit
LOG = logging.getLogger(__name__)

#: True: the two hot loops run as the compiled kernels of :mod:`uav_explorer.mapping.raycast_jit`, which give
#: the same entries in the same order as the numpy code below (kept as their reference and tested
#: against them); False: numpy only.
JIT = True


class GridSpec:
    """A regular grid of cubic cells.

    Cell ``(i, j, k)`` covers ``lo + [i, i+1) x [j, j+1) x [k, k+1) * res`` and has the linear index
    ``(i * ny + j) * nz + k`` (C order, x slowest).

    Args:
        lo (array-like): (3,) min corner [m].
        res (float): cell edge [m], > 0.
        shape (array-like): (3,) int cells per axis (nx, ny, nz), each >= 1.
    """

    def __init__(self, lo, res, shape):
        self.lo = np.asarray(lo, dtype=np.float64).reshape(3).copy()
        self.res = float(res)
        self.shape = tuple(int(n) for n in np.asarray(shape).reshape(3))
        if not self.res > 0:
            raise ValueError('GridSpec: res must be > 0, got %r' % (res,))
        if min(self.shape) < 1:
            raise ValueError('GridSpec: every shape entry must be >= 1, got %r' % (self.shape,))
        self._shape_arr = np.array(self.shape, dtype=np.int64)
        self._strides = np.array([self.shape[1] * self.shape[2], self.shape[2], 1], dtype=np.int64)

    @classmethod
    def from_bounds(cls, lo, hi, res):
        """The grid from ``lo`` covering ``[lo, hi)``: shape = ceil((hi - lo) / res - 1e-9).

        The 1e-9 keeps a box that is a whole number of cells (up to rounding) from growing a cell.

        Args:
            lo, hi (array-like): (3,) corners [m], hi > lo.
            res (float): cell edge [m].
        """
        lo = np.asarray(lo, dtype=np.float64).reshape(3)
        hi = np.asarray(hi, dtype=np.float64).reshape(3)
        shape = np.maximum(np.ceil((hi - lo) / float(res) - 1e-9), 1).astype(np.int64)
        return cls(lo, res, shape)

    @property
    def size(self):
        """int: number of cells."""
        return self.shape[0] * self.shape[1] * self.shape[2]

    @property
    def hi(self):
        """np.ndarray: (3,) max corner [m] (``lo + shape * res``)."""
        return self.lo + self._shape_arr * self.res

    def index(self, points):
        """Cell indices of points (floor; may lie outside the grid).

        Args:
            points (array-like): (N, 3) [m].

        Returns:
            np.ndarray: (N, 3) int64.
        """
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return np.floor((points - self.lo) / self.res).astype(np.int64)

    def inside(self, ijk):
        """Args: ijk (array-like): (N, 3) int cell indices. Returns: np.ndarray (N,) bool."""
        ijk = np.asarray(ijk).reshape(-1, 3)
        return np.all((ijk >= 0) & (ijk < self._shape_arr), axis=1)

    def linear(self, ijk):
        """Args: ijk (array-like): (N, 3) int indices inside the grid. Returns: np.ndarray (N,) int64."""
        return np.asarray(ijk, dtype=np.int64).reshape(-1, 3) @ self._strides

    def unravel(self, lin):
        """Args: lin (array-like): (N,) linear indices. Returns: np.ndarray (N, 3) int64."""
        lin = np.asarray(lin, dtype=np.int64).reshape(-1)
        return np.stack(np.unravel_index(lin, self.shape), axis=1).astype(np.int64)

    def centers(self, lin):
        """Args: lin (array-like): (N,) linear indices. Returns: np.ndarray (N, 3) cell centres [m]."""
        return self.lo + (self.unravel(lin) + 0.5) * self.res

    def __eq__(self, other):
        return (isinstance(other, GridSpec) and self.shape == other.shape and self.res == other.res
                and np.array_equal(self.lo, other.lo))

    def __hash__(self):
        return hash((self.shape, self.res, tuple(self.lo)))

    def __repr__(self):
        return 'GridSpec(lo=%s, res=%g, shape=%s)' % (self.lo.tolist(), self.res, self.shape)


class _Scratch(threading.local):
    """Per-thread buffers reused across calls (thread-local so two callers cannot interleave).

    ``slots`` holds one int32 per cell. Writing ``slots[v] = k`` for every entry ``k`` and keeping the
    entries where ``slots[v] == k`` selects exactly one representative per distinct value whatever
    order numpy applies repeated writes in; stale contents never matter because every slot read was
    written in the same call.
    """

    def __init__(self):
        self.slots = np.empty(0, dtype=np.int32)
        self.mark = np.zeros(0, dtype=np.uint8)
        self.cap = 0
        self._grow(1 << 16)

    def _grow(self, n):
        self.cap = n
        self.ramp = np.arange(n, dtype=np.int32)
        self.ramp64 = np.arange(n, dtype=np.int64)
        self.lin = np.empty(n, dtype=np.int64)
        self.tag = np.empty(n, dtype=np.int64)
        self.rid = np.empty(n, dtype=np.int64)
        self.cell = np.empty(n, dtype=np.int64)
        self.plane = np.empty(n, dtype=np.int64)
        self.gather = np.empty(n, dtype=np.int32)
        self.dplane = np.empty(n, dtype=np.float64)
        self.coord = np.empty(n, dtype=np.float64)
        self.mask = np.empty(n, dtype=bool)
        self.uniq = np.empty(n, dtype=np.int64)

    def reserve(self, n):
        if n > self.cap:
            self._grow(max(n, 2 * self.cap))

    def marks(self, size):
        """uint8 scratch of at least ``size`` entries, all zero (the compiled unique_cells keeps it so)."""
        if self.mark.size < size:
            self.mark = np.zeros(size, dtype=np.uint8)
        return self.mark

    def table(self, size):
        if self.slots.size < size:
            self.slots = np.empty(size, dtype=np.int32)
        return self.slots


_SCRATCH = _Scratch()


def unique_cells(lin, size, exclude=None):
    """Distinct values of ``lin``, optionally without those in ``exclude``; order unspecified.

    Args:
        lin (np.ndarray): (K,) int linear indices in [0, size).
        size (int): number of cells (< 2**31).
        exclude (np.ndarray or None): (M,) int linear indices in [0, size) to drop.

    Returns:
        np.ndarray: (K',) int64.
    """
    lin = np.asarray(lin).reshape(-1)
    if lin.size == 0:
        return np.empty(0, dtype=np.int64)
    sc = _SCRATCH
    sc.reserve(lin.size)
    if JIT:
        ex = raycast_jit._EMPTY if exclude is None else np.asarray(exclude, dtype=np.int64).reshape(-1)
        out = sc.uniq[:lin.size]
        # a copy of the result: callers keep one result while asking for the next
        return out[:raycast_jit.unique_cells(np.asarray(lin, dtype=np.int64), sc.marks(size), ex, out)].copy()
    slots = sc.table(size)
    ramp = sc.ramp[:lin.size]
    slots[lin] = ramp
    if exclude is not None and len(exclude):
        slots[exclude] = -1
    got = sc.gather[:lin.size]
    np.take(slots, lin, out=got, mode='clip')
    mask = sc.mask[:lin.size]
    np.equal(got, ramp, out=mask)
    return np.compress(mask, lin).astype(np.int64, copy=False)


def _clip_rays(uo, ue, shape):
    """Clips segments ``uo -> ue`` (grid units) to the grid box ``[0, shape]``.

    Per-ray arrays are (3, R): numpy reduces a (R, 3) array along its short axis ~20x slower.

    Args:
        uo (np.ndarray): (3, 1) origin; ue (np.ndarray): (3, N) ends; shape (np.ndarray): (3, 1).

    Returns:
        (du, s, e, keep, shared): du, s, e (3, R) direction, first and last point of each kept
        segment; keep (N,) bool, the segments with a positive-length part inside the box; shared
        (bool) True if every s is the origin.
    """
    du = ue - uo
    if np.all((uo > 0) & (uo < shape)):
        # The sensor is inside the map: every segment starts in the box, so only its exit matters.
        moving = du != 0
        t = np.full(du.shape, np.inf)
        np.divide(np.where(du > 0, shape, 0) - uo, du, out=t, where=moving)
        t1 = np.minimum(np.minimum(np.minimum(t[0], t[1]), t[2]), 1.0)
        keep = moving[0] | moving[1] | moving[2]
        if not keep.all():
            du, t1 = du[:, keep], t1[keep]
        return du, np.broadcast_to(uo, du.shape), uo + du * t1, keep, True
    with np.errstate(divide='ignore', invalid='ignore'):
        inv = 1.0 / du
        ta = -uo * inv
        tb = (shape - uo) * inv
    # fmin/fmax ignore the NaN of 0 * inf (a ray lying in a box face): it is then treated as inside,
    # and the floor convention assigns it to the cells on the face's positive side.
    t0 = np.fmax(np.fmin(ta, tb).max(axis=0, initial=0.0), 0.0)
    t1 = np.fmin(np.fmax(ta, tb).min(axis=0, initial=1.0), 1.0)
    keep = t0 < t1
    du, t0, t1 = du[:, keep], t0[keep], t1[keep]
    return du, uo + du * t0, uo + du * t1, keep, False


def _first_cells(uo, du, s, shared, spec):
    """(R,) linear index of the cell holding each clipped segment's first point.

    A first point on a cell face belongs to the cell the segment runs into, so on a plane the index
    rounds towards the ray's side (ceil - 1 going down). Clipping absorbs rounding at the box faces.
    """
    shape = spec._shape_arr[:, None]
    u = uo[:, 0].tolist()
    if shared and all(x != math.floor(x) for x in u):
        # All rays start at the same origin, off every plane: one shared first cell.
        lin = 0
        for x, n, stride in zip(u, spec.shape, spec._strides.tolist()):
            lin += min(max(int(math.floor(x)), 0), n - 1) * stride
        return np.full(du.shape[1], lin, dtype=np.int64)
    ijk = np.where(du < 0, np.ceil(s) - 1, np.floor(s)).astype(np.int64)
    np.maximum(ijk, 0, out=ijk)
    np.minimum(ijk, shape - 1, out=ijk)
    return spec._strides @ ijk


def _counts(s, e, shape):
    """Interior plane crossings per ray and axis: (count, first plane), both (3, R) int64."""
    first = np.maximum(np.floor(np.minimum(s, e)).astype(np.int64) + 1, 1)
    # Planes 0 and n are the box faces: crossing them is the clip, never an interior crossing.
    last = np.minimum(np.ceil(np.maximum(s, e)).astype(np.int64) - 1, shape - 1)
    return np.maximum(last - first + 1, 0), first


def _fill_crossings(uo, du, count, first, spec, lin, tag=None, tag_out=None):
    """Writes the cell entered at every interior plane crossing of every segment into ``lin``.

    Args:
        uo (np.ndarray): (3, 1) origin in grid units.
        du (np.ndarray): (3, R) from :func:`_clip_rays`.
        count, first (np.ndarray): (3, R) from :func:`_counts`.
        spec (GridSpec): the grid.
        lin (np.ndarray): int64 buffer with room for ``count.sum()`` entries.
        tag, tag_out (np.ndarray or None): (R,) per-ray int values, copied to each of the ray's
            crossings in ``tag_out`` (used to drop each ray's own end cell).

    Returns:
        int: number of entries written.
    """
    sc = _SCRATCH
    shape, strides = spec._shape_arr, spec._strides
    uo = uo[:, 0]
    pos = 0
    for a in range(3):
        # Rays going down this axis first: their crossings then form one prefix of the output, where
        # the cell entered at plane m is m - 1 instead of m, fixed by one slice operation.
        down = du[a] < 0
        some = count[a] > 0
        down_some = down & some
        sel = np.concatenate([np.flatnonzero(down_some), np.flatnonzero(some & ~down)])
        if sel.size == 0:
            continue
        cnt = count[a, sel]
        n_down = int(cnt[:np.count_nonzero(down_some)].sum())
        end = np.cumsum(cnt)
        total = int(end[-1])
        # Ray number of each entry without np.repeat (a fresh array each call): mark where each
        # ray's run starts and take the running sum.
        rid = sc.rid[:total]
        rid.fill(0)
        rid[end[:-1]] = 1
        np.cumsum(rid, out=rid)
        plane = sc.plane[:total]
        np.take(end - cnt - first[a, sel], rid, out=plane, mode='clip')
        np.subtract(sc.ramp64[:total], plane, out=plane)
        dplane = sc.dplane[:total]
        np.subtract(plane, uo[a], out=dplane)
        plane[:n_down] -= 1
        out = lin[pos:pos + total]
        np.multiply(plane, strides[a], out=out)
        coord, cell = sc.coord[:total], sc.cell[:total]
        d = du[:, sel]
        for b in range(3):
            if b == a:
                continue
            np.take(d[b] / d[a], rid, out=coord, mode='clip')
            coord *= dplane
            coord += uo[b]
            # Truncation is floor for coordinates >= 0; the bound catches rounding at the top face.
            np.copyto(cell, coord, casting='unsafe')
            np.minimum(cell, shape[b] - 1, out=cell)
            if strides[b] != 1:
                cell *= strides[b]
            out += cell
        if tag is not None:
            np.take(tag[sel], rid, out=tag_out[pos:pos + total], mode='clip')
        pos += total
    return pos


def _prepare(origin, ends, spec):
    """Finite ends in grid units, their end cells (-1 outside) and the clipped segments.

    Returns:
        (uo, du, s, e, keep, shared, end_lin, finite): see :func:`_clip_rays`; end_lin (F,) int64
        per finite end; finite (N,) bool.
    """
    ends = np.asarray(ends, dtype=np.float64).reshape(-1, 3)
    ue = np.empty((3, len(ends)))
    np.subtract(ends.T, spec.lo[:, None], out=ue)
    ue /= spec.res
    finite = np.isfinite(ue).all(axis=0)
    if not finite.all():
        ue = ue[:, finite]
    shape = spec._shape_arr[:, None]
    ijk = np.floor(ue).astype(np.int64)
    inside = np.all((ijk >= 0) & (ijk < shape), axis=0)
    end_lin = np.where(inside, spec._strides @ ijk, -1)
    origin = np.asarray(origin, dtype=np.float64).reshape(3)
    if not np.isfinite(origin).all():
        raise ValueError('raycast: the origin must be finite, got %r' % (origin.tolist(),))
    uo = ((origin - spec.lo) / spec.res)[:, None]
    du, s, e, keep, shared = _clip_rays(uo, ue, shape)
    return uo, du, s, e, keep, shared, end_lin, finite


def _ray_cells(uo, du, s, e, shared, spec, extra, tag=None):
    """All entries (crossings, first cells, ``extra``) in the scratch buffer; optional per-entry tags."""
    sc = _SCRATCH
    if spec.size >= 2 ** 31:
        raise ValueError('raycast: grids of 2**31 cells or more are not supported (%d)' % spec.size)
    count, first = _counts(s, e, spec._shape_arr[:, None])
    n = int(count.sum()) + du.shape[1] + len(extra)
    sc.reserve(n)
    lin, tags = sc.lin, (sc.tag if tag is not None else None)
    if JIT:
        k = raycast_jit.fill_crossings(uo[:, 0], du, count, first, spec._shape_arr, spec._strides, lin,
                                       raycast_jit._EMPTY if tag is None else np.asarray(tag, dtype=np.int64),
                                       raycast_jit._EMPTY if tag is None else tags)
    else:
        k = _fill_crossings(uo, du, count, first, spec, lin, tag, tags)
    starts = _first_cells(uo, du, s, shared, spec)
    lin[k:k + len(starts)] = starts
    if tag is not None:
        tags[k:k + len(starts)] = tag
    k += len(starts)
    lin[k:k + len(extra)] = extra
    if tag is not None:
        tags[k:k + len(extra)] = -1
    k += len(extra)
    return lin[:k], (tags[:k] if tag is not None else None)


def traverse(origin, ends, spec, include_end=False):
    """Cells that the segments ``origin -> ends[i]`` pass through with positive length.

    Cells outside the grid are dropped (the origin may lie outside too). Rows of ``ends`` that are not
    finite are ignored. Not re-entrant within one thread (it reuses per-thread buffers).

    Args:
        origin (array-like): (3,) segment start [m], shared by all segments.
        ends (array-like): (N, 3) segment ends [m].
        spec (GridSpec): the grid.
        include_end (bool): if False, each segment's own end cell (``spec.index(end)``) is left out of
            that segment's cells (another segment may still contribute it); if True it is added.

    Returns:
        np.ndarray: (K,) int64 unique linear indices, in no particular order.
    """
    uo, du, s, e, keep, shared, end_lin, _ = _prepare(origin, ends, spec)
    if include_end:
        lin, _ = _ray_cells(uo, du, s, e, shared, spec, end_lin[end_lin >= 0])
    else:
        lin, tags = _ray_cells(uo, du, s, e, shared, spec, (), tag=end_lin[keep])
        lin = lin[lin != tags]
    return unique_cells(lin, spec.size)


def scan_cells(origin, hits, clear_ends, spec, stats=False):
    """One scan's update sets, as octomap's ``insertPointCloud`` (each cell at most once per scan).

    ``occupied`` are the cells of the hits inside the grid. ``free`` are the cells traversed by the
    beams to the hits (without their end cells) and by the no-return beams to ``clear_ends`` (with
    theirs), minus ``occupied``: a cell both passed through and hit in the same scan counts as hit.
    A hit outside the grid marks nothing, but the part of its beam inside the grid is still free.
    Rows that are not finite are ignored.

    Args:
        origin (array-like): (3,) sensor origin [m].
        hits (array-like): (N, 3) beam returns [m]; may be empty (shape (0, 3)).
        clear_ends (array-like): (M, 3) far ends of beams with no return or cut at the maximum range
            [m]; they clear all the way. May be empty.
        spec (GridSpec): the grid.
        stats (bool): also return counts of what was used.

    Returns:
        (free, occupied): (F,) and (O,) int64 unique, disjoint linear indices, in no particular order;
        with ``stats``, a third item dict(hits_inside, hits_outside, invalid) of point counts.
    """
    hits = np.asarray(hits, dtype=np.float64).reshape(-1, 3)
    clear_ends = np.asarray(clear_ends, dtype=np.float64).reshape(-1, 3)
    ends = np.concatenate([hits, clear_ends]) if len(clear_ends) else hits
    uo, du, s, e, keep, shared, end_lin, finite = _prepare(origin, ends, spec)
    n_hits = int(np.count_nonzero(finite[:len(hits)]))
    hit_lin, clear_lin = end_lin[:n_hits], end_lin[n_hits:]
    hit_lin = hit_lin[hit_lin >= 0]
    occupied = unique_cells(hit_lin, spec.size)
    clear_lin = clear_lin[clear_lin >= 0]
    if du.shape[1] == 0:
        free = unique_cells(clear_lin, spec.size, exclude=occupied)
    else:
        # A hit's own end cell is either outside the grid or in `occupied`, which is removed
        # anyway, so the hit beams need no per-ray end exclusion.
        lin, _ = _ray_cells(uo, du, s, e, shared, spec, clear_lin)
        free = unique_cells(lin, spec.size, exclude=occupied)
    if not stats:
        return free, occupied
    info = dict(hits_inside=len(hit_lin), hits_outside=n_hits - len(hit_lin),
                invalid=len(ends) - int(np.count_nonzero(finite)))
    return free, occupied, info
