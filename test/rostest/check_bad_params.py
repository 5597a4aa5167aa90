#!/usr/bin/env python3
"""rostest checker: every node, started with one bad parameter, exits non-zero at start with one
fatal line naming the parameter and the reason — no traceback, nothing half made."""
import itertools
import os
import shutil
import subprocess
import tempfile
import unittest

import rostest

#: node -> (a bad private parameter as `rosrun` takes it, what the fatal line must say)
CASES = {
    'sim': ('_seed:=abc', "~seed: expected an integer, got 'abc' (str)"),
    'laser_to_cloud': ('_tf_timeout:=-1', '~tf_timeout: must be >= 0, got -1.0'),
    'octomap_server': ('_insert_batch:=300', '~insert_batch: must be between 1 and 255, got 300'),
    'occupancy_grid': ('_frontier_method:=sobel', "~frontier_method: must be one of 'canny', 'neighbour', got 'sobel'"),
    'astar_planner': ('_grid_timeout:=0', '~grid_timeout: must be > 0, got 0.0'),
    'nbv_planner': ('_strategy:=bogus', "~strategy: unknown strategy 'bogus': registered are predefined, random_walk, "
                                        "frontier, frontier_random"),
    'controller': ('_lookahead:=-0.5', '~lookahead: must be >= 0, got -0.5'),
    'experiment_monitor': ('_duration:=-5', '~duration: must be > 0, got -5.0'),
}


_STARTED = itertools.count()


def start(node, *args, timeout=60):
    # `rosrun node _p:=v` leaves ~p on this test's master after the node exits, so each start gets a
    # name of its own: a parameter left by one case must not be what the next case's node refuses.
    name = 'bad_%s_%d' % (node, next(_STARTED))
    return subprocess.run(['rosrun', 'uav_explorer', node, '__name:=' + name] + list(args),
                          capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


class BadParamsCheck(unittest.TestCase):
    def check(self, node, arg, message):
        r = start(node, arg)
        said = r.stdout + r.stderr
        self.assertNotEqual(r.returncode, 0, '%s %s exited 0:\n%s' % (node, arg, said))
        self.assertIn(message, r.stderr, '%s %s:\n%s' % (node, arg, said))
        self.assertNotIn('Traceback', said, '%s %s:\n%s' % (node, arg, said))

    def test_each_node_refuses_a_bad_parameter_by_name(self):
        for node, (arg, message) in CASES.items():
            with self.subTest(node=node):
                self.check(node, arg, message)

    def test_a_strategy_from_outside_that_does_not_import_is_named(self):
        self.check('nbv_planner', '_strategy:=no_such_module:Mine', "~strategy: strategy 'no_such_module:Mine': module "
                   "'no_such_module' does not import")

    def test_a_brake_release_not_below_the_brake_speed_is_named(self):
        r = start('controller', '_brake_speed:=0.5', '_brake_release:=0.6')
        self.assertNotEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn('~brake_release: must be below ~brake_speed (0.5 m/s), got 0.6', r.stderr)
        self.assertNotIn('Traceback', r.stdout + r.stderr)

    def test_a_surface_reach_that_is_not_whole_cells_is_named(self):
        r = start('occupancy_grid', '_surface_reach:=0.15')
        self.assertNotEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn('~surface_reach: must be a whole number of Cells (~cell_resolution 0.1 m), got 0.15 m', r.stderr)
        self.assertNotIn('Traceback', r.stdout + r.stderr)

    def test_a_world_file_that_does_not_exist_is_named(self):
        self.check('occupancy_grid', '_world:=/nonexistent/room.yaml', '~world: ')

    def test_a_refused_monitor_makes_no_trial_folder(self):
        root = tempfile.mkdtemp(prefix='uav_explorer_bad_params_')
        try:
            out = os.path.join(root, 'trial')
            r = start('experiment_monitor', '_out:=%s' % out, '_duration:=0')
            self.assertNotEqual(r.returncode, 0, r.stderr)
            self.assertIn('~duration: must be > 0, got 0.0', r.stderr)
            self.assertFalse(os.path.exists(out), 'a refused trial left %s' % out)
        finally:
            shutil.rmtree(root, ignore_errors=True)


if __name__ == '__main__':
    rostest.rosrun('uav_explorer', 'bad_params', BadParamsCheck)
