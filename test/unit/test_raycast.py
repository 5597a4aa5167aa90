"""Exact voxel traversal (uav_explorer.mapping.raycast) against a brute-force slab test of every cell."""
import numpy as np
import pytest

from uav_explorer.mapping import raycast
from uav_explorer.mapping.raycast import GridSpec, scan_cells, traverse

#: An awkward grid: non-zero corner, non-round resolution, unequal sides.
SPEC = GridSpec([-1.0, 0.5, 0.2], 0.3, (7, 5, 6))
#: Cells whose overlap with a segment is shorter than this are ambiguous in floating point [m].
TOL = 1e-9


def brute_force(origin, ends, spec, include_end, tol):
    """Cells that some segment overlaps by more than ``tol`` [m], by slab intersection with every
    cell of the box; each segment's own end cell removed (or added, with include_end)."""
    ijk = spec.unravel(np.arange(spec.size))
    lo = spec.lo + ijk * spec.res
    hi = lo + spec.res
    out = set()
    for end in np.asarray(ends, dtype=np.float64).reshape(-1, 3):
        d = end - origin
        with np.errstate(divide='ignore', invalid='ignore'):
            ta, tb = (lo - origin) / d, (hi - origin) / d
        inside = (origin > lo) & (origin < hi)
        tmin = np.where(d == 0, np.where(inside, -np.inf, np.inf), np.minimum(ta, tb))
        tmax = np.where(d == 0, np.where(inside, np.inf, -np.inf), np.maximum(ta, tb))
        t0 = np.maximum(tmin.max(axis=1), 0.0)
        t1 = np.minimum(tmax.min(axis=1), 1.0)
        cells = set(np.flatnonzero((t1 - t0) * np.linalg.norm(d) > tol).tolist())
        e = spec.index(end[None])
        if spec.inside(e)[0]:
            (cells.add if include_end else cells.discard)(int(spec.linear(e)[0]))
        out |= cells
    return out


def check(origin, ends, spec=SPEC, include_end=False):
    origin = np.asarray(origin, dtype=np.float64)
    got = traverse(origin, ends, spec, include_end)
    assert got.dtype == np.int64
    assert len(np.unique(got)) == len(got), 'duplicates in the result'
    got = set(got.tolist())
    surely = brute_force(origin, ends, spec, include_end, TOL)
    maybe = brute_force(origin, ends, spec, include_end, -TOL)
    assert surely <= got <= maybe, (sorted(surely - got), sorted(got - maybe))


def random_rays(rng, n, lo=-2.5, hi=3.5):
    return rng.uniform(lo, hi, 3), rng.uniform(lo, hi, (n, 3))


@pytest.mark.parametrize('include_end', [False, True])
def test_random_rays_match_brute_force(include_end):
    # The box spans [-1, 1.1] x [0.5, 2] x [0.2, 2]; origins and ends fall inside and outside it.
    rng = np.random.default_rng(1)
    for _ in range(150):
        origin, ends = random_rays(rng, 3)
        check(origin, ends, include_end=include_end)


def test_many_rays_from_one_origin_inside():
    rng = np.random.default_rng(2)
    origin = np.array([0.05, 1.21, 1.07])
    check(origin, rng.uniform(-2.5, 3.5, (300, 3)))
    check(origin, rng.uniform(-2.5, 3.5, (300, 3)), include_end=True)


def test_rays_starting_outside_the_box():
    rng = np.random.default_rng(3)
    for origin in ([-3.0, 1.0, 1.0], [0.0, 5.0, 1.0], [2.0, 3.0, -1.0], [-2.0, -1.0, 4.0]):
        check(origin, rng.uniform(-2.5, 3.5, (100, 3)))
    # Passing through the whole box, missing it, and stopping before it.
    check([-3.0, 1.1, 1.1], [[3.0, 1.3, 0.9], [3.0, 4.0, 4.0], [-1.5, 1.1, 1.1]])
    assert len(traverse([-3.0, 1.1, 1.1], [[-1.5, 1.1, 1.1]], SPEC)) == 0


def test_origin_on_the_box_faces():
    rng = np.random.default_rng(8)
    for origin in ([-1.0, 1.0, 1.0], [0.3, 2.0, 1.3], [-1.0, 0.5, 0.2], [0.4, 1.7, 2.0]):
        check(origin, rng.uniform(-2.5, 3.5, (100, 3)))


