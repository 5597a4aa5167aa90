"""Frontier Regions: FREE Regions next to UNKNOWN ones. ROS-free (numpy, OpenCV).

Two detectors over a Region status grid ``(rx, ry, rz)`` of UNKNOWN 0 / FREE 1 / OCCUPIED 2 (flag bits
above ``STATUS_MASK`` are ignored, so a published RegionGrid ``data`` array may be passed back in):

* :func:`neighbour_frontiers` — FREE with an UNKNOWN 6- or 26-neighbour. Outside the grid counts as
  not unknown (there is nothing to explore there).
* :func:`canny_frontiers` — the paper's method: OpenCV's Canny on each z-slice of the known/unknown
  image marks the boundary, and FREE Regions on it are frontiers; ``include_z`` adds the FREE Regions
  whose z-neighbour is UNKNOWN, which a 2-D detector cannot see.

Where the two agree (proved exhaustively on every 4x4 slice and on random grids in
``test/unit/test_frontier.py``), for every status grid:

* ``canny_frontiers(s, include_z=True, in_plane=4) == neighbour_frontiers(s, 6)``;
* ``canny_frontiers(s, include_z=True, in_plane=8)`` is FREE with an UNKNOWN in-plane 8-neighbour or
  z-neighbour: it contains the 6-neighbour set and is contained in the 26-neighbour set (it lacks the
  16 neighbours diagonal across slices); on a single z-slice (rz = 1) it equals the 26-neighbour set;
* with ``include_z=False`` each slice is the in-plane 4- (or 8-) neighbour test of that slice alone.

Why Canny needs help to be exact. On a binary image Canny's Sobel response is equal on both pixels of
a step, and non-maximum suppression keeps exactly one of them — for OpenCV, the one at the lower
index — so the edge lies on the unknown side of half the boundary; and on one-pixel-wide structures
the 3x3 Sobel responses cancel and no edge survives at all (the naive ``FREE & Canny`` misses most
frontiers of a noisy grid). Both are fixed here: each slice is upsampled 3x (nearest), so the middle
sub-pixel of every Region side sees only that Region and its neighbour across the side and every
known/unknown pair of neighbours yields one surviving edge pixel in one of the two Regions; and an
edge that falls in an UNKNOWN Region marks the FREE Regions next to it (``in_plane`` neighbours).
"""
import logging

import cv2
import numpy as np

from uav_explorer.core.status import FREE, OCCUPIED, STATUS_MASK, UNKNOWN  # noqa: F401 (re-exported)

LOG = logging.getLogger(__name__)

#: Upsampling factor for Canny; 3 is the smallest that gives every Region side a private middle pixel.
CANNY_UPSAMPLE = 3
#: Canny hysteresis thresholds: any step on a 0/255 image has an L1 Sobel magnitude >= 255.
CANNY_THRESHOLD = 100


def _status(status):
    s = np.asarray(status)
    if s.ndim != 3:
        raise ValueError('frontier: status must be (rx, ry, rz), got shape %r' % (s.shape,))
    return s.astype(np.uint8, copy=False) & STATUS_MASK


def _dilate(mask, axes, diagonal):
    """Boolean dilation by one step along ``axes``: a cross (face neighbours) or, if ``diagonal``, a
    box (all neighbours in those axes). Outside the array counts as False."""
    if diagonal:
        out = mask
        for ax in axes:
            grown = out.copy()
            _or_shifted(grown, out, ax)
            out = grown
        return out
    out = mask.copy()
    for ax in axes:
        _or_shifted(out, mask, ax)
    return out


def _or_shifted(dst, src, ax):
    """dst |= src shifted by +1 and by -1 along ax."""
    n = src.shape[ax]
    if n < 2:
        return
    lo = [slice(None)] * src.ndim
    hi = [slice(None)] * src.ndim
    lo[ax], hi[ax] = slice(0, n - 1), slice(1, n)
    lo, hi = tuple(lo), tuple(hi)
    dst[hi] |= src[lo]
    dst[lo] |= src[hi]


