#!/usr/bin/env python3
"""rostest checker: a recorded trial replays in rviz as the coloured map.

A short trial records run.bag (experiment.launch record:=true, on a master of its own). Under an
Xvfb of our own, rviz with rviz/replay.rviz and no bag is screenshotted first: its render area
(found by rviz's background colour) must be (nearly) free of coloured pixels. Then replay.launch
plays the bag (on another master of its own) until rosbag's play node has finished and rviz has
caught up (the same scene in three screenshots 3 s apart), and the render area must show the
height-coloured map: more than ~min_fraction coloured pixels, over at least ~min_hues hues
(octomap_server's rainbow; frontiers, plan and trail are one colour each). Every process group
this checker starts is stopped by it; the screenshots stay in the temp dir (and the replay one is
copied to $UAV_EXPLORER_SCREENSHOT if set).
"""
import os
import re
import select
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import rosbag
import rospkg
import rospy
import rostest

from uav_explorer.ros import screenshot
from uav_explorer.trial.processes import free_port

SCREEN = (1280, 800)
PLAY_DONE = re.compile(r'\[play-\d+\] process has (finished cleanly|died.*)')


def master_env(env, port):
    return dict(env, ROS_MASTER_URI='http://127.0.0.1:%d' % port)


class Group:
    """A command in a session (process group) of its own, its output in a log file."""

    def __init__(self, cmd, log, env, pass_fds=()):
        self.log = log
        self._out = open(log, 'w')
        self.proc = subprocess.Popen(cmd, env=env, stdout=self._out, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, start_new_session=True, pass_fds=pass_fds)

    def text(self):
        with open(self.log, errors='replace') as f:
            return f.read()

    def tail(self, n=3000):
        return '%s (end of %s):\n%s' % (self.proc.args[0], self.log, self.text()[-n:])

    def wait(self, timeout):
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, grace=40.0):
        """SIGINT to the group (roslaunch then ends its nodes itself), SIGTERM, SIGKILL."""
        for sig, wait in ((signal.SIGINT, grace), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
            if self.proc.poll() is not None:
                break
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                break
            self.wait(wait)
        self._out.close()


def poll(predicate, timeout, period=2.0):
    """predicate() until it returns something true or timeout [s] of wall time passes; its last value."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value or time.monotonic() > deadline:
            return value
        time.sleep(period)


class ReplayCheck(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp(prefix='uav_explorer_replay_')
        self.config = os.path.join(rospkg.RosPack().get_path('uav_explorer'), 'rviz', 'replay.rviz')

    def start(self, name, cmd, env, **kw):
        group = Group(cmd, os.path.join(self.root, name + '.log'), env, **kw)
        self.addCleanup(group.stop)
        return group

    def start_xvfb(self):
        r, w = os.pipe()
        xvfb = self.start('xvfb', ['Xvfb', '-displayfd', str(w), '-screen', '0', '%dx%dx24' % SCREEN,
                                   '-nolisten', 'tcp'], os.environ, pass_fds=(w,))
        os.close(w)
        # Xvfb writes the number, then a newline, once it accepts clients: read both before closing
        data, deadline = b'', time.monotonic() + 30.0
        while not data.endswith(b'\n') and select.select([r], [], [], max(0.0, deadline - time.monotonic()))[0]:
            chunk = os.read(r, 64)
            if not chunk:
                break
            data += chunk
        os.close(r)
        number = data.decode().strip()
        self.assertTrue(number.isdigit(), 'Xvfb did not start: ' + xvfb.tail())
        self.wait_for_client(':' + number, xvfb)
        return ':' + number

    def wait_for_client(self, display, xvfb, timeout=30.0):
        """Waits until a real X client (ImageMagick's import, one pixel) connects: rviz once failed
        with "could not connect to display" 0.2 s after -displayfd had answered."""
        path = os.path.join(self.root, 'probe.png')
        deadline = time.monotonic() + timeout
        while True:
            probe = subprocess.run(['import', '-window', 'root', '-crop', '1x1+0+0', path],
                                   env=dict(os.environ, DISPLAY=display), capture_output=True, text=True, timeout=30)
            if probe.returncode == 0:
                return
            self.assertLess(time.monotonic(), deadline, 'no X client could connect to %s within %.0f s: %s %s'
                            % (display, timeout, probe.stderr.strip(), xvfb.tail()))
            time.sleep(0.2)

    def grab(self, display, name):
        path = os.path.join(self.root, name)
        shot = subprocess.run(['import', '-window', 'root', path], env=dict(os.environ, DISPLAY=display),
                              capture_output=True, text=True, timeout=60)
        self.assertEqual(shot.returncode, 0, shot.stderr)
        return path

    def rendered(self, display, name):
        """The render area once rviz has drawn one of at least a third of the screen, else None."""
        region = screenshot.background_region(self.grab(display, name))
        if region is None or (region[2] - region[0]) * (region[3] - region[1]) < SCREEN[0] * SCREEN[1] / 3:
            return None
        return region

    def test_a_recorded_trial_replays_as_the_coloured_map(self):
        duration = float(rospy.get_param('~duration', 25.0))
        rate = float(rospy.get_param('~rate', 2.0))
        start = float(rospy.get_param('~start', 0.0))
        min_fraction = float(rospy.get_param('~min_fraction', 0.005))
        max_control = float(rospy.get_param('~max_control_fraction', 0.0005))
        min_hues = int(rospy.get_param('~min_hues', 4))
        ns = rospy.get_param('~ns', '')   # the trial and its replay under a namespace, as a ROS user runs two
        prefix = '/%s/' % ns if ns else '/'

        # 1. a short trial with run.bag, or a bag given (to screenshot a recorded trial of one's own)
        out = os.path.join(self.root, 'trial')
        bag_path = rospy.get_param('~bag', '')
        if not bag_path:
            port = free_port()
            trial = self.start('trial', ['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch',
                                         'out:=' + out, 'duration:=%g' % duration, 'record:=true', 'ns:=' + ns],
                               master_env(os.environ, port))
            self.assertIsNotNone(trial.wait(20 * duration + 120), 'the trial did not end: ' + trial.tail())
            bag_path = os.path.join(out, 'run.bag')
            self.assertTrue(os.path.isfile(bag_path), trial.tail())
        with rosbag.Bag(bag_path) as bag:
            topics = bag.get_type_and_topic_info().topics
            length = bag.get_end_time() - bag.get_start_time()
        # a bag of one's own from before resolved names were recorded has the bare name
        map_topic = next((t for t in (prefix + 'occupied_cells_vis_array', 'occupied_cells_vis_array') if t in topics),
                         None)
        self.assertIsNotNone(map_topic, 'the bag holds no map: %s' % sorted(topics))
        if not rospy.get_param('~bag', ''):
            # as every bag tool shows them: resolved names; no cloud (replay.launch rebuilds it)
            self.assertEqual([t for t in topics if not t.startswith('/')], [], sorted(topics))
            self.assertNotIn(prefix + 'cloud', topics)
            self.assertIn(prefix + 'scan', topics)
        rospy.loginfo('check_replay: %s: %.1f s, %d map messages', bag_path, length,
                      topics[map_topic].message_count)

        display = self.start_xvfb()
        gui_env = dict(os.environ, DISPLAY=display)

        # 2. control: the same rviz config with nothing playing
        port = free_port()
        core = self.start('control_core', ['roscore', '-p', str(port)], master_env(gui_env, port))
        t0 = time.monotonic()
        viewer = self.start('control_rviz', ['rviz', '-d', self.config], master_env(gui_env, port))
        region = poll(lambda: self.rendered(display, 'control.png'), 180.0)
        self.assertIsNotNone(region, 'rviz drew no render area in 180 s: ' + viewer.tail())
        startup = time.monotonic() - t0
        time.sleep(3.0)  # a few more frames: the grid and anything else the config draws unprompted
        control = self.grab(display, 'control.png')
        control_fraction = screenshot.coloured_fraction(control, region)
        viewer.stop()
        core.stop()

        # 3. the replay; rosbag waits (delay) until rviz, as slow to start as it just was, subscribes
        delay = 2.0 * startup + 2.0
        port = free_port()
        replay = self.start('replay', ['roslaunch', '-p', str(port), 'uav_explorer', 'replay.launch',
                                       'bag:=' + bag_path, 'rate:=%g' % rate, 'delay:=%.1f' % delay,
                                       'start:=%g' % start, 'ns:=' + ns],
                            master_env(gui_env, port))
        done = poll(lambda: PLAY_DONE.search(replay.text()) or replay.proc.poll() is not None,
                    delay + 10.0 * max(0.0, length - start) / rate + 120.0, period=1.0)
        self.assertTrue(hasattr(done, 'group') and done.group(1) == 'finished cleanly',
                        'rosbag play did not get through the bag: ' + replay.tail())

        # rviz may lag behind a fast replay: wait until it draws the same scene three times (a stall
        # while it works through its queues draws nothing new for a moment, not for ~6 s)
        shots, still = [], []

        def settled_map():
            shots.append(self.grab(display, 'replay_%d.png' % (len(shots) % 2)))
            if len(shots) < 2:
                return None
            still.append(screenshot.changed_fraction(shots[-2], shots[-1], region) < 0.001)
            fraction = screenshot.coloured_fraction(shots[-1], region)
            hues = int((screenshot.hue_shares(shots[-1], region) >= min_fraction / 4).sum())
            return all(still[-2:]) and len(still) >= 2 and fraction > min_fraction and hues >= min_hues

        settled = poll(settled_map, 90.0, period=3.0)
        shot = os.path.join(self.root, 'replay.png')
        os.replace(shots[-1], shot)
        fraction = screenshot.coloured_fraction(shot, region)
        shares = screenshot.hue_shares(shot, region)
        replay.stop()

        msg = ('check_replay: render area %s; coloured fraction without the bag %.5f, after the replay %.5f '
               '(hue shares %s, %s after %d screenshots); rviz took %.1f s to draw, rosbag play waited %.1f s; '
               'screenshots %s and %s'
               % (region, control_fraction, fraction, shares.round(4).tolist(),
                  'settled' if settled else 'NOT settled', len(shots), startup, delay, control, shot))
        print(msg)
        rospy.loginfo(msg)
        target = os.environ.get('UAV_EXPLORER_SCREENSHOT')
        if target:
            shutil.copy(shot, target)
            print('check_replay: screenshot copied to %s' % target)

        self.assertLessEqual(control_fraction, max_control,
                             'rviz shows coloured pixels with no bag playing: ' + control)
        self.assertGreater(fraction, min_fraction, 'the replay shows too little colour: %s\n%s'
                           % (shot, replay.tail()))
        self.assertGreaterEqual(int((shares >= min_fraction / 4).sum()), min_hues,
                                'the colours are not the height-coloured map: %s' % shot)
        self.assertTrue(settled, 'rviz kept changing the scene 90 s after the bag ended: %s' % shot)
        # passed: the recorded bag (tens of MB) goes; the screenshots and logs stay for a look
        shutil.rmtree(out, ignore_errors=True)


if __name__ == '__main__':
    rospy.init_node('check_replay')
    rostest.rosrun('uav_explorer', 'check_replay', ReplayCheck)
