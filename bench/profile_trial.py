#!/usr/bin/env python3
"""Where a trial's CPU goes: CPU-seconds of every process of one trial, read from /proc, and a
sampled profile (py-spy) of the costliest nodes naming their top functions.

    python bench/profile_trial.py [--duration 570] [--world single_target] [--strategy frontier_random]
                                  [--seed 0] [--py-spy octomap_server sim occupancy_grid] [--top 8]

The total is exact: it is the rusage of roslaunch and everything it started (wait4), the same figure
as `/usr/bin/time`. The per-process split samples /proc/<pid>/stat every 0.25 s, so a process's last
quarter second before it exits is not counted; the line "other" is what the split misses.
py-spy attaches without pausing the process (--nonblocking, 100 Hz), so the profiled trial runs at its
usual pace; its own samples are counted by self time (the function on top of the stack) and by
inclusive time.
"""
import argparse
import collections
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.launching import free_port  # noqa: E402
from bench.machine import describe  # noqa: E402

TICK = os.sysconf('SC_CLK_TCK')
PAGE = os.sysconf('SC_PAGE_SIZE')


def port_of(master):
    return int(master.rstrip('/').rsplit(':', 1)[1])


def trial_processes(master):
    """{pid: name} of the processes on ROS master `master` (node name, or the program's)."""
    out = {}
    for pid in os.listdir('/proc'):
        if not pid.isdigit():
            continue
        try:
            with open('/proc/%s/environ' % pid, 'rb') as f:
                env = f.read()
            # roslaunch hands its nodes the master as http://HOSTNAME:PORT/: match the port
            if not re.search(rb'(^|\0)ROS_MASTER_URI=http://[^:/]+:%d/?\0' % port_of(master), env):
                continue
            with open('/proc/%s/cmdline' % pid, 'rb') as f:
                argv = f.read().split(b'\0')
        except OSError:
            continue
        name = next((a[len(b'__name:='):].decode() for a in argv if a.startswith(b'__name:=')), None)
        if name is None:
            prog = [os.path.basename(a.decode()) for a in argv[:3] if a]
            name = next((p for p in prog if p in ('roslaunch', 'rosmaster', 'rosout')), '+'.join(prog[:2]))
        out[int(pid)] = name
    return out


