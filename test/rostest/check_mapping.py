#!/usr/bin/env python3
"""rostest checker for mapping.launch: climb and spin, save the map, read it back with bt2vrml
(an outside reader), >= 90 % of its occupied voxels within 0.15 m of a true surface, and
mesh_coverage grows; the map taken through octomap_server's octomap_binary / octomap_full services
and saved the way octomap_saver saves it reads back in Debian's octomap tools."""
import os
import re
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from scipy.spatial import cKDTree

from uav_explorer.evaluation import scoring

from uav_explorer.core import world
from octomap_msgs.msg import Octomap
from octomap_msgs.srv import BoundingBoxQuery, GetOctomap
from geometry_msgs.msg import Point
from uav_explorer.msg import Coverage
from uav_explorer.srv import SaveMap


def binary_nodes(data):
    """The nodes of an OcTree's binary stream (writeBinaryData: per inner node two bytes of 2-bit child
    states, pre-order; 3 = an inner child that follows), and the bytes it took."""
    count, pos = 1, 0

    def node(pos):
        nonlocal count
        states = [(byte >> (2 * k)) & 3 for byte in data[pos:pos + 2] for k in range(4)]
        pos += 2
        for state in states:
            count += state != 0
            if state == 3:
                pos = node(pos)
        return pos
    return count, node(0)


def full_nodes(data):
    """The nodes of an OcTree's full stream (writeData: per node its float log-odds and a byte of the
    children it has, pre-order), and the bytes it took."""
    count, pos = 0, 0

    def node(pos):
        nonlocal count
        count += 1
        children = data[pos + 4]
        pos += 5
        for k in range(8):
            if children >> k & 1:
                pos = node(pos)
        return pos
    return count, node(0)


def save_as_octomap_saver(msg, path):
    """What octomap_saver writes for a GetOctomap answer: the tree the message holds as a .bt (binary)
    or .ot (full) file, with OcTree's file header before the stream."""
    data = np.array(msg.data, dtype=np.int8).tobytes()
    nodes, used = (binary_nodes if msg.binary else full_nodes)(data)
    assert used == len(data), 'the stream holds %d bytes, its tree %d' % (len(data), used)
    head = '# Octomap OcTree %sfile\nid %s\nsize %d\nres %g\ndata\n' % ('binary ' if msg.binary else '', msg.id,
                                                                        nodes, msg.resolution)
    with open(path, 'wb') as f:
        f.write(head.encode() + data)


def vrml_voxels(path):
    """Centres of the voxels bt2vrml wrote (one `translation x y z` per occupied voxel)."""
    with open(path) as f:
        text = f.read()
    found = re.findall(r'translation\s+(-?[\d.eE+-]+)\s+(-?[\d.eE+-]+)\s+(-?[\d.eE+-]+)', text)
    return np.array(found, dtype=np.float64).reshape(-1, 3)


#: [m] the climb's height, then [s] of sim time spinning on the spot
CLIMB_TO, SPIN = 1.75, 12.0


