"""Frontier Regions (uav_explorer.mapping.frontier): both detectors, and exactly where they agree."""
import cv2
import numpy as np
import pytest

from uav_explorer.mapping import frontier
from uav_explorer.mapping.frontier import FREE, OCCUPIED, UNKNOWN, canny_frontiers, frontiers, neighbour_frontiers


def in_plane_reference(status, diagonal):
    """FREE with an UNKNOWN in-plane neighbour (4 or 8), by explicit loops over offsets."""
    s = np.asarray(status) & 3
    unknown = np.pad(s == UNKNOWN, ((1, 1), (1, 1), (0, 0)))
    near = np.zeros(s.shape, bool)
    rx, ry, _ = s.shape
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            if (dx, dy) == (0, 0) or (not diagonal and dx and dy):
                continue
            near |= unknown[1 + dx:1 + dx + rx, 1 + dy:1 + dy + ry]
    return (s == FREE) & near


def neighbour_reference(status, offsets):
    s = np.asarray(status) & 3
    unknown = np.pad(s == UNKNOWN, 1)
    near = np.zeros(s.shape, bool)
    rx, ry, rz = s.shape
    for d in offsets:
        near |= unknown[1 + d[0]:1 + d[0] + rx, 1 + d[1]:1 + d[1] + ry, 1 + d[2]:1 + d[2] + rz]
    return (s == FREE) & near


ALL26 = [(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1) if (a, b, c) != (0, 0, 0)]
FACE6 = [d for d in ALL26 if sum(map(abs, d)) == 1]
TEN = [d for d in ALL26 if d[2] == 0 or d[:2] == (0, 0)]   # in-plane 8 plus straight up and down


def random_status(rng, shape):
    return rng.choice([UNKNOWN, FREE, OCCUPIED], size=shape, p=rng.dirichlet([1, 1, 1])).astype(np.uint8)


def test_hand_made_room():
    # A 6 x 6 x 3 grid: an explored box in the middle slice, unknown elsewhere, one wall Region.
    s = np.zeros((6, 6, 3), np.uint8)
    s[1:5, 1:5, 1] = FREE
    s[2, 2, 1] = OCCUPIED
    s[:, :, 0] = FREE          # the floor slice known everywhere
    nb6 = neighbour_frontiers(s, 6)
    # Every FREE Region of the middle slice touches the unknown top slice; the ring also touches
    # the unknown border of its own slice. The floor touches the unknown middle slice off the box.
    assert nb6[1:5, 1:5, 1].sum() == 15 and not nb6[2, 2, 1]
    assert nb6[:, :, 0].sum() == 36 - 16
    assert not nb6[:, :, 2].any()
    assert np.array_equal(canny_frontiers(s), nb6)
    # In-plane only: the ring of the box is a frontier, its interior is not.
    flat = canny_frontiers(s, include_z=False)
    assert flat[1, 1, 1] and flat[4, 3, 1] and not flat[3, 3, 1] and not flat[:, :, 0].any()


def test_diagonal_contact():
    # A FREE Region whose only UNKNOWN neighbour is diagonal (in the plane, and across slices).
    s = np.full((3, 3, 1), FREE, np.uint8)
    s[0, 0, 0] = UNKNOWN
    assert not neighbour_frontiers(s, 6)[1, 1, 0] and neighbour_frontiers(s, 26)[1, 1, 0]
    assert not canny_frontiers(s, in_plane=4)[1, 1, 0] and canny_frontiers(s, in_plane=8)[1, 1, 0]
    s3 = np.full((3, 3, 3), FREE, np.uint8)
    s3[0, 0, 0] = UNKNOWN
    assert neighbour_frontiers(s3, 26)[1, 1, 1] and not canny_frontiers(s3, in_plane=8)[1, 1, 1]


def test_border_is_not_unknown_and_flag_bits_are_ignored():
    s = np.full((4, 4, 2), FREE, np.uint8)
    assert not neighbour_frontiers(s, 26).any() and not canny_frontiers(s).any()
    s[1, 1, 1] = OCCUPIED | 8
    s[0, 0, 0] = FREE | 4 | 8
    assert not canny_frontiers(s).any()
    s[3, 3, 1] = UNKNOWN
    assert np.array_equal(canny_frontiers(s), neighbour_frontiers(s, 6))
    assert neighbour_frontiers(s, 6).sum() == 3


