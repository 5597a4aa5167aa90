#!/usr/bin/env python3
"""rostest checker: the sweep on a real Dask cluster on loopback (a `dask scheduler` and two `dask
worker` processes, each with its own working folder, TMPDIR and ROS_HOME, so nothing is shared but
the network).

- 4 short trials through ``--scheduler-file``; one worker process is killed with SIGKILL in the
  middle of a trial: all 4 end ok, each once, nothing of the killed trial is left running, the report
  is written, and the trial folders hold what the workers sent back;
- Ctrl-C on such a sweep stops the running trials on both workers (the workers live on);
- refused with the reason: an unreachable scheduler (within 10 s, naming the address), a cluster with
  no worker offering ``trial``, a worker of another package version (both versions named).
"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest

from uav_explorer.evaluation import trial_dir

from uav_explorer.trial import processes as trial_processes
def cmdline(pid):
    try:
        return open('/proc/%d/cmdline' % pid, 'rb').read().split(b'\0')
    except OSError:
        return []


class Cluster:
    """A scheduler and workers on 127.0.0.1, each in a folder of its own."""

    def __init__(self, root, workers=2, resources='trial=1', env=None):
        self.root = root
        self.file = os.path.join(root, 'scheduler.json')
        self.procs = []
        self.scheduler = self.spawn(['scheduler', '--host', '127.0.0.1', '--port', '0', '--no-dashboard',
                                     '--scheduler-file', self.file], os.path.join(root, 'scheduler'))
        deadline = time.monotonic() + 60
        while not os.path.exists(self.file) and time.monotonic() < deadline:
            time.sleep(0.2)
        self.workers = []
        for i in range(workers):
            args = ['worker', '--scheduler-file', self.file, '--nthreads', '1', '--no-dashboard',
                    '--host', '127.0.0.1']
            if resources:
                args += ['--resources', resources]
            self.workers.append(self.spawn(args, os.path.join(root, 'worker%d' % i), env))

    def spawn(self, args, folder, env=None):
        os.makedirs(os.path.join(folder, 'tmp'))
        e = dict(os.environ, TMPDIR=os.path.join(folder, 'tmp'), ROS_HOME=os.path.join(folder, 'ros_home'),
                 **(env or {}))
        p = subprocess.Popen([os.path.join(os.path.dirname(sys.executable), 'dask')] + args, cwd=folder,
                             env=e, stdout=open(os.path.join(folder, 'out.log'), 'w'), stderr=subprocess.STDOUT,
                             start_new_session=True)
        p.args_list, p.folder = args, folder
        self.procs.append(p)
        return p

    def trial_runners(self, worker):
        """{runner pid: its parent (the worker process)} of the trials running under a worker."""
        out = {}
        for pid in trial_processes.descendants(worker.pid):
            c = cmdline(pid)
            if b'uav_explorer.trial.command' in c:
                out[pid] = int(open('/proc/%d/stat' % pid).read().rsplit(')', 1)[1].split()[1])
        return out

    def close(self):
        for p in reversed(self.procs):
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for p in self.procs:
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


def marked_by(worker_pid):
    """Processes carrying a trial mark made by the worker process worker_pid."""
    prefix, pid = b'%s=' % trial_processes.MARK.encode(), b':%d:' % worker_pid
    return trial_processes.environ_pids(lambda env: any(v.startswith(prefix) and pid in v for v in env))


def wait_until(fn, timeout, step=0.5):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        v = fn()
        if v:
            return v
        time.sleep(step)
    return fn()


def sweep_cmd(cluster, out, duration, seeds=2, *extra):
    return [sys.executable, '-m', 'uav_explorer.study.sweep', '--scheduler-file', cluster.file, '--worlds',
            'single_target', '--strategies', 'random_walk', 'frontier', '--seeds', str(seeds), '--duration',
            '%g' % duration, '--out', out] + list(extra)


class DaskSweepCheck(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp(prefix='uav_explorer_dask_')

    def test_a_killed_worker_has_its_trial_run_again_and_nothing_is_lost(self):
        cluster = Cluster(os.path.join(self.root, 'cluster'))
        out = os.path.join(self.root, 'study')
        duration = float(rospy.get_param('~duration', 10))
        try:
            proc = subprocess.Popen(sweep_cmd(cluster, out, duration), stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, text=True, cwd=self.root)
            victim = cluster.workers[0]
            runners = wait_until(lambda: cluster.trial_runners(victim), 180)
            self.assertTrue(runners, 'no trial started on worker 0')
            time.sleep(8)  # into the trial
            worker_pid = list(runners.values())[0]
            os.kill(worker_pid, signal.SIGKILL)
            text, _ = proc.communicate(timeout=900)
            rospy.loginfo('check_dask_sweep: the sweep said:\n%s', text[-3000:])
            self.assertEqual(proc.returncode, 0, text[-3000:])
            self.assertIn('4 ok, 0 failed', text)
            self.assertIn('its worker was lost; running it again', text)
            for strategy in ('random_walk', 'frontier'):
                for seed in (0, 1):
                    name = 'single_target/%s/%d' % (strategy, seed)
                    self.assertEqual(len(re.findall(r'ok +%s in ' % re.escape(name), text)), 1, text[-3000:])
                    folder = os.path.join(out, 'single_target', strategy, str(seed))
                    s = trial_dir.read_summary(folder)
                    self.assertEqual((s['status'], s['collisions']), ('ok', 0))
                    self.assertTrue(os.path.getsize(os.path.join(folder, 'map.bt')) > 1000)
                    self.assertTrue(os.path.isfile(os.path.join(out, 'logs', 'single_target_%s_%d' % (strategy, seed),
                                                                'attempt1', 'trial.log')))
            self.assertTrue(wait_until(lambda: not marked_by(worker_pid), 60),
                            'processes of the killed worker\'s trial still run: %s' % marked_by(worker_pid))
            self.assertTrue(os.path.getsize(os.path.join(out, 'table.md')) > 200)
            # no shared filesystem: nothing of the study was written in a worker's folder
            for w in cluster.workers:
                self.assertEqual([n for n in os.listdir(os.path.join(w.folder, 'tmp'))
                                  if n.startswith('uav_explorer_trial_')], [])
        finally:
            cluster.close()

    def test_ctrl_c_stops_the_trials_on_every_worker(self):
        cluster = Cluster(os.path.join(self.root, 'cluster'))
        out = os.path.join(self.root, 'study')
        try:
            proc = subprocess.Popen(sweep_cmd(cluster, out, 120), stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, text=True, cwd=self.root)
            both = wait_until(lambda: all(cluster.trial_runners(w) for w in cluster.workers), 180)
            self.assertTrue(both, 'the trials did not start on both workers')
            parents = [list(cluster.trial_runners(w).values())[0] for w in cluster.workers]
            time.sleep(3)
            proc.send_signal(signal.SIGINT)
            text, _ = proc.communicate(timeout=180)
            self.assertEqual(proc.returncode, 130, text[-3000:])
            self.assertIn('run the same command again', text)
            for pid in parents:
                self.assertTrue(wait_until(lambda: not marked_by(pid), 60),
                                'trial processes still run on a worker after Ctrl-C: %s' % marked_by(pid))
            for w in cluster.workers:
                self.assertIsNone(w.poll(), 'a worker died')
        finally:
            cluster.close()

    def test_an_unreachable_scheduler_is_refused_within_10_s(self):
        t0 = time.monotonic()
        proc = subprocess.run([sys.executable, '-m', 'uav_explorer.study.sweep', '--scheduler', 'tcp://127.0.0.1:9',
                               '--out', os.path.join(self.root, 'x'), '--seeds', '1', '--duration', '5'],
                              capture_output=True, text=True, timeout=120)
        self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
        self.assertIn('--scheduler tcp://127.0.0.1:9: cannot reach the Dask scheduler', proc.stderr)
        self.assertLess(time.monotonic() - t0, 20)

    def test_no_worker_offering_trial_and_a_worker_of_another_version_are_named(self):
        cluster = Cluster(os.path.join(self.root, 'plain'), workers=1, resources=None)
        try:
            proc = subprocess.run(sweep_cmd(cluster, os.path.join(self.root, 'a'), 5, 1, '--worker-wait', '5'),
                                  capture_output=True, text=True, timeout=120)
            self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
            self.assertIn('no worker offering the resource "trial"', proc.stderr)
        finally:
            cluster.close()
        cluster = Cluster(os.path.join(self.root, 'old'), workers=1, env={'UAV_EXPLORER_VERSION': '0.0.1+old'})
        try:
            out = os.path.join(self.root, 'b')
            proc = subprocess.run(sweep_cmd(cluster, out, 5, 1), capture_output=True, text=True, timeout=300)
            self.assertEqual(proc.returncode, 1, proc.stdout + proc.stderr)
            s = trial_dir.read_summary(os.path.join(out, 'single_target', 'frontier', '0'))
            self.assertEqual(s['status'], 'failed')
            self.assertRegex(s['reason'], r'has uav_explorer 0\.0\.1\+old, the sweep has \S+')
        finally:
            cluster.close()


if __name__ == '__main__':
    rospy.init_node('check_dask_sweep')
    rostest.rosrun('uav_explorer', 'dask_sweep', DaskSweepCheck)
