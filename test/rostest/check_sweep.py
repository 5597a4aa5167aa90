#!/usr/bin/env python3
"""rostest checker for the sweep: two strategies x two seeds of short real trials through
`rosrun uav_explorer sweep`, then the same command again (nothing re-runs), then the report's files
and cells; unknown names and seeds <= 0 are refused before anything runs."""
import csv
import json
import os
import re
import subprocess
import tempfile
import unittest

import rospy
import rostest


def sweep(*args, timeout=900):
    return subprocess.run(['rosrun', 'uav_explorer', 'sweep'] + list(args), capture_output=True, text=True,
                          timeout=timeout, stdin=subprocess.DEVNULL)


class SweepCheck(unittest.TestCase):
    def test_sweep_runs_resumes_and_reports(self):
        duration = float(rospy.get_param('~duration', 12))
        out = os.path.join(tempfile.mkdtemp(prefix='uav_explorer_sweep_'), 'study')
        # --engine ros: the graph, each trial on a master of its own (the in-process engine, the
        # default, is checked trial for trial against the graph by the engine's own test)
        args = ['--worlds', 'single_target', '--strategies', 'random_walk', 'frontier', '--seeds', '2',
                '--duration', '%g' % duration, '--jobs', '2', '--engine', 'ros', '--out', out]
        first = sweep(*args)
        rospy.loginfo('check_sweep: first run:\n%s', first.stdout[-2000:])
        self.assertEqual(first.returncode, 0, first.stdout[-3000:] + first.stderr[-2000:])
        self.assertIn('4 ok, 0 failed', first.stdout)
        ports = set()
        for strategy in ('random_walk', 'frontier'):
            for seed in (0, 1):
                s = json.load(open(os.path.join(out, 'single_target', strategy, str(seed), 'summary.json')))
                self.assertEqual((s['status'], s['strategy'], s['seed'], s['duration']), ('ok', strategy, seed, duration))
                self.assertEqual(s['collisions'], 0)
                logs = os.path.join(out, 'logs', 'single_target_%s_%d' % (strategy, seed))
                launch_log = open(os.path.join(logs, 'attempt1', 'trial.log')).read()
                ports.update(re.findall(r'ROS_MASTER_URI=http://[^:]+:(\d+)', launch_log))
        self.assertEqual(len(ports), 4, 'each trial on a master of its own: %s' % ports)
        again = sweep(*args)
        self.assertEqual(again.returncode, 0, again.stdout[-3000:])
        self.assertIn('4 already complete, 0 to run', again.stdout)
        for name in ('table.md', 'table.csv', 'curves_single_target.png', 'completeness_single_target.png'):
            self.assertTrue(os.path.getsize(os.path.join(out, name)) > 200, name)
        with open(os.path.join(out, 'table.csv')) as f:
            rows = [r for r in csv.DictReader(f) if r['metric'] == 'mesh_coverage']
        self.assertEqual(sorted(r['strategy'] for r in rows), ['frontier', 'random_walk'])
        for r in rows:
            self.assertEqual(int(r['n']), 2)
            self.assertTrue(0 < float(r['mean']) <= 100, r)
        self.assertIn('mesh_coverage', open(os.path.join(out, 'table.md')).read())

    def test_bad_settings_are_refused(self):
        out = os.path.join(tempfile.mkdtemp(prefix='uav_explorer_sweep_'), 'study')
        for args, expect in ((['--worlds', 'duck_pond'], 'valid names'),
                             (['--strategies', 'zigzag'], 'frontier_random'),
                             (['--seeds', '0'], 'seeds')):
            with self.subTest(args=args):
                proc = sweep('--out', out, *args, timeout=60)
                self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
                self.assertIn(expect, proc.stderr)
                self.assertFalse(os.path.exists(os.path.join(out, 'single_target')))


if __name__ == '__main__':
    rospy.init_node('check_sweep')
    rostest.rosrun('uav_explorer', 'sweep', SweepCheck)