@pytest.mark.parametrize('in_plane', [4, 8])
def test_canny_equals_in_plane_test_on_every_4x4_slice(in_plane):
    # All 65536 known/unknown patterns of a 4 x 4 slice, each as its own z-slice.
    codes = np.arange(1 << 16)
    known = ((codes[:, None] >> np.arange(16)) & 1).astype(bool).reshape(-1, 4, 4)
    s = np.ascontiguousarray(np.moveaxis(np.where(known, FREE, UNKNOWN).astype(np.uint8), 0, 2))
    got = canny_frontiers(s, include_z=False, in_plane=in_plane)
    assert np.array_equal(got, in_plane_reference(s, diagonal=in_plane == 8))


def test_canny_and_neighbour_agree_on_random_grids():
    rng = np.random.default_rng(0)
    for _ in range(300):
        s = random_status(rng, tuple(rng.integers(1, 13, 3)))
        c4, c8 = canny_frontiers(s, in_plane=4), canny_frontiers(s, in_plane=8)
        nb6, nb26 = neighbour_frontiers(s, 6), neighbour_frontiers(s, 26)
        assert np.array_equal(c4, nb6)
        assert np.array_equal(c8, neighbour_reference(s, TEN))
        assert not (nb6 & ~c8).any() and not (c8 & ~nb26).any()
        assert np.array_equal(nb6, neighbour_reference(s, FACE6))
        assert np.array_equal(nb26, neighbour_reference(s, ALL26))
        flat = s[:, :, :1]
        assert np.array_equal(canny_frontiers(flat, in_plane=8), neighbour_frontiers(flat, 26))
        assert np.array_equal(canny_frontiers(s, include_z=False, in_plane=8), in_plane_reference(s, True))


def test_canny_on_blob_shaped_grids_of_seed_size():
    rng = np.random.default_rng(1)
    for _ in range(20):
        s = np.full((20, 20, 10), UNKNOWN, np.uint8)
        field = cv2.GaussianBlur(rng.random((20, 20)), (0, 0), 2.5)
        known = field > np.quantile(field, rng.uniform(0.2, 0.8))
        s[known, 2:6] = FREE
        s[rng.random(s.shape) < 0.03] = OCCUPIED
        assert np.array_equal(frontiers(s, 'canny'), frontiers(s, 'neighbour'))
        assert np.array_equal(frontiers(s, 'canny', 26), neighbour_reference(s, TEN))


def test_plain_canny_alone_misses_frontiers():
    # Why canny_frontiers upsamples: FREE & Canny at the native resolution loses half of a square
    # hole's rim (non-maximum suppression keeps one side of each step), though never adds any.
    s = np.full((9, 9, 1), FREE, np.uint8)
    s[3:6, 3:6, 0] = UNKNOWN
    img = np.where(s[:, :, 0] == UNKNOWN, 0, 255).astype(np.uint8)
    plain = (cv2.Canny(img, 100, 100) > 0) & (s[:, :, 0] == FREE)
    want = in_plane_reference(s, True)[:, :, 0]
    assert not (plain & ~want).any() and plain.sum() < want.sum()
    assert np.array_equal(canny_frontiers(s, in_plane=8)[:, :, 0], want)


def test_bad_arguments():
    s = np.zeros((2, 2, 2), np.uint8)
    with pytest.raises(ValueError):
        neighbour_frontiers(s, 18)
    with pytest.raises(ValueError):
        canny_frontiers(s, in_plane=6)
    with pytest.raises(ValueError):
        frontiers(s, 'sobel')
    with pytest.raises(ValueError):
        frontiers(np.zeros((2, 2), np.uint8))
    assert frontier.frontiers(s).dtype == bool


def test_dilation_equals_scipy_ndimage():
    """frontier's shifted-OR dilation is bit-identical to scipy.ndimage.binary_dilation (kept
    because it is ~3x faster on the Region grid, bench/library_swaps.py)."""
    from scipy import ndimage
    from uav_explorer.mapping.frontier import _dilate
    rng = np.random.default_rng(3)
    for shape in ((20, 20, 10), (1, 4, 3), (5, 1, 1), (2, 2, 2)):
        for _ in range(20):
            m = rng.random(shape) < 0.2
            assert np.array_equal(_dilate(m, (0, 1, 2), diagonal=False),
                                  ndimage.binary_dilation(m, structure=ndimage.generate_binary_structure(3, 1)))
            assert np.array_equal(_dilate(m, (0, 1, 2), diagonal=True),
                                  ndimage.binary_dilation(m, structure=np.ones((3, 3, 3), bool)))
            st = np.zeros((3, 3, 3), bool)
            st[:, :, 1] = True
            assert np.array_equal(_dilate(m, (0, 1), diagonal=True), ndimage.binary_dilation(m, structure=st))
