"""Batched OctoMap integration: the merged tree is the tree of inserting the scans one by one."""
import numpy as np
import octomap
import pytest

from uav_explorer.evaluation import scoring
from uav_explorer.mapping.octomap_merge import MergedInserter, tree_grid

RES = 0.05
LO, HI = np.zeros(3), np.array([10.0, 10.0, 5.0])
MAX_RANGE = 4.0


def leaves(tree):
    """Every known voxel of a tree, pruned leaves expanded: (sorted linear keys (K,), log-odds (K,))."""
    c, s, v = [], [], []
    for it in tree.begin_leafs():
        c.append(it.getCoordinate())
        s.append(it.getSize())
        v.append(it.getValue())
    c, n, v = np.array(c).reshape(-1, 3), np.rint(np.array(s) / RES).astype(np.int64), np.array(v)
    keys, vals = [], []
    for size in np.unique(n):
        sel = n == size
        lo = np.rint(c[sel] / RES - size / 2.0).astype(np.int64) + 32768
        g = np.stack(np.meshgrid(*[np.arange(size)] * 3, indexing='ij'), -1).reshape(-1, 3)
        keys.append((lo[:, None] + g[None]).reshape(-1, 3))
        vals.append(np.repeat(v[sel], len(g)))
    k, v = np.concatenate(keys), np.concatenate(vals)
    lin = (k[:, 0] << 32) | (k[:, 1] << 16) | k[:, 2]
    order = np.argsort(lin)
    return lin[order], v[order]


def mirrored(inserter):
    """The inserter's mirror as (sorted linear keys, log-odds), keyed like :func:`leaves`."""
    cells = np.flatnonzero(np.isfinite(inserter._values))
    k = inserter.spec.unravel(cells) + np.rint(inserter.spec.lo / RES).astype(np.int64) + 32768
    lin = (k[:, 0] << 32) | (k[:, 1] << 16) | k[:, 2]
    order = np.argsort(lin)
    return lin[order], inserter._values[cells][order].astype(np.float64)


def compare(a, b):
    """Voxels known to only one of two (keys, values) maps, of different occupancy, and of log-odds
    differing by more than 1e-4."""
    (la, va), (lb, vb) = a, b
    both, ia, ib = np.intersect1d(la, lb, assume_unique=True, return_indices=True)
    dv = np.abs(va[ia] - vb[ib])
    return {'known': len(la) + len(lb) - len(both), 'only_one': len(la) + len(lb) - 2 * len(both),
            'occupancy': int(((va[ia] >= 0) != (vb[ib] >= 0)).sum()), 'value': int((dv > 1e-4).sum()),
            'max_dv': float(dv.max())}


