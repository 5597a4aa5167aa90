#!/usr/bin/env python3
"""Benchmark: how long each strategy takes to decide, in real trials of the new worlds.

Each trial's summary.json holds the planning time of its decisions (``planning_time_ms``: how many,
their median and p95, from the CPU time of the planner's thread per decision, the A* service calls
included). This runs one trial per world x strategy through the in-process engine (seed 0,
--duration s, cluttered-world settings as the world says) and prints, per strategy and world, the
decisions and their median and p95, against the target (median <= --target ms).

    python bench/decisions.py --out DIR [--duration 120] [--worlds ...] [--strategies ...] [--jobs 2]
    python bench/decisions.py --existing DIR [DIR ...]    # the trials of sweeps already run

A trial already complete in DIR is not run again. With --existing, every summary.json under the given
folders counts; a cell's figures are table.md's (uav_explorer.study.report.stats.planning_cell: the
median over its trials of their decision counts and of their medians, and the largest p95).
"""
import argparse
import concurrent.futures
import os
import subprocess
import sys


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from bench.machine import describe  # noqa: E402

from uav_explorer.evaluation import trial_dir  # noqa: E402
from uav_explorer.planning import strategies as registry  # noqa: E402 (the built-ins registered)
from uav_explorer.study.report.stats import planning_cell  # noqa: E402
from uav_explorer.study.report.trials import planning_timings  # noqa: E402

NEW_WORLDS = ('office', 'warehouse', 'pillar_hall')


def run_trial(out, world, strategy, duration):
    if not trial_dir.is_complete(out):
        cmd = [sys.executable, '-m', 'uav_explorer.trial.command', 'engine:=inproc', 'world:=' + world,
               'strategy:=' + strategy, 'seed:=0', 'duration:=%g' % duration, 'out:=' + out, 'overwrite:=true']
        os.makedirs(os.path.dirname(out.rstrip('/')), exist_ok=True)
        with open(out.rstrip('/') + '.log', 'w') as log:
            subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    return trial_dir.read_summary(out)


def summaries(folders):
    for top in folders:
        for root, _dirs, files in os.walk(top):
            if 'summary.json' in files:
                s = trial_dir.read_summary(root)
                if s and s.get('status') == 'ok':
                    yield s


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--out', help='where the trials are kept')
    ap.add_argument('--existing', nargs='+', metavar='DIR', help='read the trials under these folders instead')
    ap.add_argument('--duration', type=float, default=120.0)
    ap.add_argument('--worlds', nargs='+', default=list(NEW_WORLDS))
    ap.add_argument('--strategies', nargs='+', default=None, help='default: every registered strategy')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--engine', choices=('inproc', 'ros'), default=None,
                    help='with --existing: only the trials this engine ran (summary.json "engine")')
    ap.add_argument('--target', type=float, default=100.0, help='[ms] the median a strategy must stay under')
    a = ap.parse_args(argv)
    if not a.out and not a.existing:
        ap.error('give --out DIR (run the trials) or --existing DIR ...')
    strategies = a.strategies or list(registry.names())
    print(describe())
    if a.existing:
        found = list(summaries(a.existing))
        print('decisions: the ok trials under %s' % ', '.join(a.existing))
    else:
        print('decisions: one %g s trial per world x strategy (seed 0, in-process), %d at a time, into %s'
              % (a.duration, a.jobs, a.out), flush=True)
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
            jobs = [pool.submit(run_trial, os.path.join(a.out, w, s), w, s, a.duration)
                    for w in a.worlds for s in strategies]
            found = [j.result() for j in jobs]
        found = [s for s in found if s and s.get('status') == 'ok']
    cells = {}
    for s in found:
        if a.engine and s.get('engine', 'ros') != a.engine:
            continue
        if s.get('world') in a.worlds and s.get('strategy') in strategies:
            cells.setdefault((s['strategy'], s['world']), []).append(s)
    print('| strategy | world | trials | decisions (median) | median ms | largest p95 ms | median <= %g ms |'
          % a.target)
    print('|---|---|---|---|---|---|---|')
    worst = {}
    for strategy in strategies:
        for world in a.worlds:
            cell = planning_cell(planning_timings(cells.get((strategy, world), [])))
            if not cell:
                print('| %s | %s | 0 | | | | no trial |' % (strategy, world))
                worst[strategy] = float('inf')
                continue
            worst[strategy] = max(worst.get(strategy, 0.0), cell['median'])
            print('| %s | %s | %d | %.0f | %.1f | %.1f | %s |' % (
                strategy, world, cell['trials'], cell['decisions'], cell['median'], cell['p95'],
                'yes' if cell['median'] <= a.target else 'NO'))
    held = [s for s in strategies if worst.get(s, float('inf')) <= a.target]
    print('decisions: %d of %d strategies decide in a median <= %g ms in every world (%s)'
          % (len(held), len(strategies), a.target, ', '.join('%s %.1f ms' % (s, worst[s]) for s in strategies)))
    return 0 if len(held) == len(strategies) else 1


if __name__ == '__main__':
    sys.exit(main())
