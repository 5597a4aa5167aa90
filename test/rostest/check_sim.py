#!/usr/bin/env python3
"""rostest checker for sim.launch: a cmd_vel climb moves the quadrotor up, and the cloud of the
hovering quadrotor lies on the true walls and duck (>= 95 % of hits within 0.1 m)."""
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from scipy.spatial import cKDTree
from sensor_msgs.msg import PointCloud2

from uav_explorer.ros import conversions

from uav_explorer.evaluation import scoring

from uav_explorer.core import world
class SimCheck(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.states, self.clouds = [], []
        self.climb_until = None
        self.cmd = rospy.Publisher('cmd_vel', Twist, queue_size=10)
        rospy.Subscriber('ground_truth/state', Odometry, self.on_state, queue_size=None)
        rospy.Subscriber('cloud', PointCloud2, self.on_cloud, queue_size=None)

    def on_state(self, msg):
        t = msg.header.stamp.to_sec()
        with self.lock:
            self.states.append((t, conversions.odometry_position(msg)))
            if self.climb_until is not None and t < self.climb_until:
                self.cmd.publish(_up())

    def on_cloud(self, msg):
        with self.lock:
            self.clouds.append((msg.header.stamp.to_sec(), *conversions.cloud_arrays(msg)))

    def wait_until(self, predicate, wall_timeout, what):
        end = time.monotonic() + wall_timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return
            time.sleep(0.05)
        self.fail('timed out waiting for %s' % what)

    def test_climb_then_cloud_on_true_surfaces(self):
        self.wait_until(lambda: len(self.states) > 5, 30, 'ground_truth/state')
        with self.lock:
            t0, p0 = self.states[-1]
            self.climb_until = t0 + 3.0
        self.wait_until(lambda: self.states[-1][0] > t0 + 4.5, 60, 'the climb')
        with self.lock:
            z = self.states[-1][1][2]
        self.assertGreater(z - p0[2], 1.0, 'a 3 s climb at 0.5 m/s should raise the quadrotor > 1 m')
        with self.lock:
            t_hover = self.states[-1][0]
        self.wait_until(lambda: self.clouds and self.clouds[-1][0] > t_hover + 2.0, 60, 'clouds while hovering')
        with self.lock:
            pts = np.vstack([c[1][c[2]] for c in self.clouds if c[0] > t_hover])
        self.assertGreater(len(pts), 20 * 1000)
        w = world.load_world(rospy.get_param('~world'))
        samples = scoring.sample_surfaces(w, density=2500.0, seed=0)[0]
        d, _ = cKDTree(samples).query(pts)
        near = float(np.mean(d < 0.1))
        rospy.loginfo('check_sim: %.2f %% of %d cloud points within 0.1 m of a true surface', 100 * near, len(pts))
        self.assertGreaterEqual(near, 0.95)


def _up():
    t = Twist()
    t.linear.z = 0.5
    return t


if __name__ == '__main__':
    rospy.init_node('check_sim')
    rostest.rosrun('uav_explorer', 'check_sim', SimCheck)
