"""Shared by the benchmarks: run a launch file on a private master and read the sim's last line."""
import os
import re
import subprocess
import time

from uav_explorer.sweep import free_port  # noqa: F401 (the benchmarks import it from here)

STOPPED = re.compile(r'sim: stopped at t=([0-9.]+) s after ([0-9.]+) s wall \(real-time factor ([0-9.]+)\)')


def run_until_sim_stops(launch, args, timeout=1800):
    """Runs `roslaunch uav_explorer <launch> <args>` on its own master until the sim reports its stop.

    Returns:
        (sim seconds, wall seconds, real-time factor) as the sim measured them.
    """
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    cmd = ['roslaunch', '-p', str(port), 'uav_explorer', launch] + list(args)
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    deadline = time.monotonic() + timeout
    try:
        for line in proc.stdout:
            m = STOPPED.search(line)
            if m:
                return float(m.group(1)), float(m.group(2)), float(m.group(3))
            if time.monotonic() > deadline:
                break
        raise RuntimeError('%s never reported its stop' % ' '.join(cmd))
    finally:
        os.killpg(proc.pid, 2)
        try:
            proc.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
