#!/usr/bin/env python3
"""Benchmark: the sweep's wall time and how it scales with --jobs.

Runs the same small sweep (single_target; random_walk, frontier; 2 seeds; 60 s of sim time: 4 trials)
with --jobs 1 and with --jobs 2 into fresh directories, and prints each wall time, the speed-up over
real time (sim seconds of all trials / wall seconds) and the jobs-2 / jobs-1 ratio. With ``--full
DIR`` it prints that sweep's own record (sweep.json) instead: one line per run of the sweep command
(jobs, trials finished, wall time; a run stopped by Ctrl-C also spent wall time on the trials it
killed), then the total: trials, wall time, speed-up and the 80-trial projection. ``--compare`` runs
the jobs comparison as well.

Usage: bench/sweep.py [--duration 60] [--seeds 2] [--full DIR [--compare]]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.machine import describe  # noqa: E402


def run_sweep(out, jobs, duration, seeds):
    t0 = time.monotonic()
    proc = subprocess.run(['rosrun', 'uav_explorer', 'sweep', '--worlds', 'single_target', '--strategies',
                           'random_walk', 'frontier', '--seeds', str(seeds), '--duration', '%g' % duration,
                           '--jobs', str(jobs), '--out', out, '--no-report'],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    if proc.returncode != 0:
        sys.exit('bench/sweep: the sweep with --jobs %d failed:\n%s' % (jobs, proc.stdout[-3000:]))
    return wall


def full_record(path):
    with open(os.path.join(path, 'sweep.json')) as f:
        rec = json.load(f)
    duration = rec['settings']['duration']
    runs = rec['runs']
    trials = sum(r['trials_run'] for r in runs)
    wall = sum(r['wall_s'] for r in runs)
    per_trial = [w for r in runs for w in r['trial_wall_s']]
    jobs = sorted({r['jobs'] for r in runs})
    for i, r in enumerate(runs, 1):
        n = r['trials_run']
        print('  run %d: --jobs %d, %d trials finished in %.0f s wall (%s)%s'
              % (i, r['jobs'], n, r['wall_s'], '%.0f s wall per trial' % (r['wall_s'] / n) if n else 'none finished',
                 ', stopped by Ctrl-C' if r.get('interrupted') else ''))
    speed = trials * duration / wall if wall else float('nan')
    print('full sweep %s: %d trials of %g s run in %.0f s wall (%.2f h) over %d run(s), --jobs %s; '
          'speed-up over real time %.2fx; median trial %.0f s wall; 80 trials at this pace: %.2f h (target <= 2 h)'
          % (os.path.basename(os.path.normpath(path)), trials, duration, wall, wall / 3600.0, len(runs),
             ','.join(map(str, jobs)), speed, statistics.median(per_trial) if per_trial else float('nan'),
             80 * duration / speed / 3600.0 if speed else float('nan')))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--duration', type=float, default=60.0)
    ap.add_argument('--seeds', type=int, default=2)
    ap.add_argument('--full', help='a sweep directory whose sweep.json to report')
    ap.add_argument('--compare', action='store_true', help='with --full: run the jobs comparison too')
    a = ap.parse_args()
    print(describe())
    if a.full and not a.compare:
        full_record(a.full)
        return
    n = 2 * a.seeds
    root = tempfile.mkdtemp(prefix='uav_explorer_bench_sweep_')
    walls = {}
    for jobs in (1, 2):
        walls[jobs] = run_sweep(os.path.join(root, 'jobs%d' % jobs), jobs, a.duration, a.seeds)
        print('sweep of %d trials x %g s, --jobs %d: %.0f s wall, speed-up over real time %.2fx'
              % (n, a.duration, jobs, walls[jobs], n * a.duration / walls[jobs]))
    print('--jobs 2 vs --jobs 1: wall ratio %.2f (%.2fx faster) on %d cores'
          % (walls[2] / walls[1], walls[1] / walls[2], os.cpu_count()))
    if a.full:
        full_record(a.full)


if __name__ == '__main__':
    main()