def test_axis_parallel_and_planar_rays():
    rng = np.random.default_rng(4)
    for _ in range(60):
        origin = rng.uniform(-2.5, 3.5, 3)
        ends = np.repeat(origin[None], 6, axis=0)
        for a in range(3):
            ends[2 * a, a] += rng.uniform(0.1, 4.0)
            ends[2 * a + 1, a] -= rng.uniform(0.1, 4.0)
        check(origin, ends)
        planar = origin + rng.uniform(-3, 3, (3, 3)) * (np.arange(3) != rng.integers(3))
        check(origin, planar, include_end=True)


def test_origin_exactly_on_cell_planes():
    # With 0.25 m cells the origin lies on a plane of every axis; the first cell follows the ray.
    spec = GridSpec([-1.0, 0.5, 0.2], 0.25, (8, 6, 7))
    rng = np.random.default_rng(5)
    origin = np.array([-0.5, 1.0, 0.7])
    assert np.all(np.abs((origin - spec.lo) / spec.res - np.round((origin - spec.lo) / spec.res)) < 1e-12)
    check(origin, origin + rng.uniform(-2, 2, (200, 3)), spec)
    one = traverse(origin, [origin + [-0.1, -0.1, -0.1]], spec, include_end=True)
    assert spec.unravel(one).tolist() == [[1, 1, 1]]


def test_include_end_semantics():
    spec = GridSpec([0, 0, 0], 1.0, (10, 3, 3))
    o = [0.5, 1.5, 1.5]
    cells = lambda s: sorted(spec.unravel(s)[:, 0].tolist())  # noqa: E731
    assert cells(traverse(o, [[4.5, 1.5, 1.5]], spec)) == [0, 1, 2, 3]
    assert cells(traverse(o, [[4.5, 1.5, 1.5]], spec, include_end=True)) == [0, 1, 2, 3, 4]
    # A segment inside one cell: nothing without its end cell.
    assert len(traverse(o, [[0.7, 1.5, 1.5]], spec)) == 0
    # Each segment drops only its own end: cell 2 is another segment's interior.
    assert cells(traverse(o, [[2.5, 1.5, 1.5], [4.5, 1.5, 1.5]], spec)) == [0, 1, 2, 3]
    # Ends outside the grid: clipped at the box, nothing to exclude.
    assert cells(traverse(o, [[14.5, 1.5, 1.5]], spec)) == list(range(10))
    # Zero-length segments and non-finite rows add nothing.
    assert len(traverse(o, [o, [np.nan, 1, 1]], spec, include_end=False)) == 0
    assert len(traverse(o, np.zeros((0, 3)), spec)) == 0


def test_scan_cells_occupied_wins_and_each_cell_once():
    spec = GridSpec([0, 0, 0], 1.0, (10, 3, 3))
    o = [0.5, 1.5, 1.5]
    # Beam A ends in cell 3; beam B passes through cell 3 to cell 6; beam C has no return.
    free, occ = scan_cells(o, [[3.5, 1.5, 1.5], [6.5, 1.6, 1.5]], [[8.5, 1.4, 1.5]], spec)
    x = lambda s: sorted(spec.unravel(s)[:, 0].tolist())  # noqa: E731
    assert x(occ) == [3, 6]
    assert x(free) == [0, 1, 2, 4, 5, 7, 8]  # no-return beam clears its own end cell 8
    assert not set(free.tolist()) & set(occ.tolist())
    assert len(np.unique(free)) == len(free) and len(np.unique(occ)) == len(occ)


def test_scan_cells_matches_its_definition_on_random_scans():
    rng = np.random.default_rng(6)
    for _ in range(20):
        origin, hits = random_rays(rng, 40)
        clear = rng.uniform(-4, 5, (15, 3))
        free, occ = scan_cells(origin, hits, clear, SPEC)
        ijk = SPEC.index(hits)
        want_occ = set(SPEC.linear(ijk[SPEC.inside(ijk)]).tolist())
        want_free = (set(traverse(origin, hits, SPEC).tolist())
                     | set(traverse(origin, clear, SPEC, include_end=True).tolist())) - want_occ
        assert set(occ.tolist()) == want_occ
        assert set(free.tolist()) == want_free


