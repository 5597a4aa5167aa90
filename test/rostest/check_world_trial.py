#!/usr/bin/env python3
"""rostest checker: a trial on one of the harder worlds (office by default) of each strategy named,
through experiment.launch (~engine ros) or the in-process engine (~engine inproc), flies without a
collision, writes reconstruction.ply and the targets' meshes, its coverage rises and its target recall
is scored every row from 5 s on."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

import rospy
import rostest
import trimesh

from check_trials import run_trial


class WorldTrialCheck(unittest.TestCase):
    def test_a_trial_on_the_world(self):
        for strategy in rospy.get_param('~strategies', ['frontier']):
            with self.subTest(strategy=strategy):
                self.trial_on_the_world(strategy)

    def trial_on_the_world(self, strategy):
        world = rospy.get_param('~world', 'office')
        duration = float(rospy.get_param('~duration', 60))
        out = os.path.join(tempfile.mkdtemp(prefix='uav_explorer_world_'), world)
        if rospy.get_param('~engine', 'ros') == 'inproc':
            proc = subprocess.run([sys.executable, '-m', 'uav_explorer.trial.command', 'engine:=inproc',
                                   'world:=' + world, 'strategy:=' + strategy, 'duration:=%g' % duration,
                                   'out:=' + out], capture_output=True, text=True, timeout=20 * duration + 180)
        else:
            proc = run_trial(out, 20 * duration + 180, world=world, strategy=strategy, duration=duration)
        with open(os.path.join(out, 'summary.json')) as f:
            s = json.load(f)
        self.assertEqual(s['status'], 'ok', s.get('reason') or proc.stdout[-2000:])
        self.assertEqual(s['collisions'], 0, s.get('collision_events'))
        mesh = trimesh.load(os.path.join(out, 'reconstruction.ply'), file_type='ply')
        self.assertGreater(len(mesh.faces), 10000)
        targets = sorted(os.listdir(os.path.join(out, 'targets')))
        self.assertEqual(targets, sorted(t + '.ply' for t in s['reconstruction']['targets']))
        self.assertEqual(len(targets), 3)
        with open(os.path.join(out, 'coverage.csv')) as f:
            rows = list(csv.DictReader(f))
        self.assertGreater(float(rows[-1]['mesh_coverage']), float(rows[len(rows) // 6]['mesh_coverage']))
        recall = [float(r['target_recall_10cm']) for r in rows if r['target_recall_10cm']]
        self.assertGreaterEqual(len(recall), duration / 0.25 - 5 / 0.25 - 1)  # every row from 5 s on
        self.assertTrue(all(0.0 <= v <= 1.0 for v in recall))
        self.assertAlmostEqual(recall[-1], s['target_recall_10cm'], places=5)
        rospy.loginfo('check_world_trial: %s/%s: mesh_coverage %.3f, target recall@10cm %.3f, F@5cm %.3f', world,
                      strategy, s['mesh_coverage'], s['target_recall_10cm'], s['target_fscore_5cm'])


if __name__ == '__main__':
    rospy.init_node('check_world_trial')
    rostest.rosrun('uav_explorer', 'check_world_trial', WorldTrialCheck)
