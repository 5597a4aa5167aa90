#!/usr/bin/env python3
"""Benchmark: the in-process engine against the ROS graph, trial by trial — the equality table.

    python bench/equality.py --out DIR [--jobs 2] [--paper-duration 570] [--new-duration 120]
                             [--strategies S ...] [--worlds W ...]

Every paper world x registered strategy at seed 0 for --paper-duration s, and every new world (with
its cluttered-world settings, as `brake:=auto` gives them) x registered strategy for --new-duration s:
each trial through experiment.launch (the trial command, engine:=ros) and through the engine
(engine:=inproc), then the two trial directories compared file by file (summary.json field by field
but for the machine's: uav_explorer.evaluation.trial_dir.differences). It prints one table row per
pair and a last line ``equality: K of N pairs byte-identical``; exits 1 if any pair differs.

Both trials of a pair are kept in DIR/<world>/<strategy>/{graph,engine}; a pair already complete is
not run again, so a run that was stopped goes on where it stopped. --jobs J runs J trials at once
(lock-step makes each trial's files independent of the load).
"""
import argparse
import concurrent.futures
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from bench.machine import describe  # noqa: E402

from uav_explorer.core.world import load_world  # noqa: E402
from uav_explorer.evaluation import trial_dir  # noqa: E402
from uav_explorer.planning import strategies as registry  # noqa: E402 (the built-ins registered)

PAPER_WORLDS = ('single_target', 'multiple_targets')
NEW_WORLDS = ('office', 'warehouse', 'pillar_hall')


def trial(out, world, strategy, duration, engine):
    """Runs one trial unless it is complete; returns (seconds of wall time or None, exit code)."""
    if trial_dir.is_complete(out):
        return None, 0
    cmd = [sys.executable, '-m', 'uav_explorer.trial.command', 'world:=' + world, 'strategy:=' + strategy,
           'seed:=0', 'duration:=%g' % duration, 'out:=' + out, 'overwrite:=true', 'engine:=' + engine]
    t0 = time.monotonic()
    with open(out.rstrip('/') + '.log', 'w') as log:
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL).returncode
    return time.monotonic() - t0, rc


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--out', required=True, help='where both trials of every pair are kept')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--paper-duration', type=float, default=570.0)
    ap.add_argument('--new-duration', type=float, default=120.0)
    ap.add_argument('--strategies', nargs='+', default=None, help='default: every registered strategy')
    ap.add_argument('--worlds', nargs='+', default=None,
                    help='default: the paper rooms and the new worlds (%s)' % ', '.join(NEW_WORLDS))
    a = ap.parse_args(argv)
    strategies = a.strategies or registry.names()
    worlds = a.worlds or list(PAPER_WORLDS + NEW_WORLDS)
    plan = []
    for w in worlds:
        duration = a.paper_duration if w in PAPER_WORLDS else a.new_duration
        for s in strategies:
            plan.append((w, s, duration))
    print(describe())
    print('equality: %d pairs (%s), graph (engine:=ros) and engine (engine:=inproc), %d at a time, into %s'
          % (len(plan), ', '.join('%s %g s' % (w, d) for w, d in dict((w, d) for w, _, d in plan).items()),
             a.jobs, a.out), flush=True)
    runs = []
    for w, s, d in plan:
        folder = os.path.join(a.out, w, s)
        os.makedirs(folder, exist_ok=True)
        for engine, name in (('ros', 'graph'), ('inproc', 'engine')):
            runs.append((w, s, d, engine, os.path.join(folder, name)))
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futures = {pool.submit(trial, out, w, s, d, engine): (w, s, engine) for w, s, d, engine, out in runs}
        for f in concurrent.futures.as_completed(futures):
            results[futures[f]] = f.result()
    print('| world | strategy | sim s | cluttered | graph wall s | engine wall s | files |')
    print('|---|---|---|---|---|---|---|')
    same = 0
    for w, s, d in plan:
        folder = os.path.join(a.out, w, s)
        g, e = os.path.join(folder, 'graph'), os.path.join(folder, 'engine')
        bad = [n for n, o in (('graph', g), ('engine', e)) if not trial_dir.is_complete(o)]
        diff = ['%s trial not ok (%s.log)' % (n, os.path.join(folder, n)) for n in bad] or trial_dir.differences(g, e)
        same += not diff
        wall = ['%.0f' % results[(w, s, eng)][0] if results[(w, s, eng)][0] is not None else 'kept'
                for eng in ('ros', 'inproc')]
        print('| %s | %s | %g | %s | %s | %s | %s |' % (w, s, d, 'yes' if load_world(w).cluttered else 'no', wall[0],
                                                    wall[1], 'byte-identical' if not diff else 'DIFFER: ' + '; '.join(diff)))
    print('equality: %d of %d pairs byte-identical' % (same, len(plan)))
    return 0 if same == len(plan) else 1


if __name__ == '__main__':
    sys.exit(main())
