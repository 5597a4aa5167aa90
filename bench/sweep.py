#!/usr/bin/env python3
"""Benchmark: the sweep's wall time on Dask, and what the engine costs.

Runs the same 8-trial sweep (single_target; random_walk, frontier; 4 seeds; 30 s of sim time) three
ways into fresh directories and prints each wall time:

- ``pool``: the sweep before Dask (its own pool of subprocesses), from a checkout given with
  ``--baseline DIR`` (set up with ``make setup``; a ``git worktree`` of the commit before the change);
- ``embedded``: today's default, an embedded local Dask cluster, ``--jobs 2``;
- ``cluster``: a ``dask scheduler`` and two ``dask worker --resources trial=1`` on this machine.

Each kind runs ``--repeat`` times (3), interleaved, and the medians are compared: on this shared
machine one sweep's wall time moves by several seconds from run to run. For each it prints the ratio
to the pool and the engine's overhead per trial (the extra wall time of the sweep over the pool's,
divided by the rounds of 2 trials, against the pool's median trial wall; the target is < 5 %), and
the CPU the scheduler and workers take themselves. With ``--full DIR`` it prints that sweep's own
record (sweep.json) instead: one line per run of the sweep command (jobs, trials finished, wall
time), then the total: trials, wall time, speed-up and the 80-trial projection.

Usage: bench/sweep.py [--duration 30] [--seeds 4] [--repeat 3] [--baseline DIR] | --full DIR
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


def run_sweep(out, duration, seeds, extra=(), env_sh=None):
    """Wall time of one sweep, and the median wall of its trials (from its sweep.json)."""
    cmd = ['rosrun', 'uav_explorer', 'sweep', '--worlds', 'single_target', '--strategies', 'random_walk',
           'frontier', '--seeds', str(seeds), '--duration', '%g' % duration, '--out', out, '--no-report'] + list(extra)
    env = dict(os.environ)
    if env_sh:  # another checkout: its own environment, without this checkout's venv on PATH (so
        # the other one's env.sh puts its own there)
        cmd = ['bash', '-c', 'source %s && exec "$@"' % env_sh, 'sweep'] + cmd
        venv = os.environ.get('VIRTUAL_ENV', '')
        env['PATH'] = ':'.join(p for p in env['PATH'].split(':') if not (venv and p.startswith(venv)))
    t0 = time.monotonic()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL,
                          env=env)
    wall = time.monotonic() - t0
    if proc.returncode != 0:
        sys.exit('bench/sweep: the sweep %s failed:\n%s' % (' '.join(extra), proc.stdout[-3000:]))
    with open(os.path.join(out, 'sweep.json')) as f:
        trials = [w for r in json.load(f)['runs'] for w in r['trial_wall_s']]
    return wall, statistics.median(trials)


class LocalDask:
    """A dask scheduler and two workers (trial=1 each) on 127.0.0.1, in folders of their own; as the
    recipe of docs/sweeps.md starts them (from the venv, so with config/dask.yaml)."""

    def __init__(self, root):
        dask = os.path.join(os.path.dirname(sys.executable), 'dask')
        self.file = os.path.join(root, 'scheduler.json')
        self.procs = []
        for i, args in enumerate([['scheduler', '--host', '127.0.0.1', '--port', '0', '--no-dashboard',
                                   '--scheduler-file', self.file]] +
                                 [['worker', '--scheduler-file', self.file, '--nthreads', '1', '--resources',
                                   'trial=1', '--no-dashboard', '--host', '127.0.0.1']] * 2):
            folder = os.path.join(root, 'proc%d' % i)
            os.makedirs(folder)
            self.procs.append(subprocess.Popen([dask] + args, cwd=folder, stdout=subprocess.DEVNULL,
                                               stderr=subprocess.DEVNULL, start_new_session=True,
                                               env=dict(os.environ, TMPDIR=folder)))
            while i == 0 and not os.path.exists(self.file):
                time.sleep(0.2)

    def own_cpu(self):
        """[CPU-s] the scheduler's and workers' own (their trials not included: those are children)."""
        tick = os.sysconf('SC_CLK_TCK')
        total = 0.0
        for p in self.procs:
            with open('/proc/%d/stat' % p.pid) as f:
                fields = f.read().rsplit(')', 1)[1].split()
            total += (int(fields[11]) + int(fields[12])) / tick  # utime, stime
        return total

    def close(self):
        for p in self.procs:
            p.terminate()
        for p in self.procs:
            p.wait(30)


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
          'speed-up over real time %.2fx; median trial %.0f s wall; 80 trials at this pace: %.2f h (target <= 3 h, goal 2 h)'
          % (os.path.basename(os.path.normpath(path)), trials, duration, wall, wall / 3600.0, len(runs),
             ','.join(map(str, jobs)), speed, statistics.median(per_trial) if per_trial else float('nan'),
             80 * duration / speed / 3600.0 if speed else float('nan')))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--duration', type=float, default=30.0)
    ap.add_argument('--seeds', type=int, default=4)
    ap.add_argument('--baseline', help='a set-up checkout of the sweep before Dask (its pool), to compare with')
    ap.add_argument('--full', help='a sweep directory whose sweep.json to report')
    ap.add_argument('--repeat', type=int, default=3, help='sweeps of each kind (interleaved); medians are compared')
    a = ap.parse_args()
    print(describe())
    if a.full:
        full_record(a.full)
        return
    n = 2 * a.seeds
    root = tempfile.mkdtemp(prefix='uav_explorer_bench_sweep_')
    modes = (['pool'] if a.baseline else []) + ['embedded', 'cluster']
    runs = {m: [] for m in modes}
    cluster_cpu = []
    for r in range(a.repeat):   # the modes interleaved, so a busy spell of the machine hits all of them
        for m in modes:
            out = os.path.join(root, '%s%d' % (m, r))
            if m == 'pool':
                runs[m].append(run_sweep(out, a.duration, a.seeds, ['--jobs', '2'],
                                         env_sh=os.path.join(os.path.abspath(a.baseline), 'env.sh')))
            elif m == 'embedded':
                runs[m].append(run_sweep(out, a.duration, a.seeds, ['--jobs', '2']))
            else:
                cluster = LocalDask(os.path.join(root, 'cluster%d' % r))
                try:
                    runs[m].append(run_sweep(out, a.duration, a.seeds, ['--scheduler-file', cluster.file]))
                    cluster_cpu.append(cluster.own_cpu())
                finally:
                    cluster.close()
    results = {m: (statistics.median(w for w, _ in v), statistics.median(t for _, t in v)) for m, v in runs.items()}
    base = results.get('pool')
    for name, (wall, trial_wall) in results.items():
        line = 'sweep of %d trials x %g s, %-8s (2 at a time): %s s wall (median %.0f), median trial %.1f s wall' % (
            n, a.duration, name, ', '.join('%.0f' % w for w, _ in runs[name]), wall, trial_wall)
        if base and name != 'pool':
            overhead = (wall - base[0]) / (n / 2.0)
            line += '; %.3f x the pool, engine overhead %+.1f s per trial = %+.1f %% of a trial (target < 5 %%)' % (
                wall / base[0], overhead, 100.0 * overhead / base[1])
        print(line)
    cpu = statistics.median(cluster_cpu)
    print('the scheduler and 2 workers themselves (their trials not counted): %.1f CPU-s over a cluster sweep '
          '(median), %.2f CPU-s per trial' % (cpu, cpu / n))
    if not base:
        print('(no --baseline checkout given: no comparison with the pool)')


if __name__ == '__main__':
    main()