class MappingCheck(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.t = 0.0
        self.spin_from = None   # sim time the climb reached CLIMB_TO
        self.coverage = []
        self.cmd = rospy.Publisher('cmd_vel', Twist, queue_size=10)
        rospy.Subscriber('ground_truth/state', Odometry, self.on_state, queue_size=None)
        rospy.Subscriber('coverage', Coverage, self.on_coverage, queue_size=None)

    def on_state(self, msg):
        # the flight is keyed to the state, not to sim time: this node joins the running sim whenever
        # its start-up lets it (sim.launch's defaults do not wait for it), and a climb timed from t = 0
        # was cut short by a late join, leaving the map too little to grow by
        t = msg.header.stamp.to_sec()
        with self.lock:
            if self.spin_from is None and msg.pose.pose.position.z >= CLIMB_TO:
                self.spin_from = t
            spin_from = self.spin_from
            self.t = t
        cmd = Twist()
        if spin_from is None:
            cmd.linear.z = 0.4          # climb from the floor to ~1.8 m
        elif t < spin_from + SPIN:
            cmd.angular.z = 0.6         # spin on the spot
            cmd.linear.z = -0.05 if t < spin_from + SPIN / 2 else 0.05
        else:
            return
        self.cmd.publish(cmd)

    def on_coverage(self, msg):
        with self.lock:
            self.coverage.append((msg.header.stamp.to_sec(), msg.mesh_coverage))

    def wait_flight(self, wall_timeout):
        """Until the climb and the spin are done and 2 s of sim time more have passed."""
        end = time.monotonic() + wall_timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                if self.spin_from is not None and self.t >= self.spin_from + SPIN + 2.0:
                    return
            time.sleep(0.1)
        with self.lock:
            self.fail('the flight did not end in %d s of wall: sim time %.1f s, %s' % (
                wall_timeout, self.t, 'never at %.1f m' % CLIMB_TO if self.spin_from is None else
                'spinning since t=%.1f s' % self.spin_from))

    def test_the_map_octomap_saver_would_save_reads_back_in_debians_tools(self):
        self.wait_flight(240)
        folder = tempfile.mkdtemp(prefix='uav_explorer_octomap_msgs_')
        rospy.wait_for_service('octomap_binary', 30)
        binary = rospy.ServiceProxy('octomap_binary', GetOctomap)().map
        self.assertTrue(binary.binary)
        self.assertEqual((binary.id, binary.resolution), ('OcTree', 0.05))
        bt = os.path.join(folder, 'saved.bt')
        save_as_octomap_saver(binary, bt)
        subprocess.run(['bt2vrml', bt], check=True, capture_output=True, timeout=120)
        voxels = vrml_voxels(bt + '.wrl')
        self.assertGreater(len(voxels), 2000, 'bt2vrml read %d voxels' % len(voxels))
        samples = scoring.sample_surfaces(world.load_world(rospy.get_param('~world')), density=2500.0, seed=0)[0]
        self.assertGreaterEqual(float(np.mean(cKDTree(samples).query(voxels)[0] < 0.15)), 0.90)
        full = rospy.ServiceProxy('octomap_full', GetOctomap)().map
        self.assertFalse(full.binary)
        ot = os.path.join(folder, 'saved.ot')
        save_as_octomap_saver(full, ot)
        back = subprocess.run(['convert_octree', ot, os.path.join(folder, 'from_full.bt')], capture_output=True,
                              text=True, timeout=120)
        self.assertEqual(back.returncode, 0, back.stdout + back.stderr)
        # the latched topics a ROS user's rviz plugin subscribes to
        latched = rospy.wait_for_message('octomap_binary', Octomap, 30)
        self.assertTrue(latched.binary and len(latched.data) > 1000)
        self.assertFalse(rospy.wait_for_message('octomap_full', Octomap, 30).binary)
        rospy.wait_for_service('octomap_server/clear_bbx', 30)
        rospy.ServiceProxy('octomap_server/clear_bbx', BoundingBoxQuery)(min=Point(0, 0, 0), max=Point(10, 10, 5))
        cleared = rospy.ServiceProxy('octomap_binary', GetOctomap)().map
        save_as_octomap_saver(cleared, os.path.join(folder, 'cleared.bt'))
        subprocess.run(['bt2vrml', os.path.join(folder, 'cleared.bt')], check=True, capture_output=True, timeout=120)
        self.assertLess(len(vrml_voxels(os.path.join(folder, 'cleared.bt.wrl'))), len(voxels) // 10)

    def test_saved_map_is_on_true_surfaces_and_coverage_grows(self):
        self.wait_flight(240)
        folder = tempfile.mkdtemp(prefix='uav_explorer_mapping_')
        bt = os.path.join(folder, 'map.bt')
        rospy.wait_for_service('octomap_server/save_map', 30)
        save = rospy.ServiceProxy('octomap_server/save_map', SaveMap)
        bad = save(path=os.path.join(folder, 'no', 'such', 'dir', 'map.bt'))
        self.assertFalse(bad.success)
        self.assertIn('no such directory', bad.message)
        # asked for clouds the sim never sends, it waits ~save_timeout (3 s here), then says so
        late = save(path=os.path.join(folder, 'late.bt'), stamp=rospy.Time(100000))
        self.assertFalse(late.success)
        self.assertIn('clouds up to 100000.000 s were asked for', late.message)
        self.assertFalse(os.path.exists(os.path.join(folder, 'late.bt')))
        self.assertTrue(save(path=bt, stamp=rospy.Time(15)).success)  # inserted long ago: saved at once
        subprocess.run(['bt2vrml', bt], check=True, capture_output=True, timeout=120)
        wrl = bt + '.wrl'  # bt2vrml writes next to its input
        voxels = vrml_voxels(wrl)
        self.assertGreater(len(voxels), 2000, 'bt2vrml read %d voxels' % len(voxels))
        w = world.load_world(rospy.get_param('~world'))
        samples = scoring.sample_surfaces(w, density=2500.0, seed=0)[0]
        d, _ = cKDTree(samples).query(voxels)
        near = float(np.mean(d < 0.15))
        rospy.loginfo('check_mapping: %d voxels read by bt2vrml, %.1f %% within 0.15 m of a true surface',
                      len(voxels), 100 * near)
        self.assertGreaterEqual(near, 0.90)
        with self.lock:
            cov = list(self.coverage)
        self.assertGreater(len(cov), 10)
        # from the first row this node saw, on the floor before its climb (the quadrotor waits for it)
        self.assertGreater(cov[-1][1], cov[0][1] + 0.1, 'mesh_coverage %s at t=%.1f s -> %s'
                           % (cov[0][1], cov[0][0], cov[-1][1]))
        self.assertTrue(all(b >= a - 0.02 for (_, a), (_, b) in zip(cov, cov[1:])))


if __name__ == '__main__':
    rospy.init_node('check_mapping')
    rostest.rosrun('uav_explorer', 'check_mapping', MappingCheck)
