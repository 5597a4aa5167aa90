"""Ground-truth scoring (docs/design.md, "Metrics"): sampling, the three metrics, OcTree extraction, .bt files."""
import textwrap

import numpy as np
import octomap
import pytest

from uav_explorer.evaluation import scoring
from uav_explorer.core.world import load_world

RES = 0.05


@pytest.fixture(scope='module')
def kd_scorer(single):
    return scoring.Scorer(single, resolution=None)


def write_world(tmp_path, objects='', room=True):
    text = textwrap.dedent('''\
        name: custom
        bounds: {min: [0, 0, 0], max: [10, 10, 5]}
        start: [1, 1, 0]
        ''')
    if room:
        text += 'room: {height: 2.5, thickness: 0.15}\n'
    if objects:
        text += 'objects:\n' + textwrap.indent(textwrap.dedent(objects), '  ')
    path = tmp_path / 'custom.yaml'
    path.write_text(text)
    return load_world(str(path))


def voxelise(points, res=RES):
    """Centres of the voxels holding the points."""
    return (np.unique(np.floor(points / res).astype(np.int64), axis=0) + 0.5) * res


def tree_of(centers, res=RES):
    tree = octomap.OcTree(res)
    tree.updateNodes(centers, True)
    return tree


def surface_index(world, name):
    return [s.name for s in world.surfaces()].index(name)


# --- sampling ------------------------------------------------------------------------------------

def test_density_is_400_per_m2_on_the_floor(single):
    pts, target, surface = scoring.sample_surfaces(single, density=400.0, seed=0)
    floor = surface == surface_index(single, 'floor')
    # 100 m² of floor: 40000 expected, binomial sd ~ 170
    assert abs(floor.sum() - 40000) < 1000
    assert np.all(pts[floor, 2] == 0.0)
    assert np.all(pts >= single.bounds_min) and np.all(pts <= single.bounds_max)
    assert 80000 < len(pts) < 90000


def test_samples_are_uniform_over_the_floor(single):
    pts, _, surface = scoring.sample_surfaces(single, seed=1)
    floor = pts[surface == surface_index(single, 'floor')]
    counts, _, _ = np.histogram2d(floor[:, 0], floor[:, 1], bins=5, range=[[0, 10], [0, 10]])
    expected = len(floor) / 25.0
    assert np.all(np.abs(counts - expected) < 5 * np.sqrt(expected))


def test_box_faces_get_samples_in_proportion_to_area(tmp_path):
    world = write_world(tmp_path, '- {name: block, box: {size: [2.0, 1.0, 0.5]}, position: [5, 5, 0]}\n',
                        room=False)
    pts, target, surface = scoring.sample_surfaces(world, density=2000.0, seed=3)
    box = pts[surface == surface_index(world, 'block')]
    half = np.array([1.0, 0.5, 0.25])
    rel = np.abs(box - [5, 5, 0.25])
    face = np.argmin(np.abs(rel - half), axis=1)  # the axis whose coordinate sits on a face
    counts = np.bincount(face, minlength=3)
    areas = np.array([1.0 * 0.5, 2.0 * 0.5, 2.0 * 1.0]) * 2  # faces normal to x, y, z
    expected = len(box) * areas / areas.sum()
    assert abs(len(box) - 2000 * areas.sum()) < 5 * np.sqrt(2000 * areas.sum())
    assert np.all(np.abs(counts - expected) < 5 * np.sqrt(expected))
    assert not target.any()


def test_sampling_is_reproducible_from_the_seed(single):
    a = scoring.sample_surfaces(single, seed=7)
    b = scoring.sample_surfaces(single, seed=7)
    c = scoring.sample_surfaces(single, seed=8)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert len(a[0]) != len(c[0]) or not np.array_equal(a[0], c[0])


def test_only_the_duck_is_a_target(single):
    _, target, surface = scoring.sample_surfaces(single)
    duck = surface_index(single, 'duck')
    np.testing.assert_array_equal(target, surface == duck)
    assert abs(target.sum() - 400 * 7.0) < 400  # the duck's area is ~7.0 m²


# --- the metrics ---------------------------------------------------------------------------------

def test_a_map_of_the_true_surface_scores_one(scorer):
    tree = tree_of(voxelise(scorer.samples))
    r = scorer.score(scoring.occupied_centers(tree))
    assert r['surface_completeness'] == 1.0
    assert r['target_completeness'] == 1.0
    assert r['surface_accuracy'] == 1.0
    assert r['occupied_voxels'] == len(voxelise(scorer.samples))


def test_an_empty_map_scores_zero(scorer):
    r = scorer.score(scoring.occupied_centers(octomap.OcTree(RES)))
    assert r == {'surface_completeness': 0.0, 'target_completeness': 0.0, 'surface_accuracy': 0.0,
                 'occupied_voxels': 0}


def test_shifted_voxels_lose_accuracy_and_completeness(scorer):
    centers = voxelise(scorer.samples)
    shifted = scorer.score(centers + np.array([0.0, 0.0, 0.3]))
    # the floor (~47 % of the samples) is now 0.3 m off; the walls stay covered
    assert 0.35 < shifted['surface_accuracy'] < 0.65
    assert shifted['surface_completeness'] < 0.6
    diagonal = scorer.score(centers + 0.3 / np.sqrt(3))
    assert diagonal['surface_accuracy'] < 0.4
    assert diagonal['surface_completeness'] < 0.1


