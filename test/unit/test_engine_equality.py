"""The in-process engine against the ROS graph: a 30 s trial of each registered strategy in one of the
paper worlds (the two taken in turn, so each world meets both kinds of strategy, fixed and random) and
of the office with view_gain, run both ways on this machine, must write the same trial directory,
byte for byte (summary.json: every field but the machine's). Any difference is a bug in the engine.
Each trial directory is also what a user opens: an ok summary without collisions, a coverage curve
that rises, a map.bt that Debian's octomap tools read, a picture that is not blank, a mesh per
target; and the same folder again is refused. Every paper world x strategy for 570 s, and the new
worlds, are bench/equality.py's, run before a change to the engine or the graph is kept."""
import concurrent.futures
import csv
import json
import os
import subprocess
import sys

import matplotlib.image
import numpy as np
import pytest
import trimesh

from uav_explorer.evaluation.trial_dir import differences
from uav_explorer.planning import strategies

pytestmark = pytest.mark.integration  # it runs trials: not in `make unit`

DURATION = 30
PAIRS = [(('single_target', 'multiple_targets')[i % 2], s) for i, s in enumerate(strategies.names())] + [('office', 'view_gain')]


def trial(out, world, strategy, engine):
    cmd = [sys.executable, '-m', 'uav_explorer.trial.command', 'engine:=' + engine, 'world:=' + world,
           'strategy:=' + strategy, 'duration:=%d' % DURATION, 'out:=' + out]
    if engine == 'ros':
        cmd.insert(3, '--port')
        cmd.insert(4, '0')
    return subprocess.run(cmd, capture_output=True, text=True, timeout=900)


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp('equality')
    jobs = [(os.path.join(root, engine, w, s), w, s, engine) for w, s in PAIRS for engine in ('ros', 'inproc')]
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        done = dict(zip(jobs, pool.map(lambda j: trial(*j), jobs)))
    return root, done


@pytest.mark.parametrize('world, strategy', PAIRS)
def test_the_engine_writes_the_graphs_trial(runs, world, strategy):
    root, done = runs
    for engine in ('ros', 'inproc'):
        proc = done[(os.path.join(root, engine, world, strategy), world, strategy, engine)]
        assert proc.returncode == 0, '%s: %s' % (engine, (proc.stdout + proc.stderr)[-2000:])
    assert differences(os.path.join(root, 'ros', world, strategy), os.path.join(root, 'inproc', world, strategy)) == []


def check_trial_dir(out, strategy):
    with open(os.path.join(out, 'summary.json')) as f:
        s = json.load(f)
    assert s['status'] == 'ok', s.get('reason')
    assert s['strategy'] == strategy and s['collisions'] == 0 and s['duration'] == DURATION
    for key in ('mesh_coverage', 'cell_coverage', 'surface_completeness', 'target_completeness', 'surface_accuracy',
                'path_length_m', 'replans', 'wall_s', 'rtf'):
        assert s[key] is not None, key
    with open(os.path.join(out, 'coverage.csv')) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) >= DURATION
    assert float(rows[-1]['mesh_coverage']) > float(rows[0]['mesh_coverage']) + 0.1
    info = subprocess.run(['convert_octree', os.path.join(out, 'map.bt'), os.path.join(out, 'map.ot')],
                          capture_output=True, text=True, timeout=120)
    assert info.returncode == 0, info.stdout + info.stderr
    assert os.path.getsize(os.path.join(out, 'map.ot')) > 10000
    img = matplotlib.image.imread(os.path.join(out, 'overview.png'))[:, :, :3]
    assert len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 50   # a map, not a blank canvas
    mesh = trimesh.load(os.path.join(out, 'reconstruction.ply'), file_type='ply')
    assert len(mesh.faces) > 10000
    assert s['reconstruction']['targets'] and all(os.path.isfile(os.path.join(out, 'targets', n + '.ply'))
                                                  for n in s['reconstruction']['targets'])
    recall = [r['target_recall_10cm'] for r in rows if float(r['t']) >= 5.0]
    assert all(v != '' and 0.0 <= float(v) <= 1.0 for v in recall), recall[:5]
    assert float(recall[-1]) == pytest.approx(s['target_recall_10cm'], abs=1e-5)


@pytest.mark.parametrize('world, strategy', PAIRS)
def test_each_trial_directory_is_complete_and_not_overwritten(runs, world, strategy):
    root, done = runs
    for engine in ('ros', 'inproc'):
        out = os.path.join(root, engine, world, strategy)
        if done[(out, world, strategy, engine)].returncode:
            pytest.skip('the trial failed (the test above says why)')
        check_trial_dir(out, strategy)
    again = trial(os.path.join(root, 'inproc', world, strategy), world, strategy, 'inproc')
    assert again.returncode == 2 and 'already holds a complete trial' in again.stderr
