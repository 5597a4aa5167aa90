#!/usr/bin/env python3
"""Do today's nodes give the same trials as before? Two checks a reviewer can run.

    python bench/same_results.py [--seeds 1] [--jobs 2]            # against docs/reproduction
    python bench/same_results.py --short 30 [--write]               # against bench/fingerprints.json
    python bench/same_results.py --existing DIR                     # a sweep already run, against the records

Against the records (default): runs seeds 0 .. N-1 of every world x strategy of the records'
sweep (570 s each) and compares each trial with its record in ``docs/reproduction``: its
``coverage.csv`` thinned the way ``keep_records`` thins it must equal the record's byte for byte,
and every metric of ``summary.json`` (all fields but the machine's: wall_s, rtf, versions,
world_file) must be equal. Columns and metrics a record does not have (they came later, as the
reconstruction scores did) are left out of the comparison and named once.

Short fingerprints (``--short S``): runs seed 0 of every world x strategy for S s and compares the
SHA-256 of each trial's full ``coverage.csv`` and ``map.bt`` and its summary metrics with the
fingerprints committed in ``bench/fingerprints.json`` (``--write`` records them from the nodes of
this checkout instead: done once, before a change that must not alter results).

Prints one line per trial and a last line ``same results: K of N trials identical``; exits 1 if any
differs.
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from bench.machine import describe  # noqa: E402

from uav_explorer.study import records  # noqa: E402

from uav_explorer.evaluation import trial_dir
from uav_explorer.evaluation.trial_dir import read_object  # noqa: E402

#: summary fields that describe the machine or the checkout, not the trial's result
MACHINE = ('wall_s', 'rtf', 'versions', 'world_file', 'reason', 'engine', 'components_cpu_s', 'planning_time_ms')
FINGERPRINTS = os.path.join(HERE, 'fingerprints.json')
#: coverage.csv's columns when fingerprints.json was recorded without a list of its own
FINGERPRINT_COLUMNS = trial_dir.COLUMNS[:10]


def metrics(summary):
    return {k: v for k, v in summary.items() if k not in MACHINE}


def sha256(path):
    h = hashlib.sha256()
    with open(path, 'rb') as f:
        for block in iter(lambda: f.read(1 << 20), b''):
            h.update(block)
    return h.hexdigest()


def run_sweep(out, worlds, strategies, seeds, duration, jobs, engine='inproc'):
    cmd = [sys.executable, '-m', 'uav_explorer.study.sweep', '--worlds'] + worlds + ['--strategies'] + strategies + [
        '--seeds', str(seeds), '--duration', '%g' % duration, '--jobs', str(jobs), '--out', out, '--no-report',
        '--engine', engine]
    print('running: sweep of %d trials of %g s (%d at a time, %s) into %s'
          % (len(worlds) * len(strategies) * seeds, duration, jobs,
             'the ROS graph' if engine == 'ros' else 'the in-process engine', out), flush=True)
    subprocess.run(cmd, stdout=subprocess.DEVNULL, check=False)


def first_difference(a, b):
    la, lb = a.splitlines(), b.splitlines()
    for i, (x, y) in enumerate(zip(la, lb)):
        if x != y:
            return 'line %d: %r vs %r' % (i + 1, x, y)
    return '%d vs %d lines' % (len(la), len(lb))


def cpu_note(old, new):
    """What the two summaries say of the CPU kinds they were made on (``versions.cpu``): a trial is
    byte-identical to its record only on one kind."""
    kinds = [(s.get('versions') or {}).get('cpu') for s in (old, new)]
    if None in kinds:
        return '[the %s does not say its CPU kind]' % ('record' if kinds[0] is None else 'trial')
    if kinds[0] != kinds[1]:
        return '[another CPU kind: the record %s, this trial %s]' % tuple(kinds)
    return '[the same CPU kind: %s]' % kinds[0]


def against_records(a, out):
    sweep = read_object(os.path.join(a.records, 'sweep.json'))
    duration = float(sweep['settings']['duration'])
    worlds = sorted(d for d in os.listdir(a.records) if os.path.isdir(os.path.join(a.records, d)))
    strategies = sorted({s for w in worlds for s in os.listdir(os.path.join(a.records, w))})
    if a.existing:
        out = a.existing
    else:
        run_sweep(out, worlds, strategies, a.seeds, duration, a.jobs, a.engine)
    same = total = 0
    added = set()
    for seed in range(a.seeds):
        for w in worlds:
            for s in strategies:
                rec = os.path.join(a.records, w, s, str(seed))
                new = os.path.join(out, w, s, str(seed))
                if a.existing and not os.path.exists(os.path.join(new, 'summary.json')):
                    continue  # not run yet
                total += 1
                try:
                    ns = read_object(os.path.join(new, 'summary.json'))
                    with open(os.path.join(new, 'coverage.csv')) as f:
                        thinned = records.thin(f.read(), records.STEP)
                except (OSError, ValueError) as e:
                    print('  %s/%s/%d: no result (%s)' % (w, s, seed, e))
                    continue
                with open(os.path.join(rec, 'coverage.csv')) as f:
                    old_csv = f.read()
                record = read_object(os.path.join(rec, 'summary.json'))
                old = metrics(record)
                diffs = []
                columns = old_csv.split('\n', 1)[0].split(',')
                added |= set(thinned.split('\n', 1)[0].split(',')) - set(columns)
                try:
                    thinned = records.project(thinned, columns)
                except ValueError as e:
                    diffs.append(str(e))
                if thinned != old_csv:
                    diffs.append('coverage.csv ' + first_difference(old_csv, thinned))
                new = metrics(ns)
                added |= set(new) - set(old)
                diffs += ['%s %r vs %r' % (k, v, new.get(k)) for k, v in sorted(old.items()) if new.get(k) != v]
                same += not diffs
                if diffs:
                    diffs[-1] += ' ' + cpu_note(record, ns)
                print('  %s/%s/%d: %s (RTF %.2f)' % (w, s, seed, 'identical' if not diffs else
                                                     'DIFFERS: ' + '; '.join(diffs), ns.get('rtf', 0)), flush=True)
    if added:
        print('  (not in the records, so not compared: %s)' % ', '.join(sorted(added)))
    return same, total


def fingerprint(folder, columns):
    with open(os.path.join(folder, 'coverage.csv')) as f:
        projected = records.project(f.read(), columns)
    return {'coverage.csv': hashlib.sha256(projected.encode()).hexdigest(),
            'map.bt': sha256(os.path.join(folder, 'map.bt')),
            'summary': metrics(read_object(os.path.join(folder, 'summary.json')))}


def against_fingerprints(a, out):
    worlds = ['single_target', 'multiple_targets']
    strategies = ['predefined', 'random_walk', 'frontier', 'frontier_random']
    run_sweep(out, worlds, strategies, 1, a.short, a.jobs, a.engine)
    ref = None
    if not a.write:
        with open(FINGERPRINTS) as f:
            ref = json.load(f)
    columns = list(trial_dir.COLUMNS) if a.write else ref.get('coverage_columns', list(FINGERPRINT_COLUMNS))
    got = {}
    for w in worlds:
        for s in strategies:
            try:
                got['%s/%s/0' % (w, s)] = fingerprint(os.path.join(out, w, s, '0'), columns)
            except (OSError, ValueError) as e:
                print('  %s/%s/0: no result (%s)' % (w, s, e))
    if a.write:
        commit = subprocess.run(['git', '-C', HERE, 'rev-parse', '--short', 'HEAD'], capture_output=True,
                                text=True).stdout.strip()
        with open(FINGERPRINTS, 'w') as f:
            json.dump({'duration': a.short, 'recorded_at_commit': commit, 'coverage_columns': columns, 'trials': got},
                      f, indent=1, sort_keys=True)
            f.write('\n')
        print('wrote %d fingerprints of %g s trials (commit %s) to %s' % (len(got), a.short, commit, FINGERPRINTS))
        return len(got), len(worlds) * len(strategies)
    if float(ref['duration']) != a.short:
        sys.exit('bench/fingerprints.json holds %g s trials, not %g s' % (ref['duration'], a.short))
    same = 0
    for name, want in sorted(ref['trials'].items()):
        have = got.get(name)
        if have is None:
            print('  %s: no result' % name)
            continue
        diffs = [k for k in ('coverage.csv', 'map.bt') if have[k] != want[k]]
        diffs += ['%s %r vs %r' % (k, v, have['summary'].get(k)) for k, v in sorted(want['summary'].items())
                  if have['summary'].get(k) != v]
        same += not diffs
        print('  %s: %s' % (name, 'identical (coverage.csv, map.bt, summary)' if not diffs
                            else 'DIFFERS: ' + ', '.join(diffs)), flush=True)
    return same, len(ref['trials'])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--records', default=os.path.join(os.path.dirname(HERE), 'docs', 'reproduction'))
    ap.add_argument('--seeds', type=int, default=1, help='N: seeds 0 .. N-1 of every world x strategy')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--engine', choices=('inproc', 'ros'), default='inproc',
                    help='which runs the trials: the in-process engine (the sweep\'s default) or the ROS graph')
    ap.add_argument('--short', type=float, default=None, help='[s]: compare short trials with fingerprints.json')
    ap.add_argument('--write', action='store_true', help='with --short: record the fingerprints instead')
    ap.add_argument('--out', default=None, help='keep the trials here (default: a temporary folder)')
    ap.add_argument('--existing', default=None, help='compare the finished trials of this sweep directory '
                    '(seeds 0 .. --seeds - 1) instead of running any')
    a = ap.parse_args(argv)
    print(describe())
    out = a.out or tempfile.mkdtemp(prefix='uav_explorer_same_')
    same, total = against_fingerprints(a, out) if a.short else against_records(a, out)
    if a.write:
        return 0
    what = 'fingerprints of %g s trials' % a.short if a.short else 'records in %s' % os.path.relpath(a.records)
    print('same results: %d of %d trials identical to the %s' % (same, total, what))
    return 0 if same == total else 1


if __name__ == '__main__':
    sys.exit(main())
