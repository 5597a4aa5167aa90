"""The paper's two-level occupancy grid, with its bugs fixed (docs/departures.md). ROS-free (numpy).

Cells (e.g. 0.1 m) hold occupancy; Regions (e.g. 0.5 m, the quadrotor's size) aggregate whole blocks
of Cells and carry UNKNOWN / FREE / OCCUPIED, the status the planners work on. Free space comes from
exact ray traversal from the sensor origin (:mod:`uav_explorer.mapping.raycast`), one update per Cell per
scan as octomap's ``insertPointCloud``.

Cell update rules:

* ``update='logodds'`` (default): octomap's sensor model. A hit adds ``logit(hit)``, a pass-through
  adds ``logit(miss)``, the result is clamped to ``[logit(clamp_min), logit(clamp_max)]``. A Cell is
  OCCUPIED if its probability > ``occupied_threshold``, FREE if observed and not occupied, UNKNOWN
  if never observed.
* ``update='counts'`` (the paper's thresholds): per-Cell hit and miss counters. OCCUPIED if
  ``hits >= count_hits and hits >= misses``; FREE if ``misses >= count_misses`` and not occupied;
  otherwise UNKNOWN. A tie (as many hits as misses) is OCCUPIED, so a thin surface that grazing
  beams alternately hit and pass is kept rather than erased.

Region status (recounted from incremental per-Region tallies, O(Regions) per call):
OCCUPIED if it holds >= ``region_occupied_min`` OCCUPIED Cells, else FREE if >= ``region_free_fraction``
of its Cells are FREE, else UNKNOWN.

Planning mask (:meth:`OccupancyGrid.passable`): FREE Regions whose centre is farther than
``radius + margin`` from every OCCUPIED Cell (the Cell taken as its whole box), i.e. outside the
Minkowski sum of the occupied Cells and the quadrotor's bounding sphere. Computed exactly by a
separable lower-envelope pass over the Cell grid evaluated only at Region centres. With
``keep_obstacles`` a Region that has once been OCCUPIED stays out of this mask even when later passes
make it FREE (the Cells, the Region status and every coverage figure still follow the sensor model):
a surface that lies inside a Cell (a table top at 0.75 m in the Cell 0.7-0.8 m) is hit by beams tilted
down and "cleared" by beams passing over it in the same Cell, and a planner that forgot it flew into
it. It is kept per Region, not per Cell: range noise puts hits one Cell beyond a surface, and Cells
kept for good would thicken every surface by a Cell, closing 1.6 m doors to a 0.5 m Region grid.
With ``surface_reach`` (cluttered worlds) UNKNOWN Cells within that many Cells (Chebyshev) of an
OCCUPIED Cell count as OCCUPIED in this mask: a surface seen in part goes on where the scan plane
has not been yet. Without it a goal 0.47 m from every mapped Cell of a duck on a table was 0.32 m
from its unseen top, and the frame touched it (office, frontier_random, seed 2, t = 300 s).
With ``known_below`` (> 0 m) a Region is in this mask only if every Cell the quadrotor's box takes at
its centre has been seen: the Cells of its footprint from its centre down to ``known_below`` under it
(the frame and its legs), none of them Unknown. It is the rule of known free space that NBVP and FUEL
plan by, cut down to the body's own box: a level 2-D scan never meets a horizontal top, so a Region
over a deck or a gallery floor it has not flown beside is Free (a quarter of its Cells seen) with
the top inside its unseen lower Cells, and a path that came down into it put the legs on the top.
"""
import logging
import math

import numpy as np

from uav_explorer.mapping import frontier as frontier_mod
from uav_explorer.mapping import raycast, raycast_jit
from uav_explorer.mapping.raycast import GridSpec, scan_cells
from uav_explorer.core.status import FREE, FRONTIER, INFLATED, OCCUPIED, STATUS_MASK, UNKNOWN  # noqa: F401

LOG = logging.getLogger(__name__)


#: Default planning margin on top of the quadrotor radius [m]. A point obstacle farther than
#: radius + 0.1 = 0.35 m from two Region centres 0.5 m apart stays >= sqrt(0.35**2 - 0.25**2) =
#: 0.245 m (about the radius) from the straight hop between them, so 6-neighbour moves between
#: passable Regions keep the body clear; what is left covers the controller's tracking error.
DEFAULT_MARGIN = 0.1
#: Tolerance on distances in Cell units: a Region exactly at radius + margin counts as inflated.
_TIE = 1e-9


