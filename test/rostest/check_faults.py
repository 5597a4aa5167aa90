#!/usr/bin/env python3
"""rostest checker: the faults a trial survives, through the `trial` command (uav_explorer.trial.command).

- bad launch arguments are refused before anything runs, by name, exit code 2, nothing written;
- a node killed with SIGKILL is a failure that names it and its exit code (exit code 1), and so is
  a killed experiment_monitor, which leaves no summary of its own;
- while a trial runs, a second trial into its folder is refused, naming the owner;
- the trial command killed with SIGKILL leaves no process of the trial running;
- a full disk never gives a trial that looks good: the summary says "disk full" (or there is none)
  and the exit code is 1;
- a node stopped with SIGSTOP for a while and resumed changes nothing (lock-step): the same
  coverage.csv and map.bt as an undisturbed trial;
- two trials started at once from two terminals each get a master of their own and end ok, with the
  same files; a second trial roslaunched on a running trial's master is refused, saying how to run two,
  and the first goes on.
"""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import uuid

import rospy
import rostest

from uav_explorer.evaluation import trial_dir

from uav_explorer.trial import processes as trial_processes
def start(out, duration, mark, *extra):
    env = dict(os.environ, **{trial_processes.MARK: mark})
    cmd = [sys.executable, '-m', 'uav_explorer.trial.command', '--port', '0', 'out:=' + out,
           'duration:=%g' % duration] + list(extra)
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            stdin=subprocess.DEVNULL, start_new_session=True)


