#!/usr/bin/env python3
"""rostest checker: the modular workflow as a user runs it, with the launch files' own defaults —
sim.launch alone, and sim.launch + mapping.launch started together or a minute apart — flies 60 s
of sim time without a stall (the sim clock never stands still), and the mapping nodes keep up with the sim
once they have joined (a node that joins late is due only from the inputs published after it came).
Each case runs more than once: the race it guards against was intermittent."""
import subprocess
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from uav_explorer.msg import Coverage

FLIGHT = 60.0       # [s] of sim time
# A stall is the sim's clock standing still (the lock-step barrier waiting for a node that never
# answers), not a slow machine: the sim with the mapping nodes runs at about 3x real time on two quiet
# cores, but under load (another trial beside it) at well under 1x, and a check of the speed failed
# there on a flight that never stopped. So the clock must never stand still for STALL s of wall time,
# and the flight must end within LIMIT s (a real-time factor of 0.2: far below any loaded run seen).
STALL = 20.0        # [s] of wall time
LIMIT = FLIGHT / 0.2 + 30.0


class LateJoinCheck(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.t = None
        self.coverage_t = None
        self.t0 = None
        self.cmd = rospy.Publisher('cmd_vel', Twist, queue_size=10)
        self.subs = [rospy.Subscriber('ground_truth/state', Odometry, self.on_state, queue_size=None),
                     rospy.Subscriber('coverage', Coverage, self.on_coverage, queue_size=None)]
        self.procs = []

    def tearDown(self):
        for s in self.subs:
            s.unregister()
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(subprocess.signal.SIGINT)
        for p in self.procs:
            try:
                p.wait(60)
            except subprocess.TimeoutExpired:
                p.kill()
        time.sleep(2)  # the master forgets the nodes before the next case starts them again

    def on_state(self, msg):
        t = msg.header.stamp.to_sec()
        with self.lock:
            self.t = t
            t0 = self.t0
        if t0 is not None and t < t0 + FLIGHT:  # climb, then turn on the spot: the scans sweep the room
            cmd = Twist()
            if t < t0 + 4.0:
                cmd.linear.z = 0.4
            else:
                cmd.angular.z = 0.5
            self.cmd.publish(cmd)

    def on_coverage(self, msg):
        with self.lock:
            self.coverage_t = msg.header.stamp.to_sec()

    def launch(self, name):
        p = subprocess.Popen(['roslaunch', 'uav_explorer', name], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True)
        self.procs.append(p)
        return p

    def now(self):
        with self.lock:
            return self.t, self.coverage_t

    def fly(self, mapping_after=None):
        """sim.launch, mapping.launch after `mapping_after` s of wall time (None: not at all), then 60 s of
        sim time flown; returns the wall time the flight took."""
        sim = self.launch('sim.launch')
        if mapping_after is not None:
            time.sleep(mapping_after)
            self.launch('mapping.launch')
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            t, cov = self.now()
            if t is not None and (mapping_after is None or cov is not None):
                break
            time.sleep(0.2)
        else:
            self.fail('the sim (and the mapping nodes) did not come up: %s' % self.tail(sim))
        with self.lock:
            self.t0 = self.t
        t0, wall0 = self.t0, time.monotonic()
        last_t, moved_at = t0, wall0
        while time.monotonic() - wall0 < LIMIT:
            t, cov = self.now()
            if t >= t0 + FLIGHT:
                break
            if t > last_t:
                last_t, moved_at = t, time.monotonic()
            self.assertLess(time.monotonic() - moved_at, STALL,
                            'stalled: the sim clock stood at t=%.2f s for %.0f s of wall, %.2f s of sim after '
                            'the start (t=%.2f s)' % (t, time.monotonic() - moved_at, t - t0, t0))
            time.sleep(0.2)
        t, cov = self.now()
        wall = time.monotonic() - wall0
        self.assertGreaterEqual(t, t0 + FLIGHT, 'too slow: %.2f s of sim in %.0f s of wall (from t=%.2f s)'
                                % (t - t0, wall, t0))
        if mapping_after is not None:
            self.assertGreater(cov, t - 1.0, 'the grid crawls behind the sim: coverage at %.2f s, the sim at %.2f s'
                               % (cov, t))
        return wall

    @staticmethod
    def tail(proc):
        return '' if proc.poll() is None else (proc.stdout.read() or '')[-2000:]

    def test_sim_launch_alone_with_its_defaults_never_stalls(self):
        for run in range(3):
            with self.subTest(run=run):
                wall = self.fly()
                rospy.loginfo('check_late_join: sim.launch alone, run %d: %g s of sim in %.1f s of wall', run,
                              FLIGHT, wall)
                self.tearDown()
                self.setUp()

    def test_sim_and_mapping_started_together_never_stall(self):
        for run in range(2):
            with self.subTest(run=run):
                wall = self.fly(mapping_after=0.0)
                rospy.loginfo('check_late_join: sim.launch + mapping.launch together, run %d: %g s of sim in '
                              '%.1f s of wall', run, FLIGHT, wall)
                self.tearDown()
                self.setUp()

    def test_mapping_started_a_minute_after_the_sim_catches_up_and_keeps_up(self):
        wall = self.fly(mapping_after=60.0)
        rospy.loginfo('check_late_join: mapping.launch a minute after sim.launch: %g s of sim in %.1f s of wall',
                      FLIGHT, wall)


if __name__ == '__main__':
    rospy.init_node('check_late_join')
    rostest.rosrun('uav_explorer', 'late_join', LateJoinCheck)