def _logit(p):
    return math.log(p / (1.0 - p))


class OccupancyGrid:
    """Cells with occupancy, Regions with status, built from scans.

    Args:
        lo, hi (array-like): (3,) map bounds [m]; the grid covers [lo, hi), hi rounded up to whole
            Regions (Cells cover the same extent).
        cell_res (float): Cell edge [m].
        region_res (float): Region edge [m], an integer multiple of ``cell_res``.
        update (str): 'logodds' or 'counts' (see the module docstring).
        hit, miss (float): sensor model probabilities (logodds).
        clamp_min, clamp_max (float): probability clamping (logodds).
        occupied_threshold (float): a Cell is occupied above this probability (logodds).
        count_hits, count_misses (int): thresholds (counts).
        region_occupied_min (int): OCCUPIED Cells that make a Region OCCUPIED.
        region_free_fraction (float): fraction of FREE Cells that makes a Region FREE.
        keep_obstacles (bool): a Region once OCCUPIED stays out of the planning mask.
        surface_reach (int): UNKNOWN Cells within this many Cells (Chebyshev) of an OCCUPIED Cell
            count as OCCUPIED in the planning mask; 0 (the default): only OCCUPIED Cells count.
        known_below (float): [m] > 0: a Region is in the planning mask only if no Cell of its
            footprint from its centre down to this far under it is UNKNOWN; 0 (the default): off.

    Raises:
        ValueError: on inconsistent resolutions or parameters.

    Attributes:
        cells (GridSpec): the Cell grid; regions (GridSpec): the Region grid.
        ratio (int): Cells per Region edge.
        scans (int): scans integrated.
        outside_points (int): hits outside the bounds (not marked; their beams still clear).
        invalid_points (int): non-finite points (dropped).
    """

    def __init__(self, lo, hi, cell_res=0.1, region_res=0.5, update='logodds', hit=0.7, miss=0.4,
                 clamp_min=0.12, clamp_max=0.97, occupied_threshold=0.5, count_hits=1, count_misses=1,
                 region_occupied_min=2, region_free_fraction=0.25, keep_obstacles=False, surface_reach=0,
                 known_below=0.0):
        self._args = dict(lo=lo, hi=hi, cell_res=cell_res, region_res=region_res, update=update, hit=hit,
                          miss=miss, clamp_min=clamp_min, clamp_max=clamp_max,
                          occupied_threshold=occupied_threshold, count_hits=count_hits,
                          count_misses=count_misses, region_occupied_min=region_occupied_min,
                          region_free_fraction=region_free_fraction, keep_obstacles=keep_obstacles,
                          surface_reach=surface_reach, known_below=known_below)
        ratio = region_res / cell_res
        self.ratio = int(round(ratio))
        if self.ratio < 1 or abs(ratio - self.ratio) > 1e-6:
            raise ValueError('OccupancyGrid: region_res %g is not an integer multiple of cell_res %g'
                             % (region_res, cell_res))
        if update not in ('logodds', 'counts'):
            raise ValueError("OccupancyGrid: update must be 'logodds' or 'counts', got %r" % (update,))
        if not (0 < miss < 0.5 < hit < 1 and 0 < clamp_min < occupied_threshold < clamp_max < 1):
            raise ValueError('OccupancyGrid: need 0 < miss < 0.5 < hit < 1 and '
                             '0 < clamp_min < occupied_threshold < clamp_max < 1')
        if int(count_hits) < 1 or int(count_misses) < 1 or int(region_occupied_min) < 1:
            raise ValueError('OccupancyGrid: count_hits, count_misses and region_occupied_min must be >= 1')
        if not 0 < region_free_fraction <= 1:
            raise ValueError('OccupancyGrid: region_free_fraction must be in (0, 1]')
        if int(surface_reach) != surface_reach or surface_reach < 0:
            raise ValueError('OccupancyGrid: surface_reach must be a whole number of Cells >= 0, got %r'
                             % (surface_reach,))
        self.surface_reach = int(surface_reach)
        if not (isinstance(known_below, (int, float)) and math.isfinite(known_below) and known_below >= 0):
            raise ValueError('OccupancyGrid: known_below must be a finite distance >= 0 m, got %r' % (known_below,))
        self.known_below = float(known_below)
        self.regions = GridSpec.from_bounds(lo, hi, region_res)
        self.cells = GridSpec(self.regions.lo, cell_res, np.array(self.regions.shape) * self.ratio)
        self.update = update
        self.l_hit, self.l_miss = _logit(hit), _logit(miss)
        self.l_min, self.l_max = _logit(clamp_min), _logit(clamp_max)
        self.l_occ = _logit(occupied_threshold)
        # the log-odds model as the update computes with it (float32), once
        self._model32 = tuple(np.float32(v) for v in (self.l_miss, self.l_min, self.l_hit, self.l_max, self.l_occ)) \
            + (np.uint8(FREE), np.uint8(OCCUPIED))
        self.count_hits, self.count_misses = int(count_hits), int(count_misses)
        self.region_occupied_min = int(region_occupied_min)
        self.region_free_fraction = float(region_free_fraction)
        # Integer thresholds on Cell tallies; the epsilon keeps 0.25 * 125 = 31.25 -> 32 exact.
        self._free_min = max(1, int(math.ceil(region_free_fraction * self.ratio ** 3 - 1e-9)))
        n = self.cells.size
        self._state = np.zeros(n, dtype=np.uint8)
        if update == 'logodds':
            self._logodds = np.zeros(n, dtype=np.float32)
        else:
            self._hits = np.zeros(n, dtype=np.int32)
            self._misses = np.zeros(n, dtype=np.int32)
        self._region_occ = np.zeros(self.regions.size, dtype=np.int32)
        self._region_free = np.zeros(self.regions.size, dtype=np.int32)
        # Regions ever OCCUPIED (keep_obstacles), for the planning mask only
        self._ever_occupied = np.zeros(self.regions.size, dtype=bool) if keep_obstacles else None
        self._status = None
        self._passable_key = None
        self._passable = None
        self._occ_pad = None
        self.scans = 0
        self.outside_points = 0
        self.invalid_points = 0
        LOG.debug('occupancy grid: %s Cells of %g m, %s Regions of %g m, %s update',
                  self.cells.shape, self.cells.res, self.regions.shape, self.regions.res, update)

    # -- building -----------------------------------------------------------------------------

    def integrate(self, origin, hits, clear_ends=None):
        """Adds one scan.

        Args:
            origin (array-like): (3,) sensor origin [m], world frame.
            hits (array-like): (N, 3) beam returns [m]; may be empty.
            clear_ends (array-like or None): (M, 3) far ends of no-return / max-range beams [m].

        Returns:
            int: hits used (inside the bounds). Hits outside the bounds are counted in
            ``outside_points`` and not marked, but the part of their beam inside the map still
            clears; non-finite points are dropped and counted in ``invalid_points``.
        """
        if clear_ends is None:
            clear_ends = np.empty((0, 3))
        free, occupied, info = scan_cells(origin, hits, clear_ends, self.cells, stats=True)
        self.outside_points += info['hits_outside']
        self.invalid_points += info['invalid']
        self._apply(free, occupied)
        self.scans += 1
        return info['hits_inside']

    @property
    def skipped_points(self):
        """int: points refused so far (outside the bounds or not finite)."""
        return self.outside_points + self.invalid_points

    def _apply(self, free, occupied):
        """Updates the Cells of one scan (disjoint index sets) and the Region tallies."""
        if self.update == 'logodds' and raycast.JIT:
            n = len(free) + len(occupied)
            idx, old, new = np.empty(n, np.int64), np.empty(n, np.uint8), np.empty(n, np.uint8)
            k = raycast_jit.apply_logodds(np.asarray(free, np.int64), np.asarray(occupied, np.int64), self._logodds,
                                          self._state, *self._model32, idx, old, new)
            if k:
                self._tally(idx[:k], old[:k], new[:k])
            return
        idx = np.concatenate([free, occupied])
        if idx.size == 0:
            return
        if self.update == 'logodds':
            lf = self._logodds[free] + np.float32(self.l_miss)
            np.maximum(lf, np.float32(self.l_min), out=lf)
            lo = self._logodds[occupied] + np.float32(self.l_hit)
            np.minimum(lo, np.float32(self.l_max), out=lo)
            self._logodds[free] = lf
            self._logodds[occupied] = lo
            value = np.concatenate([lf, lo])
            new = np.where(value > self.l_occ, np.uint8(OCCUPIED), np.uint8(FREE))
        else:
            self._misses[free] += 1
            self._hits[occupied] += 1
            h, m = self._hits[idx], self._misses[idx]
            occ = (h >= self.count_hits) & (h >= m)
            new = np.where(occ, np.uint8(OCCUPIED),
                           np.where(m >= self.count_misses, np.uint8(FREE), np.uint8(UNKNOWN)))
        old = self._state[idx]
        changed = old != new
        if not changed.any():
            return
        idx, old, new = idx[changed], old[changed], new[changed]
        self._state[idx] = new
        self._tally(idx, old, new)

    def _tally(self, idx, old, new):
        """Moves the Region tallies of Cells idx from state old to new."""
        region = self._region_of(idx)
        # Few Cells change state per scan once the map settles, so np.add.at stays cheap.
        np.add.at(self._region_occ, region, (new == OCCUPIED).astype(np.int32) - (old == OCCUPIED))
        np.add.at(self._region_free, region, (new == FREE).astype(np.int32) - (old == FREE))
        if self._ever_occupied is not None:
            self._ever_occupied[region[self._region_occ[region] >= self.region_occupied_min]] = True
        self._status = None
        self._passable_key = None

    def _region_of(self, cell_lin):
        """(K,) Region linear index of Cell linear indices."""
        _, ny, nz = self.cells.shape
        _, ry, rz = self.regions.shape
        r = self.ratio
        i, rem = np.divmod(cell_lin, ny * nz)
        j, k = np.divmod(rem, nz)
        return ((i // r) * ry + j // r) * rz + k // r

    def set_cell_state(self, state):
        """Replaces every Cell's state (a hand-made or replayed map) and recounts the Regions.

        The log-odds (counters) are set to agree with it: OCCUPIED at the upper clamp (count_hits
        hits), FREE at the lower clamp (count_misses misses), UNKNOWN unobserved.

        Args:
            state (array-like): (nx, ny, nz) UNKNOWN / FREE / OCCUPIED.
        """
        state = np.asarray(state, dtype=np.uint8)
        if state.shape != self.cells.shape or state.max(initial=0) > OCCUPIED:
            raise ValueError('set_cell_state: need a %r array of 0/1/2, got %r' % (self.cells.shape, state.shape))
        flat = state.reshape(-1)
        self._state[:] = flat
        if self.update == 'logodds':
            self._logodds[:] = np.select([flat == OCCUPIED, flat == FREE], [self.l_max, self.l_min], 0.0)
        else:
            self._hits[:] = np.where(flat == OCCUPIED, self.count_hits, 0)
            self._misses[:] = np.where(flat == FREE, self.count_misses, 0)
        occ, free = self.recount()
        self._region_occ[:], self._region_free[:] = occ.reshape(-1), free.reshape(-1)
        if self._ever_occupied is not None:
            self._ever_occupied[:] = self._region_occ >= self.region_occupied_min
        self._status = None
        self._passable_key = None

    def reset(self):
        """Forgets everything (as octomap_server's ~reset); parameters are kept."""
        self.__init__(**self._args)

    # -- reading ------------------------------------------------------------------------------

    def cell_state(self):
        """np.ndarray: (nx, ny, nz) uint8 UNKNOWN / FREE / OCCUPIED, a read-only view."""
        view = self._state.reshape(self.cells.shape).view()
        view.flags.writeable = False
        return view

    def cell_probability(self):
        """np.ndarray: (nx, ny, nz) float32 occupancy probability (0.5 where never observed);
        logodds only."""
        if self.update != 'logodds':
            raise ValueError('cell_probability: only for update="logodds"')
        return (1.0 / (1.0 + np.exp(-self._logodds))).reshape(self.cells.shape)

    def region_status(self):
        """np.ndarray: (rx, ry, rz) uint8 UNKNOWN / FREE / OCCUPIED (cached until the next change)."""
        if self._status is None:
            s = np.where(self._region_occ >= self.region_occupied_min, np.uint8(OCCUPIED),
                         np.where(self._region_free >= self._free_min, np.uint8(FREE), np.uint8(UNKNOWN)))
            self._status = s.reshape(self.regions.shape)
            self._status.flags.writeable = False
        return self._status

    def region_counts(self):
        """(occupied, free): (rx, ry, rz) int32 OCCUPIED and FREE Cells per Region."""
        shape = self.regions.shape
        return self._region_occ.reshape(shape).copy(), self._region_free.reshape(shape).copy()

    def recount(self):
        """(occupied, free) per Region recomputed from the Cells by reshape-and-sum (a check on the
        incremental tallies; O(Cells))."""
        rx, ry, rz = self.regions.shape
        r = self.ratio
        blocks = self._state.reshape(rx, r, ry, r, rz, r)
        return ((blocks == OCCUPIED).sum(axis=(1, 3, 5), dtype=np.int32),
                (blocks == FREE).sum(axis=(1, 3, 5), dtype=np.int32))

    def cell_coverage(self):
        """float: known Cells / all Cells (docs/design.md, "Metrics")."""
        known = int(self._region_occ.sum()) + int(self._region_free.sum())
        return known / self.cells.size

    def mesh_coverage(self):
        """float: Regions not UNKNOWN / all Regions (the paper's Eq. 5, docs/design.md, "Metrics")."""
        return np.count_nonzero(self.region_status()) / self.regions.size

    def region_centers(self):
        """np.ndarray: (rx, ry, rz, 3) Region centres [m]."""
        axes = [self.regions.lo[a] + (np.arange(n) + 0.5) * self.regions.res
                for a, n in enumerate(self.regions.shape)]
        return np.stack(np.meshgrid(*axes, indexing='ij'), axis=-1)

    def region_index(self, points):
        """Args: points (array-like): (N, 3) [m]. Returns: np.ndarray (N, 3) int64 Region indices
        (floor; check with ``regions.inside``)."""
        return self.regions.index(points)

    # -- planning -----------------------------------------------------------------------------

    def _near_occupied(self, radius, margin):
        """(rx, ry, rz) bool: Region centre within radius + margin of an OCCUPIED Cell's box or of a
        face of the map volume, or (keep_obstacles) the Region once OCCUPIED."""
        key = (float(radius), float(margin))
        if self._passable_key == key:
            return self._passable
        reach = (radius + margin) / self.cells.res
        limit = reach * reach + _TIE
        r = self.ratio
        # Per axis: Cell offsets w from a Region's first Cell that can lie within reach, and their
        # squared box distance to the Region centre (Cell units).
        w = np.arange(int(math.floor(0.5 * r - reach - 1)), int(math.ceil(0.5 * r + reach + 1)) + 1)
        gap = np.maximum(np.abs(w + 0.5 - 0.5 * r) - 0.5, 0.0) ** 2
        w, gap = w[gap <= limit], gap[gap <= limit]
        pad_lo, pad_hi = max(0, -int(w.min())), max(0, int(w.max()) - r + 1)
        nx, ny, nz = self.cells.shape
        rx, ry, rz = self.regions.shape
        if self._occ_pad is None or self._occ_pad.shape[0] != nx + pad_lo + pad_hi:
            self._occ_pad = np.zeros((nx + pad_lo + pad_hi, ny, nz), dtype=bool)
        occ = self._occ_pad
        np.equal(self._state.reshape(nx, ny, nz), OCCUPIED, out=occ[pad_lo:pad_lo + nx])
        if self.surface_reach:  # a box step per Cell of reach: Chebyshev distance <= surface_reach
            grown = occ[pad_lo:pad_lo + nx]
            for _ in range(self.surface_reach):
                grown = frontier_mod._dilate(grown, (0, 1, 2), diagonal=True)
            grown = grown & (self._state.reshape(nx, ny, nz) == UNKNOWN)
            occ[pad_lo:pad_lo + nx] |= grown
        # x: the nearest occupied Cell along x for each (Region x, Cell y, Cell z), as a rank into
        # the sorted gaps; writing far ranks first lets near ones overwrite them.
        order = np.argsort(gap, kind='stable')
        rank = np.full((rx, ny, nz), len(order), dtype=np.uint16)
        for p in range(len(order) - 1, -1, -1):
            start = pad_lo + int(w[order[p]])
            np.copyto(rank, np.uint16(p), where=occ[start:start + r * rx:r])
        lut = np.append(gap[order], np.inf).astype(np.float32)
        dist = lut[rank]
        # y, then z: min over offsets of (distance so far + this axis' gap), a lower envelope.
        for axis, n_cells, n_regions in ((1, ny, ry), (2, nz, rz)):
            dist = self._envelope(dist, axis, n_cells, n_regions, w, gap)
        near = dist <= limit
        # The faces of the map volume count as obstacles too: nothing outside is mapped, and the
        # floor is there long before a level 2-D scan has hit it under every Region.
        reach_m = radius + margin
        for axis in range(3):
            c = self.regions.lo[axis] + (np.arange(self.regions.shape[axis]) + 0.5) * self.regions.res
            close = (c - self.regions.lo[axis] <= reach_m) | (self.regions.hi[axis] - c <= reach_m)
            index = [None, None, None]
            index[axis] = slice(None)
            near = near | close[tuple(index)]
        if self._ever_occupied is not None:
            near = near | self._ever_occupied.reshape(self.regions.shape)
        if self.known_below > 0:
            near = near | self.unseen_body()
        self._passable_key, self._passable = key, near
        return near

    def body_layers(self):
        """(first, last): the Cell layers, counted from a Region's lowest (negative: in the Regions
        under it), that the box from its centre down to ``known_below`` under it overlaps."""
        r = self.ratio
        centre = 0.5 * r                                    # in Cells from the Region's bottom
        low = centre - self.known_below / self.cells.res
        return int(math.floor(low + 1e-9)), int(math.ceil(centre - 1e-9)) - 1

    def unseen_body(self):
        """(rx, ry, rz) bool: Regions whose footprint holds an UNKNOWN Cell from the centre down to
        ``known_below`` under it (see the module docstring); all False when it is 0. Layers under
        the map volume do not count (its floor face keeps the planner away already)."""
        rx, ry, rz = self.regions.shape
        if self.known_below <= 0:
            return np.zeros((rx, ry, rz), dtype=bool)
        r = self.ratio
        nz = self.cells.shape[2]
        unknown = (self._state.reshape(rx, r, ry, r, nz) == UNKNOWN).any(axis=(1, 3))  # (rx, ry, nz)
        # per Cell layer, Unknown Cells in the footprint up to it: a window is a difference of two
        counted = np.zeros((rx, ry, nz + 1), dtype=np.int32)
        np.cumsum(unknown, axis=2, out=counted[:, :, 1:])
        first, last = self.body_layers()
        bottom = np.arange(rz) * r
        lo = np.clip(bottom + first, 0, nz)
        hi = np.clip(bottom + last + 1, 0, nz)
        return counted[:, :, hi] - counted[:, :, lo] > 0

    def _envelope(self, dist, axis, n_cells, n_regions, w, gap):
        r = self.ratio
        pad_lo, pad_hi = max(0, -int(w.min())), max(0, int(w.max()) - r + 1)
        shape = list(dist.shape)
        shape[axis] = n_cells + pad_lo + pad_hi
        padded = np.full(shape, np.inf, dtype=np.float32)
        sl = [slice(None)] * 3
        sl[axis] = slice(pad_lo, pad_lo + n_cells)
        padded[tuple(sl)] = dist
        out_shape = list(dist.shape)
        out_shape[axis] = n_regions
        out = np.full(out_shape, np.inf, dtype=np.float32)
        for off, g in zip(w, gap):
            start = pad_lo + int(off)
            sl[axis] = slice(start, start + r * n_regions, r)
            np.minimum(out, padded[tuple(sl)] + np.float32(g), out=out)
        return out

    def passable(self, radius=0.25, margin=DEFAULT_MARGIN):
        """The planning mask: FREE Regions (with keep_obstacles: never OCCUPIED) farther than
        radius + margin from every OCCUPIED Cell and from the faces of the map volume (the floor
        among them), and (with known_below) with the Cells under their centre seen.

        Args:
            radius (float): quadrotor radius [m].
            margin (float): extra clearance [m] (see DEFAULT_MARGIN).

        Returns:
            np.ndarray: (rx, ry, rz) bool.
        """
        return (self.region_status() == FREE) & ~self._near_occupied(radius, margin)

    def inflated(self, radius=0.25, margin=DEFAULT_MARGIN):
        """np.ndarray: (rx, ry, rz) bool, FREE Regions rejected only by the inflation (and
        known_below)."""
        return (self.region_status() == FREE) & self._near_occupied(radius, margin)

    def frontiers(self, method='canny', connectivity=6):
        """np.ndarray: (rx, ry, rz) bool frontier Regions (see :mod:`uav_explorer.mapping.frontier`)."""
        return frontier_mod.frontiers(self.region_status(), method=method, connectivity=connectivity)

    def to_message_arrays(self, method='canny', connectivity=6, radius=0.25, margin=DEFAULT_MARGIN):
        """The RegionGrid payload.

        Returns:
            (data, shape): data (rx*ry*rz,) uint8 in C order, status | FRONTIER * frontier |
            INFLATED * inflated; shape (rx, ry, rz).
        """
        status = self.region_status()
        data = status.copy()
        data[self.frontiers(method, connectivity)] |= FRONTIER
        data[self.inflated(radius, margin)] |= INFLATED
        return data.reshape(-1), self.regions.shape
