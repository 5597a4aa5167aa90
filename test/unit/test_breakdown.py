"""What a map missed (uav_explorer.evaluation.breakdown): per surface, height band and side of the targets."""
import json

import numpy as np
import octomap
import pytest

from uav_explorer.evaluation import breakdown
RES = 0.05


def voxelise(points):
    return (np.unique(np.floor(points / RES).astype(np.int64), axis=0) + 0.5) * RES


def duck(scorer):
    return scorer.samples[scorer.target]


def test_a_map_of_the_ducks_plus_x_half_above_half_a_metre(single, scorer):
    d = duck(scorer)
    seen = d[(d[:, 0] > 5.0) & (d[:, 2] >= 0.5)]
    result = breakdown.breakdown(scorer, single, voxelise(seen), z_step=0.5, sectors=4)
    rows = {r['name']: r for r in result['surfaces']}
    assert rows['duck']['target'] and rows['duck']['samples'] == len(d)
    assert rows['floor']['covered'] == 0.0 and not rows['floor']['target']
    assert result['target_completeness'] == pytest.approx(rows['duck']['covered'])
    # Height bands of 0.5 m: nothing below 0.5 m (voxels reach 0.1 m down at most with tol).
    heights = result['target_height']
    assert heights[0][:2] == (0.0, 0.5) and heights[0][3] < 0.1
    for lo, hi, n, f in heights[1:]:
        band = d[(d[:, 2] >= lo) & (d[:, 2] < hi)]
        # Covered: every sample of the band on the +x side (beyond the tolerance), none far on -x.
        assert (band[:, 0] > 5.1).sum() <= round(n * f) <= (band[:, 0] > 4.85).sum()
    assert sum(n for _, _, n, _ in heights) == len(d)
    # Sides about the duck's footprint centre (5, 5): the +x sectors [-90, 0) and [0, 90) are mostly
    # in the map, the -x ones [-180, -90) and [90, 180) only where they reach x = 5 (the tolerance).
    sides = result['target_side']
    assert [(lo, hi) for lo, hi, _, _ in sides] == [(-180, -90), (-90, 0), (0, 90), (90, 180)]
    az = breakdown.azimuths(d, [[5.0, 5.0]] * len(d))
    for lo, hi, n, f in sides:
        side = d[(az >= lo) & (az < hi)]
        assert n == len(side)
        assert ((side[:, 0] > 5.1) & (side[:, 2] >= 0.6)).sum() <= round(n * f) <= (side[:, 0] > 4.85).sum()
    assert sides[1][3] > 0.5 and sides[2][3] > 0.5 and sides[0][3] < 0.1 and sides[3][3] < 0.1


def test_bands_put_each_value_in_one_bin_and_the_top_edge_in_the_last():
    rows = breakdown.bands([0.0, 0.1, 0.5, 1.0], np.array([True, False, True, True]), np.array([0.0, 0.5, 1.0]))
    assert rows == [(0.0, 0.5, 2, 0.5), (0.5, 1.0, 2, 1.0)]
    assert breakdown.bands([], np.zeros(0, bool), np.array([0.0, 1.0])) == [(0.0, 1.0, 0, None)]
    np.testing.assert_allclose(breakdown.height_edges(np.array([0.05, 1.53]), 0.2), np.arange(9) * 0.2)
    with pytest.raises(ValueError, match='z step'):
        breakdown.height_edges(np.array([1.0]), 0)
    np.testing.assert_allclose(breakdown.azimuths([[6, 5, 0], [5, 6, 0], [4, 5, 0]], [[5, 5]] * 3), [0, 90, -180])


