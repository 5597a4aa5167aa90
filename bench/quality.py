#!/usr/bin/env python3
"""The exploration quality bar (issue: exploration end to end), run as trials and reported.

- every strategy on single_target, seeds 0-2, 570 s: mean mesh_coverage, target_completeness, collisions;
- a 20-minute frontier_random trial: collisions;
- pillars_and_boxes, a world the planners were not tuned on: collisions, coverage;
- the same world, strategy and seed twice, the second time beside a CPU-heavy process: the same metrics.

Usage: bench/quality.py OUT_DIR [--jobs 2]. Prints one line per figure; trials already complete in
OUT_DIR are not run again.
"""
import argparse
import json
import multiprocessing
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.launching import free_port  # noqa: E402
from bench.machine import describe  # noqa: E402
from uav_explorer.planning import strategies  # noqa: E402

STRATEGIES = strategies.names()
KEYS = ('mesh_coverage', 'cell_coverage', 'surface_completeness', 'target_completeness', 'surface_accuracy')


def trial(job):
    out, args, hog = job
    summary = os.path.join(out, 'summary.json')
    if os.path.isfile(summary) and json.load(open(summary)).get('status') == 'ok':
        return out
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    burner = subprocess.Popen([sys.executable, '-c', 'while True: pass']) if hog else None
    try:
        subprocess.run(['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch', 'out:=' + out,
                        'overwrite:=true'] + ['%s:=%s' % kv for kv in args.items()], env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    finally:
        if burner:
            burner.kill()
    return out


def at_times(out, times=(60, 120, 300, 570)):
    """mesh_coverage and target_completeness of a trial's coverage.csv at the given sim times [s]."""
    import csv
    with open(os.path.join(out, 'coverage.csv')) as f:
        rows = [r for r in csv.DictReader(f)]
    out_rows = []
    for t in times:
        r = min(rows, key=lambda row: abs(float(row['t']) - t))
        tc = r['target_completeness']
        out_rows.append((float(r['mesh_coverage']), float(tc) if tc not in ('', 'None') else 0.0))
    return out_rows


def load(out):
    with open(os.path.join(out, 'summary.json')) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('out')
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    jobs = []
    for strategy in STRATEGIES:
        for seed in (0, 1, 2):
            jobs.append((os.path.join(a.out, 'single_target', strategy, str(seed)),
                         dict(world='single_target', strategy=strategy, seed=seed, duration=570), False))
    long_run = os.path.join(a.out, 'long', 'frontier_random_1200s')
    unseen = os.path.join(a.out, 'pillars_and_boxes', 'frontier_random', '0')
    loaded = os.path.join(a.out, 'loaded', 'frontier_random', '1')
    jobs += [(long_run, dict(world='single_target', strategy='frontier_random', seed=0, duration=1200), False),
             (unseen, dict(world='pillars_and_boxes', strategy='frontier_random', seed=0, duration=570), False),
             (loaded, dict(world='single_target', strategy='frontier_random', seed=1, duration=570), True)]
    with multiprocessing.Pool(a.jobs) as pool:
        for _ in pool.imap_unordered(trial, jobs):
            pass
    print(describe())
    for strategy in STRATEGIES:
        runs = [load(os.path.join(a.out, 'single_target', strategy, str(s))) for s in (0, 1, 2)]
        print('single_target %-15s seeds 0-2, 570 s: mesh_coverage mean %.3f (%s), target_completeness mean %.3f '
              '(%s), collisions %s, rtf mean %.2f' % (
                  strategy, statistics.mean(r['mesh_coverage'] for r in runs),
                  ' '.join('%.3f' % r['mesh_coverage'] for r in runs),
                  statistics.mean(r['target_completeness'] for r in runs),
                  ' '.join('%.3f' % r['target_completeness'] for r in runs),
                  [r['collisions'] for r in runs], statistics.mean(r['rtf'] for r in runs)))
    print('mean over seeds 0-2 at t = 60 / 120 / 300 / 570 s (mesh_coverage | target_completeness):')
    for strategy in STRATEGIES:
        curves = [at_times(os.path.join(a.out, 'single_target', strategy, str(s))) for s in (0, 1, 2)]
        mesh = [statistics.mean(c[i][0] for c in curves) for i in range(4)]
        targ = [statistics.mean(c[i][1] for c in curves) for i in range(4)]
        print('  %-15s %s | %s' % (strategy, ' '.join('%.3f' % m for m in mesh), ' '.join('%.3f' % t for t in targ)))
    r = load(long_run)
    print('20-minute trial (single_target, frontier_random, seed 0, 1200 s): status %s, collisions %d, '
          'mesh_coverage %.3f, path %.0f m' % (r['status'], r['collisions'], r['mesh_coverage'], r['path_length_m']))
    r = load(unseen)
    print('unseen world pillars_and_boxes (frontier_random, seed 0, 570 s): status %s, collisions %d, '
          'mesh_coverage %.3f, target_completeness %.3f' % (r['status'], r['collisions'], r['mesh_coverage'],
                                                             r['target_completeness']))
    a1 = load(os.path.join(a.out, 'single_target', 'frontier_random', '1'))
    a2 = load(loaded)
    diff = max(abs(a1[k] - a2[k]) for k in KEYS)
    print('same trial twice (single_target, frontier_random, seed 1), the second beside a CPU hog: largest '
          'metric difference %.4f percentage points (rtf %.2f vs %.2f)' % (100 * diff, a1['rtf'], a2['rtf']))


if __name__ == '__main__':
    main()