def cpu_and_rss(pid):
    """(CPU-seconds, resident bytes) of a live process, or None."""
    try:
        with open('/proc/%d/stat' % pid) as f:
            fields = f.read().rsplit(')', 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / TICK, int(fields[21]) * PAGE


class Sampler(threading.Thread):
    """Samples the trial's processes: the last CPU reading of each, the peak of their summed RSS."""

    def __init__(self, master, period=0.25):
        super().__init__(daemon=True)
        self.master, self.period = master, period
        self.cpu = {}  # pid -> (name, cpu s)
        self.peak_rss = 0
        self.done = threading.Event()
        self.names = {}

    def run(self):
        while not self.done.wait(self.period):
            self.names.update(trial_processes(self.master))
            rss = 0
            for pid, name in self.names.items():
                got = cpu_and_rss(pid)
                if got is None:
                    continue
                self.cpu[pid] = (name, got[0])
                rss += got[1]
            self.peak_rss = max(self.peak_rss, rss)

    def by_name(self):
        total = collections.Counter()
        for name, cpu in self.cpu.values():
            total[name] += cpu
        return total


def start_py_spy(pid, path):
    return subprocess.Popen(['py-spy', 'record', '--pid', str(pid), '--rate', '100', '--nonblocking',
                             '--format', 'raw', '--output', path], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)


def top_functions(raw_path, n):
    """[(self %, inclusive %, function)] of a py-spy raw (collapsed stacks) file, by self time."""
    own, incl, total = collections.Counter(), collections.Counter(), 0
    try:
        with open(raw_path, errors='replace') as f:
            lines = f.read().splitlines()
    except OSError:
        return []
    for line in lines:
        stack, _, count = line.rpartition(' ')
        if not stack or not count.isdigit():
            continue
        k = int(count)
        frames = [fr.split(' (')[0] + ' (' + fr.split(' (')[1].split(':')[0].rsplit('/', 1)[-1] + ')'
                  if ' (' in fr else fr for fr in stack.split(';')]
        total += k
        own[frames[-1]] += k
        for fr in set(frames):
            incl[fr] += k
    if not total:
        return []
    return [(100.0 * c / total, 100.0 * incl[fn] / total, fn) for fn, c in own.most_common(n)]


def profile(duration, world, strategy, seed, spy, top, launch_env=None):
    """Runs one trial; returns dict(total_cpu, wall, split, peak_rss, rtf, profiles)."""
    out = os.path.join(tempfile.mkdtemp(prefix='uav_explorer_profile_'), 'trial')
    port = free_port()
    master = 'http://127.0.0.1:%d' % port
    env = dict(launch_env or os.environ, ROS_MASTER_URI=master)
    sampler = Sampler(master)
    cmd = ['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch', 'out:=' + out,
           'duration:=%g' % duration, 'world:=' + world, 'strategy:=' + strategy, 'seed:=%d' % seed]
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    sampler.start()
    spies, raw = {}, {}
    deadline = time.monotonic() + 120
    usage = None  # wait4, not Popen.poll: the rusage of roslaunch and every descendant it reaped
    while spy and len(spies) < len(spy) and time.monotonic() < deadline:
        pid_, _, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid_:
            break
        usage = None
        for pid, name in trial_processes(master).items():
            if name in spy and name not in spies:
                raw[name] = os.path.join(os.path.dirname(out), name + '.raw')
                spies[name] = start_py_spy(pid, raw[name])
        time.sleep(0.2)
    if usage is None:
        _, _, usage = os.wait4(proc.pid, 0)
    proc.returncode = 0  # reaped above; keeps Popen from waiting again
    wall = time.monotonic() - t0
    sampler.done.set()
    sampler.join()
    for p in spies.values():
        p.wait(60)
    try:
        with open(os.path.join(out, 'summary.json')) as f:
            summary = json.load(f)
    except OSError:
        summary = {'status': 'no summary', 'rtf': float('nan')}
    return dict(total_cpu=usage.ru_utime + usage.ru_stime, user=usage.ru_utime, sys=usage.ru_stime, wall=wall,
                split=sampler.by_name(), peak_rss=sampler.peak_rss, summary=summary, out=out,
                profiles={n: top_functions(raw[n], top) for n in spies})


def print_profile(r, label, duration):
    s = r['summary']
    print('%s: %.0f CPU-s over all processes (user %.0f + sys %.0f) for %g s of sim, %.0f s wall, '
          'RTF %.2fx, peak RSS (all processes) %.0f MiB, status %s'
          % (label, r['total_cpu'], r['user'], r['sys'], duration, r['wall'], s.get('rtf', float('nan')),
             r['peak_rss'] / 2 ** 20, s.get('status')))
    split = r['split']
    for name, cpu in split.most_common():
        print('  %-22s %7.1f CPU-s  %5.1f %%' % (name, cpu, 100.0 * cpu / r['total_cpu']))
    other = r['total_cpu'] - sum(split.values())
    print('  %-22s %7.1f CPU-s  (not seen by the 0.25 s sampler)' % ('other', other))
    for name, rows in r['profiles'].items():
        print('  py-spy %s, top functions by self time (self %%, inclusive %%):' % name)
        for own, incl, fn in rows:
            print('    %5.1f %5.1f  %s' % (own, incl, fn))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--duration', type=float, default=570.0)
    ap.add_argument('--world', default='single_target')
    ap.add_argument('--strategy', default='frontier_random')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--py-spy', nargs='*', default=['octomap_server', 'sim', 'occupancy_grid'],
                    help='nodes to profile (none: CPU split only)')
    ap.add_argument('--top', type=int, default=8)
    a = ap.parse_args(argv)
    print(describe())
    print('load average before: %.2f %.2f %.2f' % os.getloadavg())
    r = profile(a.duration, a.world, a.strategy, a.seed, a.py_spy, a.top)
    print_profile(r, 'trial %s/%s/%d' % (a.world, a.strategy, a.seed), a.duration)


if __name__ == '__main__':
    main()
