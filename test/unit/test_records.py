"""A sweep's trial records (uav_explorer.study.records): small enough for git, the same report, resumable."""
import json
import os

import numpy as np
import pytest

from uav_explorer.study import records
from uav_explorer.study.sweep import args as sweep_args
from uav_explorer.study.report import cli as report_cli
from uav_explorer.evaluation.trial_dir import read_summary
from uav_explorer.core.world import worlds_dir

HEADER = ('t,mesh_coverage,cell_coverage,surface_completeness,target_completeness,surface_accuracy,'
          'occupied_voxels,collisions,path_length_m,replans')
SETTINGS = {'duration': 570.0, 'record': False}


def add_trial(root, world, strategy, seed, final, status='ok', duration=570.0):
    """A trial as experiment_monitor writes it: summary.json, coverage.csv every 0.25 s, map.bt."""
    folder = root / world / strategy / str(seed)
    folder.mkdir(parents=True)
    summary = {'status': status, 'reason': '' if status == 'ok' else 'sim died', 'world': world,
               'world_file': '/some/where/.ws/src/uav_explorer/config/worlds/%s.yaml' % world,
               'strategy': strategy, 'seed': seed, 'duration': duration, 'mesh_coverage': final,
               'target_completeness': final - 0.1, 'surface_completeness': final - 0.2, 'collisions': 0,
               'rtf': 2.5}
    (folder / 'summary.json').write_text(json.dumps(summary, indent=2))
    t = np.arange(0.25, duration + 1e-9, 0.25)
    ramp = final * (1 - np.exp(-t / (30.0 + seed)))   # a different curve per seed
    lines = [HEADER] + ['%g,%.6g,%.6g,%.6g,%.6g,1,%d,0,%.6g,%d' % (x, y, y, y - 0.2 * y, y - 0.1 * y, 10 * x, x, x // 5)
                        for x, y in zip(t, ramp)]
    (folder / 'coverage.csv').write_text('\n'.join(lines) + '\n')
    (folder / 'map.bt').write_bytes(b'# Octomap OcTree binary file\n')
    return folder


def a_sweep(root, stopped=False):
    root.mkdir(parents=True)
    for seed, (a, b) in enumerate([(0.99, 0.95), (0.97, 0.96), (0.98, 0.93)]):
        add_trial(root, 'single_target', 'frontier_random', seed, a)
        add_trial(root, 'single_target', 'random_walk', seed, b)
    add_trial(root, 'single_target', 'random_walk', 3, 0.1, status='failed')
    if stopped:     # Ctrl-C of the sweep stopped a trial: not a record, the sweep runs it again
        folder = add_trial(root, 'single_target', 'frontier_random', 3, 0.01, status='failed')
        summary = json.loads((folder / 'summary.json').read_text())
        summary['reason'] = 'interrupted at t=4.00 s of 570 s'
        (folder / 'summary.json').write_text(json.dumps(summary))
    (root / 'logs' / 'single_target_random_walk_0').mkdir(parents=True)
    (root / 'sweep.json').write_text(json.dumps({'settings': SETTINGS, 'runs': [{'jobs': 3, 'trials_run': 7}]}))
    return root


def test_thin_keeps_first_last_and_every_step_unchanged():
    text = HEADER + '\n' + ''.join('%g,%g,,,,,,,,\n' % (t, t / 100) for t in np.arange(0.25, 12.01, 0.25))
    kept = records.thin(text, 5.0).splitlines()
    assert kept[0] == HEADER
    assert [row.split(',')[:2] for row in kept[1:]] == [['0.25', '0.0025'], ['5', '0.05'], ['10', '0.1'],
                                                       ['12', '0.12']]


def test_records_are_small_and_give_the_same_table(tmp_path):
    full = a_sweep(tmp_path / 'full' / 'reproduction')
    kept = tmp_path / 'kept' / 'reproduction'
    assert records.keep(str(full), str(kept)) == (7, 0)

    assert sorted(os.listdir(kept)) == ['single_target', 'sweep.json']      # no logs
    folder = kept / 'single_target' / 'random_walk' / '0'
    assert sorted(os.listdir(folder)) == ['coverage.csv', 'summary.json']   # no map, no bag
    assert len((folder / 'coverage.csv').read_text().splitlines()) == 1 + 1 + 570 // 5   # header, 0.25 s, 5 … 570 s
    assert os.path.getsize(folder / 'coverage.csv') * 15 < os.path.getsize(full / 'single_target' / 'random_walk'
                                                                           / '0' / 'coverage.csv')
    # the failed trial is kept as failed, not dropped
    assert read_summary(str(kept / 'single_target' / 'random_walk' / '3'))['status'] == 'failed'

    report_cli.write_report(str(full))
    report_cli.write_report(str(kept))
    table = (full / 'table.md').read_text()
    assert '60 s' in table and '300 s' in table        # the times the records must hold
    assert (kept / 'table.md').read_text() == table
    assert (kept / 'table.csv').read_text() == (full / 'table.csv').read_text()
    assert os.path.isfile(kept / 'curves_single_target.png')


def test_world_file_of_the_package_is_kept_relative_a_users_own_as_is():
    shipped = records.portable({'world_file': '/any/ws/src/uav_explorer/config/worlds/single_target.yaml'})
    assert shipped['world_file'] == os.path.join('config', 'worlds', 'single_target.yaml')
    package = os.path.dirname(os.path.dirname(worlds_dir()))
    assert os.path.isfile(os.path.join(package, shipped['world_file']))     # names a file of the package
    held_out = records.portable({'world_file': '/any/ws/src/uav_explorer/config/worlds/held_out/atrium.yaml'})
    assert held_out['world_file'] == os.path.join('config', 'worlds', 'held_out', 'atrium.yaml')
    assert os.path.isfile(os.path.join(package, held_out['world_file']))
    own = {'world_file': '/data/config/worlds/my_room.yaml'}      # not a world of this package
    assert records.portable(own) == own


def test_a_sweep_resumes_from_restored_records(tmp_path):
    full = a_sweep(tmp_path / 'full', stopped=True)
    kept = tmp_path / 'kept'
    assert records.keep(str(full), str(kept)) == (7, 0)
    assert not (kept / 'single_target' / 'frontier_random' / '3').exists()     # the interrupted trial
    restored = tmp_path / 'restored'
    assert records.keep(str(kept), str(restored)) == (7, 0)
    for w, s, seed in sweep_args.plan(['single_target'], ['frontier_random', 'random_walk'], 4):
        done = sweep_args.is_done(read_summary(sweep_args.trial_path(str(restored), w, s, seed)), 570.0)
        assert done == (seed < 3), (s, seed)       # seed 3 failed or was stopped: it runs again
    args = sweep_args.parser().parse_args(['--worlds', 'single_target', '--strategies', 'random_walk',
                                      '--seeds', '4', '--duration', '570', '--out', str(restored)])
    sweep_args.check_args(args)                          # same settings: the sweep takes the folder


def test_a_trial_already_there_is_left_alone(tmp_path):
    full = a_sweep(tmp_path / 'full')
    kept = tmp_path / 'kept'
    records.keep(str(full), str(kept))
    # restoring into the full sweep itself would replace full coverage.csv files by thinned ones
    before = (full / 'single_target' / 'frontier_random' / '1' / 'coverage.csv').read_text()
    assert records.keep(str(kept), str(full)) == (0, 7)
    assert (full / 'single_target' / 'frontier_random' / '1' / 'coverage.csv').read_text() == before
    # one more seed in the sweep: only that one is written
    add_trial(full, 'single_target', 'frontier_random', 4, 0.96)
    assert records.keep(str(full), str(kept)) == (1, 7)


def test_two_sweeps_into_one_dest_keep_both_runs(tmp_path):
    # the paper strategies, then view_gain on the same worlds and settings, kept in one records folder
    first, second, kept = a_sweep(tmp_path / 'first'), tmp_path / 'second', tmp_path / 'kept'
    records.keep(str(first), str(kept))
    second.mkdir()
    add_trial(second, 'single_target', 'view_gain', 0, 0.99)
    (second / 'sweep.json').write_text(json.dumps({'settings': SETTINGS, 'runs': [{'jobs': 1, 'trials_run': 1}]}))
    assert records.keep(str(second), str(kept)) == (1, 0)
    runs = json.loads((kept / 'sweep.json').read_text())['runs']
    assert runs == [{'jobs': 3, 'trials_run': 7}, {'jobs': 1, 'trials_run': 1}]
    records.keep(str(second), str(kept))            # again: nothing new, no run listed twice
    assert json.loads((kept / 'sweep.json').read_text())['runs'] == runs


def test_bad_input_is_refused_before_anything_is_written(tmp_path):
    with pytest.raises(records.RecordsError, match='no trials under .*summary.json'):
        records.keep(str(tmp_path), str(tmp_path / 'dest'))

    full = a_sweep(tmp_path / 'full')
    bad = full / 'single_target' / 'random_walk' / '2' / 'summary.json'
    good = bad.read_text()
    bad.write_text('{"status": "ok",')
    with pytest.raises(ValueError, match='random_walk/2/summary.json: malformed summary.json'):
        records.keep(str(full), str(tmp_path / 'dest'))
    assert not (tmp_path / 'dest').exists()
    bad.write_text(good)

    cov = full / 'single_target' / 'random_walk' / '1' / 'coverage.csv'
    cov.write_text(HEADER + '\n0.25,0.1\nlate,0.2\n')
    with pytest.raises(records.RecordsError, match=r'random_walk/1/coverage.csv: row 3 has no numeric t'):
        records.keep(str(full), str(tmp_path / 'dest'))
    assert not (tmp_path / 'dest').exists()
    cov.unlink()

    other = tmp_path / 'other'
    other.mkdir()
    (other / 'sweep.json').write_text(json.dumps({'settings': {'duration': 60.0, 'record': False}, 'runs': []}))
    with pytest.raises(records.RecordsError, match='other settings'):
        records.keep(str(full), str(other))
    assert os.listdir(other) == ['sweep.json']

    with pytest.raises(records.RecordsError, match='same folder'):
        records.keep(str(full), str(full))


def test_cli_exit_status_and_messages(tmp_path, capsys):
    assert records.main([str(tmp_path / 'missing'), str(tmp_path / 'dest')]) == 2
    assert 'missing is not a directory' in capsys.readouterr().err
    full = a_sweep(tmp_path / 'full')
    assert records.main([str(full), str(tmp_path / 'dest'), '--step', '0']) == 2
    assert '--step must be > 0' in capsys.readouterr().err
    assert records.main([str(full), str(tmp_path / 'dest')]) == 0
    assert '7 trial(s)' in capsys.readouterr().out


def test_project_keeps_the_columns_a_record_has_as_their_text():
    text = 't,a,b,new\n0.25,0.0165,3,\n0.5,1e-05,4,0.9\n'
    assert records.project(text, ['t', 'a', 'b']) == 't,a,b\n0.25,0.0165,3\n0.5,1e-05,4\n'
    assert records.project(text, ['b', 't']) == 'b,t\n3,0.25\n4,0.5\n'
    with pytest.raises(ValueError, match='coverage.csv: no column gone'):
        records.project(text, ['t', 'gone'])


def test_two_trial_directories_differ_in_what_changed_and_not_in_the_machines_fields(tmp_path):
    from uav_explorer.evaluation.trial_dir import differences
    a, b = tmp_path / 'a', tmp_path / 'b'
    for d, wall, cov in ((a, 10.0, '0.5'), (b, 99.0, '0.5')):
        (d / 'targets').mkdir(parents=True)
        (d / 'summary.json').write_text('{"status": "ok", "mesh_coverage": %s, "wall_s": %s, "engine": "%s"}'
                                        % (cov, wall, d.name))
        for name in ('coverage.csv', 'map.bt', 'reconstruction.ply', 'overview.png', 'targets/duck.ply'):
            (d / name).write_bytes(b'same')
    assert differences(str(a), str(b)) == []
    (b / 'map.bt').write_bytes(b'other')
    (b / 'summary.json').write_text('{"status": "ok", "mesh_coverage": 0.6, "wall_s": 1.0, "engine": "b"}')
    assert differences(str(a), str(b)) == ['map.bt', 'summary.json (mesh_coverage)']
    (a / 'targets' / 'duck.ply').unlink()
    assert 'targets/duck.ply (missing)' in differences(str(a), str(b))