def node_pid(mark, node, timeout=120):
    """The pid of a node of the marked trial, once it runs."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for pid in trial_processes.marked(mark):
            try:
                cmd = open('/proc/%d/cmdline' % pid, 'rb').read().split(b'\0')
            except OSError:
                continue
            if any(c.endswith(b'/' + node.encode()) for c in cmd) and b'__name:=' + node.encode() in cmd:
                return pid
        time.sleep(0.2)
    raise AssertionError('no %s process of trial %s after %d s' % (node, mark, timeout))


def none_left(mark, timeout=60):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not trial_processes.marked(mark):
            return []
        time.sleep(0.5)
    return trial_processes.marked(mark)


class FaultsCheck(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp(prefix='uav_explorer_faults_')
        self.mark = 'faults-%s' % uuid.uuid4().hex[:8]

    def tearDown(self):
        trial_processes.kill_all(trial_processes.marked(self.mark), signal.SIGKILL)

    def test_bad_arguments_are_refused_by_name_before_anything_runs(self):
        bad_world = os.path.join(self.root, 'bad_world.yaml')
        with open(bad_world, 'w') as f:
            f.write('name: bad\nroom: {size: [5, 5, -3]}\n')
        out = os.path.join(self.root, 'never')
        for arg, expect in (('duration:=-5', 'duration:=-5: must be > 0'), ('duration:=0', 'duration:=0'),
                            ('seed:=abc', 'seed:=abc: expected an integer'),
                            ('strategy:=bogus', 'strategy:=bogus: unknown strategy'),
                            ('world:=' + bad_world, 'world:=' + bad_world), ('record:=yes please', 'record:=')):
            with self.subTest(arg=arg):
                t0 = time.monotonic()
                proc = subprocess.run([sys.executable, '-m', 'uav_explorer.trial.command', 'out:=' + out, arg],
                                      capture_output=True, text=True, timeout=60)
                self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
                self.assertIn('trial: refused: ' + expect, proc.stderr)
                self.assertNotIn('Traceback', proc.stderr)
                self.assertLess(time.monotonic() - t0, 30)
                rospy.loginfo('check_faults: %s refused in %.1f s', arg, time.monotonic() - t0)
                self.assertFalse(os.path.exists(out), 'a refused trial wrote %s' % out)

    def check_killed(self, node):
        out = os.path.join(self.root, node)
        proc = start(out, 40, self.mark)
        pid = node_pid(self.mark, node)
        time.sleep(10)   # into the trial
        # the folder is owned while the trial runs
        second = subprocess.run([sys.executable, '-m', 'uav_explorer.trial.command', 'out:=' + out, 'duration:=5',
                                 'overwrite:=true'], capture_output=True, text=True, timeout=60)
        self.assertEqual(second.returncode, 2, second.stderr)
        self.assertRegex(second.stderr, r'another trial is running into this folder \(pid %d ' % proc.pid)
        os.kill(pid, signal.SIGKILL)
        t0 = time.monotonic()
        text, _ = proc.communicate(timeout=120)
        rospy.loginfo('check_faults: kill -9 of %s: the trial command ended %.1f s later with exit code %d',
                      node, time.monotonic() - t0, proc.returncode)
        self.assertEqual(proc.returncode, 1, text[-3000:])
        s = trial_dir.read_summary(out)
        self.assertIsNotNone(s, text[-3000:])
        self.assertEqual(s['status'], 'failed')
        self.assertRegex(s['reason'], r'^%s died \(exit -9\)' % node)
        self.assertFalse(trial_dir.interrupted(s))  # so the report and keep_records count it as failed
        self.assertEqual(none_left(self.mark), [])
        return s

    def test_a_killed_node_is_a_failure_that_names_it(self):
        s = self.check_killed('occupancy_grid')
        self.assertRegex(s['reason'], r'at t=\d+\.\d\d s of 40 s')

    def test_a_killed_monitor_is_a_failure_with_a_summary(self):
        self.check_killed('experiment_monitor')

    def test_a_trial_killed_hard_leaves_nothing_running(self):
        proc = start(os.path.join(self.root, 'hard'), 40, self.mark)
        node_pid(self.mark, 'octomap_server')
        time.sleep(5)
        proc.kill()
        proc.wait()
        t0 = time.monotonic()
        left = none_left(self.mark, 60)
        rospy.loginfo('check_faults: kill -9 of the trial command: its last process ended %.1f s later',
                      time.monotonic() - t0)
        self.assertEqual(left, [], 'still running 60 s after the trial command was killed: %s' % [
            open('/proc/%d/cmdline' % p, 'rb').read()[:80] for p in left if os.path.exists('/proc/%d' % p)])

    def test_a_full_disk_never_gives_a_trial_that_looks_good(self):
        disk = os.path.join(self.root, 'disk')
        os.makedirs(disk)
        if subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=2m', 'tmpfs', disk]).returncode != 0:
            self.skipTest('cannot mount a small tmpfs here (needs root): the full-disk case is not tried')
        try:
            st = os.statvfs(disk)
            with open(os.path.join(disk, 'filler'), 'wb') as f:   # leaves room for the curve, not the map
                f.write(b'\0' * (st.f_bavail * st.f_frsize - 48 * 1024))
            out = os.path.join(disk, 'trial')
            proc = start(out, 12, self.mark)
            text, _ = proc.communicate(timeout=300)
            self.assertEqual(proc.returncode, 1, text[-3000:])
            s = trial_dir.read_summary(out)
            rospy.loginfo('check_faults: full disk: exit code %d, summary: %s', proc.returncode,
                          s and s['reason'])
            if s is not None:
                self.assertEqual(s['status'], 'failed')
                self.assertIn('disk full', s['reason'])
            self.assertIn('disk full', text)
            self.assertNotIn('Traceback', text)
        finally:
            subprocess.run(['umount', '-l', disk])

    def test_two_trials_at_once_each_on_its_own_master_both_end_ok_with_the_same_files(self):
        a, b = os.path.join(self.root, 'first'), os.path.join(self.root, 'second')
        env = {k: v for k, v in os.environ.items() if k != 'ROS_MASTER_URI'}   # as a user's fresh terminal
        cmd = [sys.executable, '-m', 'uav_explorer.trial.command', 'duration:=12']
        first = subprocess.Popen(cmd + ['out:=' + a], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 text=True)
        time.sleep(4)
        second = subprocess.Popen(cmd + ['out:=' + b], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True)
        for proc in (first, second):
            text, _ = proc.communicate(timeout=300)
            self.assertEqual(proc.returncode, 0, text[-3000:])
        for name in ('coverage.csv', 'map.bt', 'reconstruction.ply'):
            with open(os.path.join(a, name), 'rb') as fa, open(os.path.join(b, name), 'rb') as fb:
                self.assertEqual(fa.read(), fb.read(), name)

    def test_a_second_trial_on_a_running_trials_master_is_refused_and_the_first_goes_on(self):
        port = trial_processes.free_port()
        env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
        launch = ['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch', 'duration:=15']
        first = subprocess.Popen(launch + ['out:=' + os.path.join(self.root, 'shared_first')], env=env,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline and subprocess.run(['rosnode', 'list'], env=env, capture_output=True,
                                                                 text=True).stdout.count('/experiment_monitor') == 0:
                time.sleep(1)
            second = subprocess.run(launch + ['out:=' + os.path.join(self.root, 'shared_second')], env=env,
                                    capture_output=True, text=True, timeout=120)
            self.assertIn('is already running on the master', second.stdout + second.stderr)
            self.assertIn('ns:=NAME', second.stdout + second.stderr)
            text, _ = first.communicate(timeout=300)
        finally:
            if first.poll() is None:
                first.kill()
        s = trial_dir.read_summary(os.path.join(self.root, 'shared_first'))
        self.assertIsNotNone(s, text[-3000:])
        self.assertEqual(s['status'], 'ok', s.get('reason'))

    def test_a_node_stopped_and_resumed_changes_nothing(self):
        a, b = os.path.join(self.root, 'undisturbed'), os.path.join(self.root, 'stopped')
        proc = start(a, 12, self.mark)
        text, _ = proc.communicate(timeout=300)
        self.assertEqual(proc.returncode, 0, text[-3000:])
        proc = start(b, 12, self.mark + '-b')
        pid = node_pid(self.mark + '-b', 'occupancy_grid')
        time.sleep(6)
        os.kill(pid, signal.SIGSTOP)
        time.sleep(float(rospy.get_param('~stop_s', 15)))
        os.kill(pid, signal.SIGCONT)
        text, _ = proc.communicate(timeout=300)
        self.assertEqual(proc.returncode, 0, text[-3000:])
        for name in ('coverage.csv', 'map.bt'):
            with open(os.path.join(a, name), 'rb') as fa, open(os.path.join(b, name), 'rb') as fb:
                self.assertEqual(fa.read(), fb.read(), name)


if __name__ == '__main__':
    rospy.init_node('check_faults')
    rostest.rosrun('uav_explorer', 'faults', FaultsCheck)
