#!/usr/bin/env python3
"""rostest checker: nothing injected into a trial gets into its results.

A trial of experiment.launch (sealed, its default) runs on a master of its own while an intruder
publishes into it: messages from a stranger that look right (a state, a command, a cloud, an
acknowledgement), and — with the sender's name forged, which ROS 1 cannot prevent — a state with NaN
and stamp 0, a zero stamp, a wall-clock stamp, an old stamp, a scan with a NaN angle, a NaN transform,
an old cloud and an acknowledgement from the future. The trial must end ok and byte-identical to the
same trial run undisturbed (by the in-process engine, which the equality tests hold to the graph), and
its summary must count each drop at the node that dropped it, by reason.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

DURATION = 20
#: [s] of sim time the intruder waits for before it publishes
INJECT_AT = 6.0
ARGS = {'world': 'single_target', 'strategy': 'frontier_random', 'seed': '0', 'duration': str(DURATION)}


def inject():
    """The intruder (run in a process of its own, on the trial's master)."""
    import rospy
    from geometry_msgs.msg import Point, Quaternion, Transform, TransformStamped, Twist, Vector3
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import LaserScan, PointCloud2
    from tf2_msgs.msg import TFMessage
    from uav_explorer.msg import Processed
    from uav_explorer.ros import conversions
    import numpy as np

    rospy.init_node('intruder', anonymous=True)
    while rospy.get_time() < INJECT_AT and not rospy.is_shutdown():
        time.sleep(0.05)
    now = rospy.get_rostime()
    nan = float('nan')

    def pub(topic, cls, forged=None):
        headers = {'callerid': forged} if forged else None
        return rospy.Publisher(topic, cls, queue_size=100, headers=headers)

    def odom(stamp_ns, x=1.0):
        m = Odometry()
        m.header = conversions.header(stamp_ns, 'world')
        m.child_frame_id = 'base_link'
        m.pose.pose.position = Point(x, 1.0, 1.0)
        m.pose.pose.orientation = Quaternion(0, 0, 0, 1)
        return m

    t = conversions.stamp_ns(now)
    cloud = conversions.cloud(t, 'world', np.array([[1.0, 1.0, 1.0], [2.0, 2.0, 1.0]]), np.ones(2, bool))
    old_cloud = conversions.cloud(t - 3 * 10 ** 9, 'world', np.array([[1.0, 1.0, 1.0]]), np.ones(1, bool))
    scan = LaserScan(header=conversions.header(t, 'laser0_frame'), angle_min=-1.0, angle_max=1.0,
                     angle_increment=nan, range_min=0.1, range_max=30.0, ranges=[1.0] * 3)
    tf = TFMessage([TransformStamped(header=conversions.header(t, 'world'), child_frame_id='base_link',
                                     transform=Transform(Vector3(nan, 0, 0), Quaternion(0, 0, 0, 1)))])
    plans = [
        # (topic, class, forged sender, subscribers to wait for, messages)
        ('ground_truth/state', Odometry, None, 2, [odom(t)]),
        ('cmd_vel', Twist, None, 1, [Twist(linear=Vector3(1.0, 0, 0))]),
        ('cloud', PointCloud2, None, 2, [cloud]),
        ('processed', Processed, None, 1, [Processed(node='controller', stamp=now)]),
        ('ground_truth/state', Odometry, '/sim', 2,
         [odom(0, nan), odom(0), odom(t + 1735000000 * 10 ** 9), odom(t - 3 * 10 ** 9)]),
        ('scan', LaserScan, '/sim', 1, [scan]),
        ('/tf', TFMessage, '/sim', 4, [tf]),
        ('cloud', PointCloud2, '/laser_to_cloud', 2, [old_cloud]),
        ('processed', Processed, '/controller', 1,
         [Processed(node='controller', stamp=conversions.to_stamp(t + 1000 * 10 ** 9))]),
    ]
    for topic, cls, forged, n, messages in plans:
        p = pub(topic, cls, forged)
        deadline = time.monotonic() + 20
        while p.get_num_connections() < n and time.monotonic() < deadline:
            time.sleep(0.05)
        for m in messages:
            p.publish(m)
        time.sleep(0.3)
        p.unregister()
    print('INJECTED', flush=True)


def launch(out, port, **args):
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    cmd = ['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch', 'out:=' + out]
    cmd += ['%s:=%s' % kv for kv in args.items()]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


class InputsCheck(unittest.TestCase):
    def test_injected_messages_are_dropped_and_the_trial_is_the_same(self):
        from uav_explorer.evaluation import trial_dir
        from uav_explorer.trial.processes import free_port
        root = tempfile.mkdtemp(prefix='uav_explorer_inputs_')
        port = free_port()
        trial = launch(os.path.join(root, 'injected'), port, **ARGS)
        env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
        intruder = None
        try:
            # the intruder needs the master up
            import rosgraph
            deadline = time.monotonic() + 120
            while not rosgraph.Master('/check', master_uri=env['ROS_MASTER_URI']).is_online():
                self.assertLess(time.monotonic(), deadline, 'no master')
                time.sleep(0.2)
            intruder = subprocess.Popen([sys.executable, os.path.abspath(__file__), '--inject'], env=env,
                                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            log, _ = trial.communicate(timeout=600)
            said, _ = intruder.communicate(timeout=60)
        finally:
            for p in (trial, intruder):
                if p is not None and p.poll() is None:
                    p.kill()
        self.assertEqual(trial.returncode, 0, log[-3000:])
        self.assertIn('INJECTED', said, said[-3000:])
        self.assertIn('dropped a message on ground_truth/state from /intruder', log)

        clean = os.path.join(root, 'clean')
        engine = subprocess.run([sys.executable, '-m', 'uav_explorer.trial.command', 'engine:=inproc', 'out:=' + clean]
                                + ['%s:=%s' % kv for kv in ARGS.items()], capture_output=True, text=True, timeout=600)
        self.assertEqual(engine.returncode, 0, engine.stdout[-2000:] + engine.stderr[-2000:])

        with open(os.path.join(root, 'injected', 'summary.json')) as f:
            summary = json.load(f)
        self.assertEqual(summary['status'], 'ok')
        self.assertTrue(all(math.isfinite(summary[k]) for k in ('path_length_m', 'mesh_coverage')))
        self.assertEqual(trial_dir.differences(os.path.join(root, 'injected'), clean, ignore=('inputs_dropped',)), [])
        dropped = summary['inputs_dropped']
        expect = {
            'controller': {'sender', 'not_finite', 'zero_stamp', 'future', 'old'},
            'experiment_monitor': {'sender', 'not_finite', 'zero_stamp', 'future', 'old'},
            'sim': {'sender', 'future'},
            'occupancy_grid': {'sender', 'old', 'not_finite'},
            'octomap_server': {'sender', 'old', 'not_finite'},
            'nbv_planner': {'not_finite'},
            'laser_to_cloud': {'not_finite'},
        }
        for node, reasons in expect.items():
            self.assertIn(node, dropped, dropped)
            self.assertLessEqual(reasons, set(dropped[node]), '%s dropped %s' % (node, dropped[node]))


if __name__ == '__main__':
    if sys.argv[1:2] == ['--inject']:
        inject()
        sys.exit(0)
    import rospy
    import rostest
    rospy.init_node('check_inputs')
    rostest.rosrun('uav_explorer', 'check_inputs', InputsCheck)
