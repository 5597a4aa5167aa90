#!/usr/bin/env python3
"""rostest checker: one short trial per strategy writes a valid trial directory — summary.json with
status ok, coverage.csv with >= 1 row per sim second and rising coverage, a map.bt that Debian's
octomap-tools read, an overview.png that is not blank, progress lines on the screen — with zero
collisions. Also: an unknown strategy is refused with the list."""
import csv
import json
import os
import subprocess
import tempfile
import unittest

import matplotlib.image
import numpy as np
import rospy
import rostest
import trimesh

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


def graph_of(port):
    """(topics, services, parameter names) on the master at port, once the trial's nodes are up."""
    import rosgraph
    import time
    master = rosgraph.Master('/check_namespace', master_uri='http://127.0.0.1:%d' % port)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        try:
            pubs, subs, srvs = master.getSystemState()
            names = {n for _, nodes in pubs + subs for n in nodes}
            if any(n.endswith('/experiment_monitor') for n in names) and any(t.endswith('/coverage') for t, _ in pubs):
                return ({t for t, _ in pubs + subs}, {s for s, _ in srvs}, set(master.getParamNames()))
        except Exception:  # the master is not up yet
            pass
        time.sleep(0.5)
    raise AssertionError('the trial did not come up on port %d' % port)


class TrialsCheck(unittest.TestCase):
    def test_every_strategy_writes_a_valid_trial(self):
        duration = float(rospy.get_param('~duration', 60))
        root = tempfile.mkdtemp(prefix='uav_explorer_trials_')
        for strategy in rospy.get_param('~strategies'):
            with self.subTest(strategy=strategy):
                out = os.path.join(root, strategy)
                proc = run_trial(out, 20 * duration + 120, strategy=strategy, duration=duration)
                summary_path = os.path.join(out, 'summary.json')
                self.assertTrue(os.path.isfile(summary_path), proc.stdout[-3000:])
                with open(summary_path) as f:
                    s = json.load(f)
                rospy.loginfo('check_trials: %s: %s', strategy, json.dumps(s))
                self.assertEqual(s['status'], 'ok', s.get('reason'))
                self.assertEqual(s['strategy'], strategy)
                self.assertEqual(s['collisions'], 0)
                for key in ('mesh_coverage', 'cell_coverage', 'surface_completeness', 'target_completeness',
                            'surface_accuracy', 'path_length_m', 'replans', 'wall_s', 'rtf'):
                    self.assertIsNotNone(s[key], key)
                with open(os.path.join(out, 'coverage.csv')) as f:
                    rows = list(csv.DictReader(f))
                self.assertGreaterEqual(len(rows), duration)
                self.assertGreater(float(rows[-1]['mesh_coverage']), float(rows[0]['mesh_coverage']) + 0.1)
                info = subprocess.run(['convert_octree', os.path.join(out, 'map.bt'),
                                       os.path.join(out, 'map.ot')], capture_output=True, text=True, timeout=120)
                self.assertEqual(info.returncode, 0, info.stdout + info.stderr)
                self.assertTrue(os.path.getsize(os.path.join(out, 'map.ot')) > 10000)
                # its picture: a PNG with a map in many colours, not a blank canvas
                img = matplotlib.image.imread(os.path.join(out, 'overview.png'))[:, :, :3]
                self.assertGreater(len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0)), 50)
                self.assertIn('progress: t=30/', proc.stdout)  # the progress line of the screen
                # the reconstructed model: a mesh file per trial and per target, scored
                mesh = trimesh.load(os.path.join(out, 'reconstruction.ply'), file_type='ply')
                self.assertGreater(len(mesh.faces), 10000)
                self.assertTrue(os.path.isfile(os.path.join(out, 'targets', 'duck.ply')))
                self.assertGreater(s['reconstruction']['world']['fscore_10cm'], 0.5)
                # recall can dip as the map changes its mind about a voxel, so no "rises" here: it is
                # there every row from 5 s on, a fraction, and the summary's at the end
                recall = [r['target_recall_10cm'] for r in rows if float(r['t']) >= 5.0]
                self.assertTrue(all(v != '' and 0.0 <= float(v) <= 1.0 for v in recall), recall[:5])
                self.assertAlmostEqual(float(recall[-1]), s['target_recall_10cm'], places=5)
                self.assertGreater(s['target_recall_10cm'], 0.3)
                # the same directory again is refused: no result is silently replaced
                again = run_trial(out, 120, strategy=strategy, duration=duration)
                self.assertIn('already holds a complete trial', again.stdout + again.stderr)

    def test_a_namespaced_trial_is_the_same_trial_with_all_of_it_under_the_namespace(self):
        root = tempfile.mkdtemp(prefix='uav_explorer_ns_')
        port = free_port()
        proc = launch(os.path.join(root, 'uav1'), port, ns='uav1', duration=20, record='true')
        try:
            topics, services, params = graph_of(port)
            proc.communicate(timeout=600)
        finally:
            if proc.poll() is None:
                proc.kill()
        self.assertEqual(proc.returncode, 0)
        stray = sorted(t for t in topics - GLOBAL_TOPICS if not t.startswith('/uav1/'))
        self.assertEqual(stray, [], 'topics outside /uav1')
        self.assertIn('/uav1/scan', topics)
        self.assertIn('/uav1/octomap_binary', services)
        self.assertEqual(sorted(s for s in services if not s.startswith(('/uav1/', '/rosout/'))), [])
        self.assertEqual(sorted(p for p in params if not p.startswith(('/uav1/',) + GLOBAL_PARAMS)), [])
        self.assertIn('/uav1/nbv_planner/strategy', params)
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
