"""The reconstructed model and its Tanks-and-Temples scores (uav_explorer.evaluation.reconstruction)."""
import numpy as np
import pytest
import trimesh

from uav_explorer.evaluation import reconstruction as R
def test_scores_against_hand_computed_values():
    truth = np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0], [3.0, 0, 0]])
    recon = np.array([[0.0, 0.03, 0], [1.0, 0.08, 0], [5.0, 0, 0]])
    s = R.scores(recon, truth)
    # recon -> truth: 0.03, 0.08, 2.0; truth -> recon: 0.03, 0.08, |(2,0)-(1,0.08)| = 1.0032, 2.0
    assert s['precision_5cm'] == pytest.approx(1 / 3) and s['precision_10cm'] == pytest.approx(2 / 3)
    assert s['recall_5cm'] == pytest.approx(1 / 4) and s['recall_10cm'] == pytest.approx(2 / 4)
    assert s['fscore_5cm'] == pytest.approx(2 * (1 / 3) * (1 / 4) / (1 / 3 + 1 / 4))
    assert s['fscore_10cm'] == pytest.approx(2 * (2 / 3) * 0.5 / (2 / 3 + 0.5))
    d_tr = [0.03, 0.08, np.hypot(1.0, 0.08), 2.0]
    assert s['chamfer_m'] == pytest.approx(np.mean([0.03, 0.08, 2.0]) + np.mean(d_tr))
    empty = R.scores(np.zeros((0, 3)), truth)
    assert empty['fscore_5cm'] == 0.0 and empty['chamfer_m'] is None


def test_a_box_of_voxels_meshes_half_a_voxel_outside_their_centres():
    res = 0.05
    k = np.stack(np.meshgrid(np.arange(10), np.arange(6), np.arange(4), indexing='ij'), -1).reshape(-1, 3)
    centers = (k + 0.5) * res + np.array([1.0, 2.0, 0.5])
    mesh = R.mesh_from_voxels(centers, res)
    lo, hi = centers.min(0) - res / 2, centers.max(0) + res / 2
    np.testing.assert_allclose(mesh.bounds, [lo, hi], atol=1e-9)  # the level set at the voxel faces' planes
    assert mesh.is_watertight
    assert len(R.mesh_from_voxels(np.zeros((0, 3)), res).faces) == 0


def test_the_written_mesh_reads_back_and_lies_on_the_true_surface(tmp_path):
    """A wall mapped as a one-voxel-thick slab: the mesh written as PLY, read back (as MeshLab would)
    and sampled lies within tau of the true plane, and recalls all of it."""
    res = 0.05
    y, z = np.meshgrid(np.arange(40), np.arange(20), indexing='ij')
    wall_x = 3.0
    centers = np.stack([np.full(y.size, wall_x - res / 2), (y.ravel() + 0.5) * res, (z.ravel() + 0.5) * res], 1)
    mesh = R.mesh_from_voxels(centers, res)
    path = tmp_path / 'reconstruction.ply'
    path.write_bytes(R.ply_bytes(mesh))
    back = trimesh.load(str(path), file_type='ply')
    assert len(back.faces) == len(mesh.faces) and np.allclose(back.vertices, mesh.vertices, atol=1e-6)
    points = R.sample(back)
    assert np.abs(points[:, 0] - wall_x).max() <= 0.05  # on the true surface within the smaller tau
    truth = np.stack(np.meshgrid([wall_x], np.linspace(0.05, 1.95, 39), np.linspace(0.05, 0.95, 19),
                                 indexing='ij'), -1).reshape(-1, 3)
    s = R.scores(points, truth)
    assert s['recall_5cm'] == 1.0 and s['precision_10cm'] == 1.0


def test_crop_keeps_the_faces_inside_the_grown_box():
    mesh = trimesh.creation.box(extents=(2, 2, 2))
    part = R.crop(mesh, [-1.1, -1.1, -1.1], [0.0, 1.1, 1.1], margin=0.0)
    assert len(part.faces) > 0 and part.vertices[:, 0].max() <= 0.0
    assert len(R.crop(mesh, [5, 5, 5], [6, 6, 6]).faces) == 0


def test_targets_are_scored_on_their_own_box(single):
    truth = R.Truth(single, density=400)
    lo, hi, pts = truth.targets['duck']
    # voxels at the duck's true surface samples: a near-perfect reconstruction of it
    res = 0.05
    centers = np.unique(np.floor(pts / res), axis=0) * res + res / 2
    s = R.score_targets(centers, res, truth)['duck']
    assert s['recall_10cm'] > 0.98 and s['precision_10cm'] > 0.9
    assert R.mean_over_targets({'a': s, 'b': s})['fscore_5cm'] == pytest.approx(s['fscore_5cm'])


def test_the_monitors_periodic_scores_equal_the_full_ones_without_the_chamfer(single):
    """coverage.csv's recall and F every 5 s come from score_targets(chamfer=False) with the target's
    kept k-d tree: the same numbers, to the bit, as the full scores of the end of a trial."""
    truth = R.Truth(single, density=400)
    res = 0.05
    pts = truth.targets['duck'][2]
    half = pts[pts[:, 0] < np.median(pts[:, 0])]  # half the duck seen: scores well inside (0, 1)
    centers = np.unique(np.floor(half / res), axis=0) * res + res / 2
    full = R.score_targets(centers, res, R.Truth(single, density=400))['duck']
    fast = R.score_targets(centers, res, truth, chamfer=False)['duck']
    again = R.score_targets(centers, res, truth, chamfer=False)['duck']  # the kept tree, second use
    assert 0.2 < full['recall_5cm'] < 0.8 and full['chamfer_m'] > 0
    assert 'chamfer_m' not in fast
    assert fast == again == {k: v for k, v in full.items() if k != 'chamfer_m'}
    assert R.scores(np.zeros((0, 3)), pts, chamfer=False) == {k: 0.0 for k in fast}
