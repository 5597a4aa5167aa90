#!/usr/bin/env python3
"""Benchmark: one whole trial (the demo's: single_target, frontier_random, seed 0, 570 s of sim time)
through experiment.launch. Prints its real-time factor (target >= 5x on 2 cores), its wall time and
the resident memory of the mapping nodes at the end of the trial."""
import json
import os
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.launching import free_port  # noqa: E402
from bench.machine import describe  # noqa: E402

import subprocess  # noqa: E402

NODES = ('octomap_server', 'occupancy_grid')


def rss_mib(pattern, master):
    """Resident memory [MiB] of the process on ROS master `master` whose command line contains
    pattern (0 if none)."""
    for pid in os.listdir('/proc'):
        if not pid.isdigit():
            continue
        try:
            with open('/proc/%s/cmdline' % pid, 'rb') as f:
                if pattern.encode() not in f.read():
                    continue
            with open('/proc/%s/environ' % pid, 'rb') as f:
                if ('ROS_MASTER_URI=' + master).encode() + b'\0' not in f.read():
                    continue
            with open('/proc/%s/status' % pid) as f:
                for line in f:
                    if line.startswith('VmRSS:'):
                        return int(line.split()[1]) / 1024.0
        except OSError:
            continue
    return 0.0


def main(duration=570.0):
    print(describe())
    out = os.path.join(tempfile.mkdtemp(prefix='uav_explorer_bench_'), 'trial')
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    peak = {n: 0.0 for n in NODES}
    done = threading.Event()

    def sample():
        while not done.wait(1.0):
            for n in NODES:
                peak[n] = max(peak[n], rss_mib('uav_explorer/' + n, env['ROS_MASTER_URI']))
    threading.Thread(target=sample, daemon=True).start()
    t0 = time.monotonic()
    subprocess.run(['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch', 'out:=' + out,
                    'duration:=%g' % duration], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    done.set()
    with open(os.path.join(out, 'summary.json')) as f:
        s = json.load(f)
    print('whole trial (single_target, frontier_random, seed 0, %g s sim): real-time factor %.2fx '
          '(target >= 5x), %.0f s wall for the exploration, %.0f s wall with start-up and shut-down'
          % (duration, s['rtf'], s['wall_s'], wall))
    print('trial result: status %s, mesh_coverage %.3f, target_completeness %.3f, surface_completeness %.3f, '
          'collisions %d' % (s['status'], s['mesh_coverage'], s['target_completeness'], s['surface_completeness'],
                             s['collisions']))
    print('resident memory at the end of %g s sim: octomap_server %.0f MiB, occupancy_grid %.0f MiB'
          % (duration, peak['octomap_server'], peak['occupancy_grid']))


if __name__ == '__main__':
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 570.0)
