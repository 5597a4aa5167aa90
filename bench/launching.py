"""Shared by the benchmarks: run a launch file on a private master and read the sim's last line."""
import os
import re
import subprocess
import time

from uav_explorer.trial.processes import free_port  # noqa: F401 (the benchmarks import it from here)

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


def checkout_env(top):
    """The environment `source TOP/env.sh` gives a clean shell: to run another checkout's nodes (the
    baseline commit of a benchmark) beside this one's.

    Raises:
        RuntimeError: TOP has no set-up workspace (run `make setup` there).
    """
    clean = {k: os.environ[k] for k in ('HOME', 'LANG', 'TERM', 'OPENBLAS_CORETYPE', 'OPENBLAS_L2_SIZE')
             if k in os.environ}
    clean['PATH'] = '/usr/local/bin:/usr/bin:/bin'
    out = subprocess.run(['bash', '-c', 'source "%s/env.sh" >&2 && env -0' % top], env=clean,
                         capture_output=True)
    env = dict(kv.split('=', 1) for kv in out.stdout.decode().split('\0') if '=' in kv)
    if out.returncode or env.get('UAV_EXPLORER_ROOT') != os.path.abspath(top):
        raise RuntimeError('%s: no set-up checkout (%s)' % (top, out.stderr.decode().strip() or 'env.sh failed'))
    return env