def neighbour_frontiers(status, connectivity=6):
    """FREE Regions with at least one UNKNOWN neighbour in 3-D.

    Args:
        status (np.ndarray): (rx, ry, rz) uint8 Region status (flag bits ignored).
        connectivity (int): 6 (face neighbours) or 26 (face, edge and corner neighbours).

    Returns:
        np.ndarray: (rx, ry, rz) bool.
    """
    if connectivity not in (6, 26):
        raise ValueError('neighbour_frontiers: connectivity must be 6 or 26, got %r' % (connectivity,))
    s = _status(status)
    near = _dilate(s == UNKNOWN, (0, 1, 2), diagonal=connectivity == 26)
    return (s == FREE) & near


def canny_edges(known):
    """Canny edges of the known/unknown image of each z-slice, pooled back to Regions.

    Args:
        known (np.ndarray): (rx, ry, rz) bool.

    Returns:
        np.ndarray: (rx, ry, rz) bool, True for Regions holding an edge pixel of their slice.
    """
    rx, ry, rz = known.shape
    up = CANNY_UPSAMPLE
    # Slices first and contiguous: cv2 wants one C-ordered uint8 image per call.
    img = np.where(np.moveaxis(known, 2, 0), np.uint8(255), np.uint8(0))
    img = np.repeat(np.repeat(img, up, axis=1), up, axis=2)
    edges = np.empty_like(img)
    for k in range(rz):
        # One call per slice: tiling slices into one image would let Sobel and non-maximum
        # suppression look across slice borders.
        cv2.Canny(img[k], CANNY_THRESHOLD, CANNY_THRESHOLD, edges=edges[k])
    pooled = edges.reshape(rz, rx, up, ry, up).max(axis=(2, 4)) > 0
    return np.moveaxis(pooled, 0, 2)


def canny_frontiers(status, include_z=True, in_plane=4):
    """The paper's frontiers: FREE Regions on the Canny known/unknown boundary of their z-slice.

    See the module docstring for the exact relation to :func:`neighbour_frontiers`.

    Args:
        status (np.ndarray): (rx, ry, rz) uint8 Region status (flag bits ignored).
        include_z (bool): also FREE Regions whose z-neighbour (above or below) is UNKNOWN.
        in_plane (int): 4 or 8 — which in-plane neighbours of an edge in an UNKNOWN Region are
            marked (the edge of a boundary lands on one side of it, see the module docstring).

    Returns:
        np.ndarray: (rx, ry, rz) bool.
    """
    if in_plane not in (4, 8):
        raise ValueError('canny_frontiers: in_plane must be 4 or 8, got %r' % (in_plane,))
    s = _status(status)
    unknown = s == UNKNOWN
    free = s == FREE
    if not (unknown.any() and free.any()):
        return np.zeros(s.shape, dtype=bool)
    edges = canny_edges(~unknown)
    touching = edges | _dilate(edges & unknown, (0, 1), diagonal=in_plane == 8)
    if include_z:
        below_above = np.zeros_like(unknown)
        _or_shifted(below_above, unknown, 2)
        touching |= below_above
    return free & touching


def frontiers(status, method='canny', connectivity=6, include_z=True):
    """Frontier Regions by either detector.

    Args:
        status (np.ndarray): (rx, ry, rz) uint8 Region status (flag bits ignored).
        method (str): 'canny' (the paper's) or 'neighbour'.
        connectivity (int): 6 or 26. For 'canny' it picks the in-plane neighbourhood (6 -> 4,
            26 -> 8), so that 'canny' and 'neighbour' give the same set at connectivity 6.
        include_z (bool): 'canny' only, see :func:`canny_frontiers`.

    Returns:
        np.ndarray: (rx, ry, rz) bool.
    """
    if method == 'neighbour':
        return neighbour_frontiers(status, connectivity)
    if method == 'canny':
        if connectivity not in (6, 26):
            raise ValueError('frontiers: connectivity must be 6 or 26, got %r' % (connectivity,))
        return canny_frontiers(status, include_z=include_z, in_plane=4 if connectivity == 6 else 8)
    raise ValueError("frontiers: method must be 'canny' or 'neighbour', got %r" % (method,))
