#!/usr/bin/env python3
"""Benchmark: one whole trial through the ROS graph (experiment.launch) and through the in-process
engine (trial engine:=inproc), measured one after the other in the same run: CPU-seconds (all
processes of the graph; the engine's one process), the engine's CPU per component (its floor: the
cores' own work), peak resident memory, wall time, and whether both wrote the same files.

    python bench/trial.py [DURATION] [--world W] [--strategy S] [--seed N] [--pair] [--no-graph]
                          [--baseline DIR]

--pair also runs two engine trials side by side (the sweep's --jobs 2 on two cores) and gives each
one's CPU against the one alone. --baseline DIR measures the graph of another set-up checkout too
(`git worktree add DIR COMMIT && make -C DIR setup`). The default trial is the demo's
(single_target, frontier_random, seed 0, 570 s of sim time).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.launching import checkout_env  # noqa: E402
from bench.machine import describe  # noqa: E402
from bench.profile_trial import cpu_and_rss, profile  # noqa: E402
from uav_explorer.evaluation.trial_dir import differences  # noqa: E402

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
def commit(top):
    return subprocess.run(['git', '-C', top, 'rev-parse', '--short', 'HEAD'], capture_output=True,
                          text=True).stdout.strip() or '?'


class RssPeak(threading.Thread):
    """The peak resident memory of one process, sampled every 0.25 s."""

    def __init__(self, pid):
        super().__init__(daemon=True)
        self.pid, self.peak, self.done = pid, 0, threading.Event()

    def run(self):
        while not self.done.wait(0.25):
            got = cpu_and_rss(self.pid)
            if got:
                self.peak = max(self.peak, got[1])


def engine_trial(duration, world, strategy, seed, out):
    """Starts one engine trial; returns (Popen, RssPeak, start time)."""
    cmd = [sys.executable, '-m', 'uav_explorer.trial.command', 'engine:=inproc', 'out:=' + out, 'overwrite:=true',
           'duration:=%g' % duration, 'world:=' + world, 'strategy:=' + strategy, 'seed:=%d' % seed]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    peak = RssPeak(proc.pid)
    peak.start()
    return proc, peak, time.monotonic()


def finish(started):
    proc, peak, t0 = started
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = status
    wall = time.monotonic() - t0
    peak.done.set()
    peak.join()
    return usage, wall, max(peak.peak, usage.ru_maxrss * 1024)


def engine(duration, world, strategy, seed):
    out = os.path.join(tempfile.mkdtemp(prefix='uav_explorer_bench_'), 'trial')
    usage, wall, rss = finish(engine_trial(duration, world, strategy, seed, out))
    with open(os.path.join(out, 'summary.json')) as f:
        summary = json.load(f)
    return dict(total_cpu=usage.ru_utime + usage.ru_stime, user=usage.ru_utime, sys=usage.ru_stime, wall=wall,
                peak_rss=rss, summary=summary, out=out)


def pair(duration, world, strategy, seed):
    """The same engine trial twice at once (two folders): [(rusage, wall, rss)] of each."""
    root = tempfile.mkdtemp(prefix='uav_explorer_bench_pair_')
    started = [engine_trial(duration, world, strategy, seed, os.path.join(root, str(i))) for i in (1, 2)]
    return [finish(s) for s in started]


def line(label, r, duration):
    s = r['summary']
    rtf = s.get('rtf')
    return ('%s: %g s trial: %.1f CPU-s (user %.1f + sys %.1f), real-time factor %.2fx, %.0f s wall with '
            'start-up and shut-down, peak resident memory %.0f MiB; status %s%s, mesh_coverage %s, '
            'target_completeness %s' % (label, duration, r['total_cpu'], r['user'], r['sys'],
                                        float('nan') if rtf is None else rtf, r['wall'], r['peak_rss'] / 2 ** 20,
                                        s.get('status'), '' if s.get('status') == 'ok' else ' (%s)' % s.get('reason'),
                                        s.get('mesh_coverage'), s.get('target_completeness')))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('duration', nargs='?', type=float, default=570.0)
    ap.add_argument('--world', default='single_target')
    ap.add_argument('--strategy', default='frontier_random')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--pair', action='store_true', help='also two engine trials side by side')
    ap.add_argument('--no-graph', action='store_true', help='the engine alone')
    ap.add_argument('--baseline', help='a set-up checkout whose graph is measured in the same run')
    a = ap.parse_args(argv)
    print(describe())
    print('load average before: %.2f %.2f %.2f' % os.getloadavg())
    name = '%s/%s/%d' % (a.world, a.strategy, a.seed)
    args = (a.duration, a.world, a.strategy, a.seed, [], 0)
    base = graph = None
    if a.baseline:
        base = profile(*args, launch_env=checkout_env(a.baseline))
        print(line('graph of baseline %s, %s' % (commit(a.baseline), name), base, a.duration))
    if not a.no_graph:
        graph = profile(*args, launch_env=checkout_env(TOP))
        print(line('graph (experiment.launch) %s, %s' % (commit(TOP), name), graph, a.duration))
        print('  CPU-s by process: ' + ', '.join('%s %.1f' % (n, c) for n, c in graph['split'].most_common()),
              flush=True)
    eng = engine(a.duration, a.world, a.strategy, a.seed)
    print(line('engine (trial engine:=inproc) %s, %s' % (commit(TOP), name), eng, a.duration))
    parts = eng['summary'].get('components_cpu_s', {})
    floor = sum(v for k, v in parts.items() if k != 'engine')
    print('  CPU-s by component: ' + ', '.join('%s %.1f' % kv for kv in sorted(parts.items(), key=lambda kv: -kv[1])))
    print('  floor (the components\' own CPU): %.1f CPU-s; the engine\'s whole process: %.1f CPU-s = %.2fx the floor'
          % (floor, eng['total_cpu'], eng['total_cpu'] / floor if floor else float('nan')))
    if graph:
        diff = differences(graph['out'], eng['out'])
        print('engine vs graph: CPU %.2fx (%.1f / %.1f), floor / graph %.2fx, peak memory %.2fx (%.0f / %.0f MiB), '
              'wall %.2fx; files %s' % (eng['total_cpu'] / graph['total_cpu'], eng['total_cpu'], graph['total_cpu'],
                                        floor / graph['total_cpu'], eng['peak_rss'] / graph['peak_rss'],
                                        eng['peak_rss'] / 2 ** 20, graph['peak_rss'] / 2 ** 20,
                                        eng['wall'] / graph['wall'],
                                        'byte-identical' if not diff else 'DIFFER: ' + ', '.join(diff)))
    if base and graph:
        print('graph vs baseline graph: CPU %.2fx; files %s'
              % (graph['total_cpu'] / base['total_cpu'], 'byte-identical' if not differences(base['out'], graph['out'])
                 else 'DIFFER'))
    if a.pair:
        both = pair(a.duration, a.world, a.strategy, a.seed)
        alone = eng['total_cpu']
        print('the same engine trial twice side by side: ' + ', '.join(
            '%.1f CPU-s (%.2fx the one alone), %.0f s wall' % (u.ru_utime + u.ru_stime, (u.ru_utime + u.ru_stime) / alone, w)
            for u, w, _ in both))


if __name__ == '__main__':
    main()
