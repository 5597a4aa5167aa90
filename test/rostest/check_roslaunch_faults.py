#!/usr/bin/env python3
"""rostest checker: under plain `roslaunch experiment.launch` on a master — the way the paper's users
run experiments, with no trial command to read roslaunch's output — the summary names what failed:

- a node killed with SIGKILL: "occupancy_grid died (exit -9) at t=… s of 60 s", at the sim time the
  trial stopped (its last coverage row);
- a node stopped for good (SIGSTOP): after ~stall_timeout the reason says which node the sim waits
  for and what it has handled.
"""
import json
import os
import re
import signal
import subprocess
import tempfile
import time
import unittest

from uav_explorer.trial.processes import free_port


def pid_of(node, roslaunch):
    """The pid of a node that this roslaunch started (its __name:= argument)."""
    out = subprocess.run(['pgrep', '-P', str(roslaunch), '-f', '__name:=%s( |$)' % node], capture_output=True,
                         text=True)
    return int(out.stdout.split()[0]) if out.stdout.strip() else None


class RoslaunchFaultsCheck(unittest.TestCase):
    def setUp(self):
        self.port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % self.port)
        self.core = subprocess.Popen(['roscore', '-p', str(self.port)], env=self.env, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, start_new_session=True)
        import rosgraph
        self.master = rosgraph.Master('/check_roslaunch_faults', master_uri=self.env['ROS_MASTER_URI'])
        deadline = time.monotonic() + 60
        while not self.master.is_online():
            self.assertLess(time.monotonic(), deadline, 'roscore did not come up')
            time.sleep(0.2)
        self.root = tempfile.mkdtemp(prefix='uav_explorer_roslaunch_faults_')
        self.trial = None

    def tearDown(self):
        for p in (self.trial, self.core):
            if p is not None and p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
                try:
                    p.wait(60)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)

    def launch(self, out):
        self.trial = subprocess.Popen(['roslaunch', 'uav_explorer', 'experiment.launch', 'out:=' + out, 'duration:=60'],
                                      env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                      start_new_session=True)
        lines = []
        deadline = time.monotonic() + 180
        for line in self.trial.stdout:
            lines.append(line)
            if 'sim: running' in line:
                break
            self.assertLess(time.monotonic(), deadline, 'the sim did not start:\n' + ''.join(lines[-30:]))
        return lines

    def finish(self, lines, timeout):
        out, _ = self.trial.communicate(timeout=timeout)
        return ''.join(lines) + out

    def signal_occupancy_grid(self, out, sig, after):
        """Launches a trial into out and sends occupancy_grid sig `after` s into it; returns (lines, pid)."""
        lines = self.launch(out)
        time.sleep(after)
        pid = pid_of('occupancy_grid', self.trial.pid)
        self.assertIsNotNone(pid)
        os.kill(pid, sig)
        return lines, pid

    def failed_summary(self, out, log):
        with open(os.path.join(out, 'summary.json')) as f:
            s = json.load(f)
        self.assertEqual(s['status'], 'failed', log[-2000:])
        return s

    def test_a_killed_node_is_named_in_the_summary_at_the_sim_time_it_died(self):
        out = os.path.join(self.root, 'killed')
        lines, _ = self.signal_occupancy_grid(out, signal.SIGKILL, 8)
        log = self.finish(lines, 240)
        s = self.failed_summary(out, log)
        m = re.match(r'occupancy_grid died \(exit -9\) at t=([0-9.]+) s of 60 s', s['reason'])
        self.assertIsNotNone(m, s["reason"] + "\n" + log[-4000:])
        with open(os.path.join(out, 'coverage.csv')) as f:
            last = float(f.read().strip().splitlines()[-1].split(',')[0])
        self.assertTrue(0 < float(m.group(1)) < 60, s['reason'])
        self.assertLessEqual(abs(float(m.group(1)) - last), 1.0, (s['reason'], last))

    def test_a_node_that_stops_acknowledging_is_named_when_the_trial_stalls(self):
        self.master.setParam('/experiment_monitor/stall_timeout', 15.0)
        out = os.path.join(self.root, 'stopped')
        lines, pid = self.signal_occupancy_grid(out, signal.SIGSTOP, 5)
        try:
            log = self.finish(lines, 240)
        finally:
            os.kill(pid, signal.SIGCONT)
        s = self.failed_summary(out, log)
        self.assertRegex(s['reason'], r'^no progress of sim time for 15 s \(stuck at t=[0-9.]+ s\): the sim waits '
                                      r'for .*occupancy_grid has handled up to [0-9.]+ s')


if __name__ == '__main__':
    import rostest
    rostest.rosrun('uav_explorer', 'check_roslaunch_faults', RoslaunchFaultsCheck)
