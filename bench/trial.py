#!/usr/bin/env python3
"""Benchmark: one whole trial (the demo's: single_target, frontier_random, seed 0, 570 s of sim time)
through experiment.launch: CPU-seconds over all its processes (target <= 200, stretch 150), real-time
factor (target >= 5x, stretch 8x on 2 cores), wall time and the peak resident memory of all its
processes -- beside the same figures of a baseline checkout measured in the same run.

    python bench/trial.py [DURATION] [--baseline DIR]

DIR is another checkout, set up (`git worktree add DIR COMMIT && make -C DIR setup`), e.g. the commit
before a speed change: both trials run one after the other on this machine, and the last line gives
the ratios and whether both wrote the same coverage.csv and map.bt (lock-step: they must, if the
change did not alter results).
"""
import argparse
import hashlib
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.launching import checkout_env  # noqa: E402
from bench.machine import describe  # noqa: E402
from bench.profile_trial import profile  # noqa: E402

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def commit(top):
    return subprocess.run(['git', '-C', top, 'rev-parse', '--short', 'HEAD'], capture_output=True,
                          text=True).stdout.strip() or '?'


def digest(folder, name):
    try:
        with open(os.path.join(folder, name), 'rb') as f:
            return hashlib.sha256(f.read()).hexdigest()
    except OSError:
        return None


def line(label, r, duration):
    s = r['summary']
    return ('%s: %g s trial: %.0f CPU-s over all processes (user %.0f + sys %.0f), real-time factor %.2fx, '
            '%.0f s wall with start-up and shut-down, peak resident memory of all processes %.0f MiB; '
            'status %s, mesh_coverage %s, target_completeness %s'
            % (label, duration, r['total_cpu'], r['user'], r['sys'], s.get('rtf', float('nan')), r['wall'],
               r['peak_rss'] / 2 ** 20, s.get('status'), s.get('mesh_coverage'), s.get('target_completeness')))


def split(r):
    return '  CPU-s by process: ' + ', '.join('%s %.1f' % (n, c) for n, c in r['split'].most_common())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('duration', nargs='?', type=float, default=570.0)
    ap.add_argument('--baseline', help='a set-up checkout to measure in the same run')
    a = ap.parse_args(argv)
    print(describe())
    print('load average before: %.2f %.2f %.2f' % os.getloadavg())
    args = (a.duration, 'single_target', 'frontier_random', 0, [], 0)
    base = None
    if a.baseline:
        base = profile(*args, launch_env=checkout_env(a.baseline))
        print(line('baseline %s' % commit(a.baseline), base, a.duration))
        print(split(base), flush=True)
    new = profile(*args, launch_env=checkout_env(TOP))
    print(line('this checkout %s' % commit(TOP), new, a.duration))
    print(split(new))
    c, rtf = new['total_cpu'], new['summary'].get('rtf', float('nan'))
    verdict = 'CPU %.0f s (target <= 200, stretch 150), RTF %.2fx (target >= 5x, stretch 8x)' % (c, rtf)
    if base:
        same = all(digest(new['out'], f) == digest(base['out'], f) is not None for f in ('coverage.csv', 'map.bt'))
        verdict += ('; vs baseline: CPU %.2fx, RTF %.2fx, peak memory %+.0f %% (limit +20 %%); coverage.csv and '
                    'map.bt %s' % (c / base['total_cpu'], rtf / base['summary'].get('rtf', float('nan')),
                                   100.0 * (new['peak_rss'] / base['peak_rss'] - 1),
                                   'byte-identical' if same else 'DIFFER'))
    print('whole trial: ' + verdict)


if __name__ == '__main__':
    main()
