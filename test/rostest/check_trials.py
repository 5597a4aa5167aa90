#!/usr/bin/env python3
"""rostest checker: experiment.launch as a ROS user runs it — under a namespace, with record:=true, every
topic, service and parameter of the trial under /NAME and the same files as without — and an unknown
strategy refused with the list. (Each strategy's trial directory, through the graph and the engine,
is checked by test/unit/test_engine_equality.py.)"""
import json
import os
import subprocess
import tempfile
import unittest

import rospy
import rostest

from uav_explorer.trial.processes import free_port


def launch(out, port, **args):
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    cmd = ['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch', 'out:=' + out]
    cmd += ['%s:=%s' % kv for kv in args.items()]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def run_trial(out, timeout, **args):
    proc = launch(out, free_port(), **args)
    stdout, _ = proc.communicate(timeout=timeout)
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, '')


#: what stays global when a trial runs under a namespace
GLOBAL_TOPICS = {'/clock', '/tf', '/tf_static', '/rosout', '/rosout_agg'}
GLOBAL_PARAMS = ('/use_sim_time', '/rosdistro', '/rosversion', '/run_id', '/roslaunch/')


def graph_of(port, topics=(), services=(), params=()):
    """(topics, services, parameter names) on the master at port, once every one named is there: the
    nodes register one by one, and on a loaded machine the monitor can be up long before
    octomap_server has offered its services."""
    import rosgraph
    import time
    master = rosgraph.Master('/check_namespace', master_uri='http://127.0.0.1:%d' % port)
    deadline = time.monotonic() + 300
    seen = (set(), set(), set())
    while time.monotonic() < deadline:
        try:
            pubs, subs, srvs = master.getSystemState()
            seen = ({t for t, _ in pubs + subs}, {s for s, _ in srvs}, set(master.getParamNames()))
        except Exception:  # the master is not up yet
            pass
        if set(topics) <= seen[0] and set(services) <= seen[1] and set(params) <= seen[2]:
            return seen
        time.sleep(0.5)
    raise AssertionError('after 300 s the trial on port %d still lacks %s' % (port, sorted(
        (set(topics) - seen[0]) | (set(services) - seen[1]) | (set(params) - seen[2]))))


class TrialsCheck(unittest.TestCase):
    def test_a_namespaced_trial_is_the_same_trial_with_all_of_it_under_the_namespace(self):
        root = tempfile.mkdtemp(prefix='uav_explorer_ns_')
        port = free_port()
        proc = launch(os.path.join(root, 'uav1'), port, ns='uav1', duration=20, record='true')
        try:
            topics, services, params = graph_of(port, topics=('/uav1/coverage', '/uav1/scan'),
                                                services=('/uav1/octomap_binary', '/uav1/plan_path'),
                                                params=('/uav1/nbv_planner/strategy',))
            proc.communicate(timeout=600)
        finally:
            if proc.poll() is None:
                proc.kill()
        self.assertEqual(proc.returncode, 0)
        stray = sorted(t for t in topics - GLOBAL_TOPICS if not t.startswith('/uav1/'))
        self.assertEqual(stray, [], 'topics outside /uav1')
        self.assertEqual(sorted(s for s in services if not s.startswith(('/uav1/', '/rosout/'))), [])
        self.assertEqual(sorted(p for p in params if not p.startswith(('/uav1/',) + GLOBAL_PARAMS)), [])
        plain = run_trial(os.path.join(root, 'plain'), 600, duration=20)
        self.assertEqual(plain.returncode, 0)
        for name in ('coverage.csv', 'map.bt', 'reconstruction.ply', 'overview.png'):
            with open(os.path.join(root, 'uav1', name), 'rb') as a, open(os.path.join(root, 'plain', name), 'rb') as b:
                self.assertEqual(a.read(), b.read(), name)
        machine = ('wall_s', 'rtf', 'planning_time_ms')
        with open(os.path.join(root, 'uav1', 'summary.json')) as a, open(os.path.join(root, 'plain', 'summary.json')) as b:
            sa, sb = json.load(a), json.load(b)
        self.assertEqual({k: v for k, v in sa.items() if k not in machine}, {k: v for k, v in sb.items() if k not in machine})
        info = subprocess.run(['rosbag', 'info', os.path.join(root, 'uav1', 'run.bag')], capture_output=True, text=True)
        self.assertIn('/uav1/scan', info.stdout)
        self.assertIn('/uav1/plan', info.stdout)

    def test_an_unknown_strategy_is_refused_with_the_valid_names(self):
        out = tempfile.mkdtemp(prefix='uav_explorer_bad_')
        proc = run_trial(os.path.join(out, 't'), 120, strategy='zigzag', duration=10)
        text = proc.stdout + proc.stderr
        self.assertIn('zigzag', text)
        self.assertIn('frontier_random', text)
        self.assertIn('random_walk', text)


if __name__ == '__main__':
    rospy.init_node('check_trials')
    rostest.rosrun('uav_explorer', 'check_trials', TrialsCheck)
