"""Benchmark: experiment_monitor's periodic work on a map, per world, against a baseline commit.

The monitor scores every map it gets (1 Hz: the coverage scores of docs/design.md, "Metrics",
``Scorer.score``) and,
every 5 s of sim time, each target's reconstruction (``reconstruction.score_targets``: mesh, sample,
recall and F at 5 and 10 cm for coverage.csv). The maps here are the world fully seen (every voxel at
0.05 m holding a sample of a true surface: about a map at the end of a trial) with a different 1 %
of its voxels left out each second, as scans clear and fill voxels. Each figure is timed on this
checkout and on the baseline's scoring.py and reconstruction.py (read with ``git show``, run in the
same process on the same maps: a ratio in one run), and the bench checks that both give the same
coverage scores and target recall and F, to the bit.

    python bench/monitor_scores.py [--baseline 1ad7d34] [--repeat 7] [--worlds single_target office ...]

Prints the machine, then per world the median CPU time of one call over --repeat calls, and what
that is over a 570 s trial (570 map scores, 114 target scores).
"""
import argparse
import importlib.util
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..'))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))
from bench.machine import describe  # noqa: E402
from uav_explorer.evaluation import reconstruction as R  # noqa: E402
from uav_explorer.evaluation import scoring  # noqa: E402
from uav_explorer.core import world as W

RES = 0.05
TRIAL_S = 570
RECON_EVERY_S = 5
#: the commit before the monitor's cut (chamfer every 5 s, a full sparse product every map)
BASELINE = '1ad7d34'


def old_module(commit, rel, name, tmp):
    """The module at `rel` as it was at `commit`, imported under `name`."""
    src = subprocess.run(['git', 'show', '%s:%s' % (commit, rel)], cwd=os.path.join(HERE, '..'), check=True,
                         capture_output=True, text=True).stdout
    path = os.path.join(tmp, name + '.py')
    with open(path, 'w') as f:
        f.write(src)
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def seen_maps(truth, count, seed=0):
    """`count` maps: (N, 3) voxel centres [m] of the seen world, each without a different 1 %."""
    full = (np.unique(np.floor(truth.points / RES).astype(np.int64), axis=0) + 0.5) * RES
    rng = np.random.default_rng(seed)
    return [full[rng.random(len(full)) >= 0.01] for _ in range(count)]


def cpu_ms(fn, maps):
    """Median CPU [ms] of fn(map) over the maps, called in turn."""
    times = []
    for m in maps:
        t = time.process_time()
        fn(m)
        times.append(time.process_time() - t)
    return 1000 * float(np.median(times))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--baseline', default=BASELINE, help='the commit to compare with (default %(default)s)')
    ap.add_argument('--repeat', type=int, default=7, help='maps per figure (default %(default)s)')
    ap.add_argument('--worlds', nargs='+', default=['single_target', 'multiple_targets', 'office', 'warehouse',
                                                    'pillar_hall'])
    a = ap.parse_args()
    print(describe())
    print('baseline %s; each figure the median over %d maps' % (a.baseline, a.repeat))
    recon_calls = TRIAL_S // RECON_EVERY_S
    with tempfile.TemporaryDirectory() as tmp:
        old_s = old_module(a.baseline, 'src/uav_explorer/scoring.py', 'baseline_scoring', tmp)
        old_r = old_module(a.baseline, 'src/uav_explorer/reconstruction.py', 'baseline_reconstruction', tmp)
    for name in a.worlds:
        world = W.load_world(name)
        new_sc, old_sc = scoring.Scorer(world, density=400.0, tol=0.10), old_s.Scorer(world, density=400.0, tol=0.10)
        new_t, old_t = R.Truth(world, density=R.DENSITY), old_r.Truth(world, density=R.DENSITY)
        maps = seen_maps(new_t, a.repeat)
        same = all(new_sc.score(m) == old_sc.score(m) for m in maps)
        for m in maps[:2]:
            old = old_r.score_targets(m, RES, old_t)
            new = R.score_targets(m, RES, new_t, chamfer=False)
            same = same and all({k: v for k, v in old[t].items() if k != 'chamfer_m'} == new[t] for t in old)
        figures = []
        for label, calls, fn_old, fn_new in (
                ('map score', TRIAL_S, old_sc.score, new_sc.score),
                ('target scores', recon_calls, lambda m: old_r.score_targets(m, RES, old_t),
                 lambda m: R.score_targets(m, RES, new_t, chamfer=False))):
            before, now = cpu_ms(fn_old, maps), cpu_ms(fn_new, maps)
            figures.append('%s %.1f -> %.1f ms (%.1f -> %.1f CPU-s a trial, %.2fx)'
                           % (label, before, now, before * calls / 1000, now * calls / 1000, before / max(now, 1e-9)))
        print('%-16s %6d voxels, %d targets: %s; %s' % (name, len(maps[0]), len(new_t.targets), '; '.join(figures),
                                                       'the same scores to the bit' if same else 'SCORES DIFFER'))


if __name__ == '__main__':
    main()