def test_accuracy_uses_the_exact_distance_not_the_nearest_sample(tmp_path):
    world = write_world(tmp_path, room=False)  # the floor alone
    sparse_scorer = scoring.Scorer(world, density=4.0, seed=0)  # samples ~0.5 m apart
    xy = (np.stack(np.meshgrid(np.arange(40), np.arange(40)), -1).reshape(-1, 2) + 0.5) * RES + 3.0
    for z, expected in ((0.075, 1.0), (0.125, 0.0)):
        centers = np.c_[xy, np.full(len(xy), z)]
        assert sparse_scorer.score(centers)['surface_accuracy'] == expected
    # off the grid (KD-tree path): 9 cm is within 10 cm, 11 cm is not
    for z, expected in ((0.09, 1.0), (0.11, 0.0)):
        centers = np.c_[xy + 0.013, np.full(len(xy), z)]
        assert sparse_scorer.score(centers)['surface_accuracy'] == expected


def test_target_completeness_counts_only_the_duck(scorer):
    on_duck = voxelise(scorer.samples[scorer.target])
    r = scorer.score(on_duck)
    assert r['target_completeness'] == 1.0
    assert r['surface_completeness'] < 0.06
    off_duck = voxelise(scorer.samples[~scorer.target])
    r = scorer.score(off_duck)
    assert r['surface_completeness'] > 0.95
    assert r['target_completeness'] < 0.25  # only where the floor is within 10 cm of the duck (0.18)


def test_a_world_without_targets_has_no_target_completeness(tmp_path):
    s = scoring.Scorer(write_world(tmp_path))
    r = s.score(voxelise(s.samples))
    assert r['target_completeness'] is None
    assert r['surface_completeness'] == 1.0


def test_grid_and_kd_tree_paths_agree(scorer, kd_scorer):
    rng = np.random.default_rng(5)
    centers = voxelise(scorer.samples)
    noisy = np.vstack([centers[rng.random(len(centers)) < 0.4],
                       (np.floor(rng.random((3000, 3)) * [10, 10, 3] / RES) + 0.5) * RES,
                       centers[:3000] + np.array([0.05, 0.0, 0.1])])
    a, b = scorer.score(noisy), kd_scorer.score(noisy)
    assert a == b
    assert scorer.score(noisy) == a  # memoised verdicts change nothing
    assert 0.0 < a['surface_accuracy'] < 1.0 and 0.0 < a['surface_completeness'] < 1.0
    # The per-sample verdict behind completeness is the same on both paths, and is what score counts.
    covered = scorer.covered(noisy)
    np.testing.assert_array_equal(covered, kd_scorer.covered(noisy))
    assert covered.mean() == a['surface_completeness']
    assert covered[scorer.target].mean() == a['target_completeness']
    assert not scorer.covered(np.zeros((0, 3))).any()


def test_a_sequence_of_maps_scores_as_each_map_alone(scorer, kd_scorer):
    """The grid path keeps the last map's coverage and updates it by the voxels that changed: maps
    that grow, lose voxels (cleared by later scans), come back empty or start over each score as
    the KD-tree path scores them afresh."""
    rng = np.random.default_rng(11)
    full = voxelise(scorer.samples)
    order = rng.permutation(len(full))
    maps = [full[order[:n]] for n in (200, 2000, 9000)]
    maps.append(np.delete(maps[-1], rng.choice(len(maps[-1]), 4000, replace=False), axis=0))  # freed
    maps += [np.zeros((0, 3)), maps[1], full, full[order[len(full) // 2:]]]
    for i, m in enumerate(maps):
        assert scorer.score(m) == kd_scorer.score(m), 'map %d of the sequence' % i
        np.testing.assert_array_equal(scorer.covered(m), kd_scorer.covered(m))
    assert 0.0 < scorer.score(maps[3])['surface_completeness'] < scorer.score(maps[2])['surface_completeness']


# --- OcTree extraction and files ------------------------------------------------------------------

def test_occupied_centers_expands_pruned_leaves():
    block = (np.stack(np.meshgrid(*[np.arange(32)] * 3, indexing='ij'), -1).reshape(-1, 3) + 0.5) * RES + 1.6
    tree = octomap.OcTree(RES)
    for _ in range(4):  # clamp every voxel so that the block prunes
        tree.updateNodes(block, True)
    free = np.array([[0.025, 0.025, 0.025], [0.075, 0.025, 0.025]])
    tree.updateNodes(free, False)
    assert tree.getNumLeafNodes() < 100  # the 32768 voxels became one 1.6 m leaf
    centers = scoring.occupied_centers(tree)
    assert len(centers) == len(block)
    np.testing.assert_array_equal(np.unique(np.round(centers / RES - 0.5)), np.arange(32, 64))
    assert set(map(tuple, np.round(centers, 6))) == set(map(tuple, np.round(block, 6)))


def test_score_bt_reads_and_scores_a_file(tmp_path, single, scorer):
    centers = voxelise(scorer.samples)
    tree = tree_of(centers[::2])
    tree.updateNodes(np.array([[5.025, 5.025, 4.025]]), False)
    path = str(tmp_path / 'map.bt')
    assert tree.writeBinary(path.encode())
    expected = scorer.score(centers[::2])
    assert scoring.score_bt(path, single, scorer=scorer) == expected
    assert expected['occupied_voxels'] == len(centers[::2])
    with pytest.raises(ValueError):
        (tmp_path / 'junk.bt').write_text('not a map')
        scoring.read_tree(str(tmp_path / 'junk.bt'))