def random_scans(n=60, seed=0, no_return=0.0):
    """Scans from random origins in the box, 200-1081 beams in random 3-D directions, ranges up to
    6 m (beyond MAX_RANGE for some), 4 mm noise, every point inside the box."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        o = LO + 0.5 + rng.random(3) * (HI - LO - 1.0)
        k = int(rng.integers(200, 1082))
        d = rng.normal(size=(k, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        with np.errstate(divide='ignore'):
            wall = np.where(d > 0, (HI - 1e-3 - o) / d, (LO + 1e-3 - o) / d).min(axis=1)
        r = np.minimum(np.minimum(wall, rng.uniform(0.3, 6.0, k)) + rng.normal(0.0, 0.004, k), wall)
        pts = o + d * r[:, None]
        clear = rng.random(k) < no_return
        out.append((o, pts[~clear], pts[clear]))
    return out


def merged_tree(scans, batch=20, **kw):
    tree = octomap.OcTree(RES)
    inserter = MergedInserter(tree, batch=batch, max_range=MAX_RANGE, lo=LO, hi=HI, **kw)
    for origin, hits, clear in scans:
        inserter.add_scan(origin, hits, clear)
    inserter.flush()
    return tree, inserter


def one_by_one(scans, inserter):
    """The same per-scan voxel sets applied scan by scan with updateNodes."""
    tree = octomap.OcTree(RES)
    for origin, hits, clear in scans:
        free, occupied = inserter.scan_sets(origin, hits, clear)
        tree.updateNodes(inserter.spec.centers(occupied), True)
        tree.updateNodes(inserter.spec.centers(free), False)
    return tree


@pytest.fixture(scope='module')
def scans():
    return random_scans()


@pytest.fixture(scope='module')
def merged(scans):
    return merged_tree(scans)


def test_merged_tree_equals_sequential_insert_point_cloud(scans, merged):
    sequential = octomap.OcTree(RES)
    for origin, hits, _ in scans:
        sequential.insertPointCloud(hits, origin, MAX_RANGE, False)
    d = compare(leaves(sequential), mirrored(merged[1]))  # the mirror is the tree: see below
    # measured: 0 voxels known to one only, 0 of other occupancy, 2 of ~1 M one miss apart
    # (octomap's key-space DDA on rays that graze a voxel edge)
    assert d['known'] > 500000
    assert d['only_one'] <= 1e-3 * d['known']
    assert d['occupancy'] <= 1e-3 * d['known']
    assert d['value'] <= 1e-3 * d['known']


def test_merging_changes_nothing():
    with_clears = random_scans(30, seed=1, no_return=0.1)
    _, inserter = merged_tree(with_clears)
    d = compare(mirrored(inserter), leaves(one_by_one(with_clears, inserter)))
    assert d['only_one'] == 0 and d['occupancy'] == 0 and d['value'] == 0
    assert d['max_dv'] < 1e-5  # float32 rounding of m * miss_log vs m additions


def test_lazy_eval_gives_the_same_leaves():
    few = random_scans(12, seed=2)
    _, a = merged_tree(few, batch=5)
    b, _ = merged_tree(few, batch=5, lazy_eval=True)
    d = compare(mirrored(a), leaves(b))
    assert d['only_one'] == 0 and d['occupancy'] == 0 and d['max_dv'] == 0.0


def test_the_mirror_is_the_tree(merged):
    tree, inserter = merged
    lin, values = leaves(tree)
    mlin, mvalues = mirrored(inserter)
    np.testing.assert_array_equal(mlin, lin)  # the same known voxels
    np.testing.assert_array_equal(mvalues, values)  # bit for bit
    a, b = inserter.occupied_centers(), scoring.occupied_centers(tree)
    assert len(a) == len(b) > 1000
    np.testing.assert_array_equal(np.unique(np.round(a / RES - 0.5)), np.unique(np.round(b / RES - 0.5)))


def test_saving_a_bt_keeps_the_mirror_in_step(tmp_path):
    tree, inserter = merged_tree(random_scans(6, seed=4), batch=4)
    before = inserter.occupied_cells()
    assert inserter.save(str(tmp_path / 'map.bt'))
    np.testing.assert_array_equal(mirrored(inserter)[1], leaves(tree)[1])  # now max-likelihood
    np.testing.assert_array_equal(inserter.occupied_cells(), before)
    back = octomap.OcTree(RES)
    assert back.readBinary(str(tmp_path / 'map.bt').encode())
    assert len(scoring.occupied_centers(back)) == len(before)
    assert inserter.save(str(tmp_path / 'map.ot'))


def test_binary_is_the_bt_file_of_a_copy_and_leaves_the_live_map_alone(tmp_path):
    # what octomap_server used to save: the full tree to a file, read back, writeBinary of that copy
    tree, inserter = merged_tree(random_scans(6, seed=5), batch=4)
    before = leaves(tree)
    assert inserter.save(str(tmp_path / 'full.ot'))
    copy = scoring.read_tree(str(tmp_path / 'full.ot'))
    assert copy.writeBinary(str(tmp_path / 'copy.bt').encode())
    data = inserter.binary()
    assert data == (tmp_path / 'copy.bt').read_bytes()
    after = leaves(tree)
    np.testing.assert_array_equal(after[0], before[0])
    np.testing.assert_array_equal(after[1], before[1])  # still log-odds, not max-likelihood


def voxel_value(tree, p):
    node = tree.search(np.asarray(p, dtype=np.float64))
    try:
        return node.getValue()
    except Exception:  # the binding raises on a missing node
        return None


def test_one_scan_follows_insert_point_cloud_semantics():
    tree = octomap.OcTree(RES)
    inserter = MergedInserter(tree, batch=1, max_range=3.0, lo=LO, hi=HI)
    o = np.array([1.025, 1.025, 1.025])
    hits = np.array([[3.025, 1.025, 1.025],    # +x, 2 m: occupied at its end
                     [1.025, 4.525, 1.025],    # +y, 3.5 m: beyond max range, clears to 3 m only
                     [1.025, 1.025, 2.025]])   # +z, 1 m
    clears = np.array([[1.025, 1.025, 0.125]])  # -z, no return: clears through its end voxel
    inserter.add_scan(o, np.vstack([hits, [[3.025, 1.025, 1.025]]]), clears)  # a duplicate hit
    hit, miss = tree.getProbHitLog(), tree.getProbMissLog()
    assert voxel_value(tree, hits[0]) == pytest.approx(hit)
    assert voxel_value(tree, [2.025, 1.025, 1.025]) == pytest.approx(miss)
    assert voxel_value(tree, o) == pytest.approx(miss)  # the origin's voxel is cleared
    assert voxel_value(tree, [1.025, 3.975, 1.025]) == pytest.approx(miss)
    assert voxel_value(tree, [1.025, 4.025, 1.025]) is None  # the voxel at 3 m: not cleared
    assert voxel_value(tree, hits[1]) is None  # no occupied end beyond max range
    assert voxel_value(tree, [1.025, 1.025, 0.125]) == pytest.approx(miss)
    assert voxel_value(tree, [1.025, 1.025, 0.075]) is None
    # occupied wins over free: a beam through the first hit's voxel leaves it a single hit
    inserter.add_scan(o, np.array([[3.025, 1.025, 1.025], [4.025, 1.025, 1.025]]))
    assert voxel_value(tree, hits[0]) == pytest.approx(2 * hit)
    assert voxel_value(tree, [3.525, 1.025, 1.025]) == pytest.approx(miss)


def test_nothing_reaches_the_tree_before_a_flush():
    tree = octomap.OcTree(RES)
    inserter = MergedInserter(tree, batch=3, lo=LO, hi=HI)
    scan = random_scans(1, seed=3)[0]
    inserter.add_scan(*scan)
    inserter.add_scan(*scan)
    assert tree.size() == 0 and inserter.pending == 2
    inserter.add_scan(*scan)  # the third flushes
    assert tree.size() > 0 and inserter.pending == 0
    inserter.add_scan(*scan)
    inserter.discard()
    assert inserter.flush() == 0
    inserter.clear()
    assert tree.size() == 0 and len(inserter.occupied_cells()) == 0


def test_only_voxels_inside_the_bounds_are_updated():
    tree = octomap.OcTree(RES)
    inserter = MergedInserter(tree, batch=1, lo=[0, 0, 0], hi=[2, 2, 2])
    inserter.add_scan([1.025, 1.025, 1.025], np.array([[3.525, 1.025, 1.025], [1.525, 1.025, 1.025]]))
    assert voxel_value(tree, [1.975, 1.025, 1.025]) is not None
    assert voxel_value(tree, [2.025, 1.025, 1.025]) is None
    assert voxel_value(tree, [3.525, 1.025, 1.025]) is None
    assert voxel_value(tree, [1.525, 1.025, 1.025]) > 0


def test_the_grid_follows_the_tree_bbx():
    tree = octomap.OcTree(RES)
    with pytest.raises(ValueError):
        tree_grid(tree)
    tree.setBBXMin(np.array([1.0, 1.0, 0.0]))
    tree.setBBXMax(np.array([4.0, 4.0, 2.0]))
    tree.useBBXLimit(True)
    spec = tree_grid(tree, lo=LO, hi=HI)
    np.testing.assert_allclose(spec.lo, [1.0, 1.0, 0.0])
    assert spec.shape == (61, 61, 41)  # octomap's BBX keys are inclusive at both ends
    assert tree_grid(octomap.OcTree(RES), lo=[0.01, 0, 0], hi=[1, 1, 1]).shape == (20, 20, 20)
    with pytest.raises(ValueError):
        MergedInserter(octomap.OcTree(RES), batch=0, lo=LO, hi=HI)


def test_compiled_flush_writes_the_numpy_flush_map_byte_for_byte(tmp_path):
    """The compiled batch bookkeeping (raycast.JIT) is the numpy code made fast: the same updates
    reach the tree in the same order, so the saved .bt files are the same bytes, and the mirrors
    hold the same float32 values."""
    from uav_explorer.mapping import raycast
    scans = random_scans(45, seed=5, no_return=0.05)
    files = []
    for jit in (True, False):
        raycast.JIT = jit
        try:
            tree, inserter = merged_tree(scans, batch=20)
            values = inserter._values.copy()
            path = str(tmp_path / ('jit%d.bt' % jit))
            assert inserter.save(path)
        finally:
            raycast.JIT = True
        with open(path, 'rb') as f:
            files.append((f.read(), values))
    assert files[0][0] == files[1][0]
    assert np.array_equal(files[0][1], files[1][1], equal_nan=True)