def test_cli_reads_a_trial_directory_and_refuses_bad_input(tmp_path, scorer, capsys):
    trial_dir = tmp_path / 'trial'
    trial_dir.mkdir()
    tree = octomap.OcTree(RES)
    tree.updateNodes(voxelise(duck(scorer)), True)
    assert tree.writeBinary(str(trial_dir / 'map.bt').encode())
    # No summary.json: the world is unknown.
    assert breakdown.main([str(trial_dir)]) == 2
    assert 'pass --world' in capsys.readouterr().err
    (trial_dir / 'summary.json').write_text(json.dumps({'world': 'single_target', 'status': 'ok'}))
    assert breakdown.main([str(trial_dir), '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['world'] == 'single_target' and out['target_completeness'] == 1.0
    assert breakdown.main([str(trial_dir / 'map.bt'), '--world', 'single_target']) == 0
    text = capsys.readouterr().out
    assert 'target_completeness 100.0%' in text and 'by side' in text
    assert breakdown.main([str(tmp_path / 'nothing')]) == 2
    assert 'no such trial directory' in capsys.readouterr().err
    assert breakdown.main([str(trial_dir / 'map.bt')]) == 2
    assert 'needs --world' in capsys.readouterr().err
    assert breakdown.main([str(trial_dir), '--world', 'atlantis']) == 2
    assert 'valid names' in capsys.readouterr().err
    (tmp_path / 'empty').mkdir()
    assert breakdown.main([str(tmp_path / 'empty')]) == 2
    assert 'no map.bt' in capsys.readouterr().err
    assert breakdown.main([str(trial_dir), '--sectors', '0']) == 2
    assert 'sectors' in capsys.readouterr().err


def test_a_kept_held_out_record_is_broken_down_against_the_world_its_world_file_names(tmp_path, capsys):
    # A held-out world's summary says world "atrium"; only its world_file says where it is shipped.
    trial_dir = tmp_path / 'atrium_fuel_0'
    trial_dir.mkdir()
    assert octomap.OcTree(RES).writeBinary(str(trial_dir / 'map.bt').encode())
    (trial_dir / 'summary.json').write_text(json.dumps(
        {'world': 'atrium', 'world_file': 'config/worlds/held_out/atrium.yaml', 'status': 'ok'}))
    assert breakdown.main([str(trial_dir), '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['world'] == 'held_out/atrium' and out['target_completeness'] == 0.0
    (trial_dir / 'summary.json').write_text(json.dumps(
        {'world': 'atlantis', 'world_file': '/gone/atlantis.yaml', 'status': 'ok'}))
    assert breakdown.main([str(trial_dir)]) == 2
    err = capsys.readouterr().err
    assert "world 'atlantis' (world_file '/gone/atlantis.yaml') is neither a file here nor a shipped world" in err
    assert 'pass --world' in err


def test_several_maps_of_one_world_are_drawn_side_by_side_and_of_two_worlds_refused(tmp_path, scorer, capsys):
    pts = duck(scorer)
    for name, keep in (('whole', pts), ('top', pts[pts[:, 2] >= 0.5])):
        folder = tmp_path / name
        folder.mkdir()
        tree = octomap.OcTree(RES)
        tree.updateNodes(voxelise(keep), True)
        assert tree.writeBinary(str(folder / 'map.bt').encode())
        (folder / 'summary.json').write_text(json.dumps({'world': 'single_target', 'status': 'ok',
                                                         'strategy': 'view_gain', 'seed': 3, 'duration': 120}))
    figure = tmp_path / 'both.png'
    assert breakdown.main([str(tmp_path / 'whole'), str(tmp_path / 'top'), '--json', '--plot', str(figure)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r['target_completeness'] == 1.0 for r in out] == [True, False]
    low = [f for lo, hi, n, f in out[1]['target_height'] if hi <= 0.5]
    assert low and max(low) < 0.05                       # the second map has nothing of the duck below 0.5 m
    assert figure.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and figure.stat().st_size > 20000
    assert breakdown.label(str(tmp_path / 'top')) == 'view_gain/3 at 120 s'
    (tmp_path / 'variant').mkdir()
    (tmp_path / 'variant' / 'summary.json').write_text(json.dumps({
        'world': 'single_target', 'strategy': 'view_gain', 'seed': 3, 'duration': 120,
        'nbv_params': {'view_gain': {'heights': [0.5, 1.0], 'lam': 0.5}}}))
    assert breakdown.label(str(tmp_path / 'variant')) == 'view_gain/3 at 120 s, view_gain/heights=[0.5, 1.0]; view_gain/lam=0.5'
    # another world's map beside them: refused, naming each map's world, and no figure is written
    (tmp_path / 'top' / 'summary.json').write_text(json.dumps({'world': 'multiple_targets', 'status': 'ok'}))
    figure.unlink()
    assert breakdown.main([str(tmp_path / 'whole'), str(tmp_path / 'top'), '--plot', str(figure)]) == 2
    err = capsys.readouterr().err
    assert 'different worlds' in err and 'single_target' in err and 'multiple_targets' in err
    assert not figure.exists()
    assert breakdown.main([str(tmp_path / 'whole'), '--plot', str(tmp_path / 'both.svg')]) == 2
    assert 'name it FILE.png' in capsys.readouterr().err