def test_scan_cells_empty_and_stats():
    empty = np.zeros((0, 3))
    free, occ = scan_cells([0, 1, 1], empty, empty, SPEC)
    assert free.size == 0 and occ.size == 0
    free, occ, info = scan_cells([0, 1, 1], [[0.5, 1.2, 1.0], [9, 9, 9], [np.inf, 0, 0]], empty, SPEC,
                                 stats=True)
    assert info == dict(hits_inside=1, hits_outside=1, invalid=1)
    assert len(occ) == 1 and len(free) > 0
    with pytest.raises(ValueError):
        scan_cells([np.nan, 1, 1], [[0.5, 1.2, 1.0]], empty, SPEC)


def test_gridspec_helpers():
    spec = GridSpec.from_bounds([0, 0, 0], [10, 10, 5], 0.1)
    assert spec.shape == (100, 100, 50) and spec.size == 500000
    np.testing.assert_allclose(spec.hi, [10, 10, 5])
    assert GridSpec.from_bounds([0, 0, 0], [1.05, 1, 1], 0.5).shape == (3, 2, 2)
    ijk = np.array([[0, 0, 0], [1, 2, 3], [99, 99, 49]])
    lin = spec.linear(ijk)
    assert lin.tolist() == [0, (1 * 100 + 2) * 50 + 3, spec.size - 1]
    assert spec.unravel(lin).tolist() == ijk.tolist()
    np.testing.assert_allclose(spec.centers(lin[:2]), [[0.05, 0.05, 0.05], [0.15, 0.25, 0.35]])
    assert spec.index([[0.05, 9.99, 4.99], [-0.01, 0, 5.0]]).tolist() == [[0, 99, 49], [-1, 0, 50]]
    assert spec.inside([[0, 99, 49], [-1, 0, 0], [0, 0, 50]]).tolist() == [True, False, False]
    with pytest.raises(ValueError):
        GridSpec([0, 0, 0], 0.0, (1, 1, 1))


def test_unique_cells_with_exclusion():
    lin = np.array([5, 3, 5, 9, 3, 3, 0])
    assert sorted(raycast.unique_cells(lin, 10).tolist()) == [0, 3, 5, 9]
    assert sorted(raycast.unique_cells(lin, 10, exclude=np.array([3, 7])).tolist()) == [0, 5, 9]
    assert raycast.unique_cells(np.array([], dtype=np.int64), 10).size == 0


def _both(fn, *args, **kw):
    """fn's result with the compiled kernels and with numpy only (raycast.JIT off)."""
    assert raycast.JIT
    jit = fn(*args, **kw)
    raycast.JIT = False
    try:
        ref = fn(*args, **kw)
    finally:
        raycast.JIT = True
    return jit, ref


@pytest.mark.parametrize('case', range(12))
def test_compiled_kernels_give_the_numpy_entries_in_the_same_order(case):
    """The JIT path is a faster way to the same map: the same cells, in the same order (a scan's
    update order reaches the OctoMap tree), on room-scale scans from inside, outside and on planes."""
    rng = np.random.default_rng(case)
    spec = GridSpec([0.0, 0.0, 0.0], 0.05, (200, 200, 100)) if case % 2 else SPEC
    hi = spec.hi
    origin = rng.uniform(spec.lo, hi) if case % 3 else np.round(rng.uniform(spec.lo, hi) / spec.res) * spec.res
    if case == 5:
        origin = spec.lo - 0.7  # outside the box
    angles = np.linspace(-2.3562, 2.3562, 1081)
    tilt = rng.normal(0, 0.3, 1081)
    r = rng.uniform(0.2, 12.0, 1081)
    ends = origin + r[:, None] * np.stack([np.cos(angles), np.sin(angles), np.sin(tilt)], axis=1)
    hits, clear = ends[::2], ends[1::2]
    for jit, ref in [_both(scan_cells, origin, hits, clear, spec),
                     _both(traverse, origin, ends, spec, include_end=False),
                     _both(traverse, origin, ends, spec, include_end=True)]:
        for a, b in zip(jit if isinstance(jit, tuple) else (jit,), ref if isinstance(ref, tuple) else (ref,)):
            assert a.dtype == b.dtype and np.array_equal(a, b)
    lin = rng.integers(0, spec.size, 5000)
    jit, ref = _both(raycast.unique_cells, lin, spec.size, exclude=lin[:50])
    assert np.array_equal(jit, ref)
