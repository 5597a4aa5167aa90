"""The `experiment_monitor` node: records a trial and ends it at `duration` of sim time."""
import json
import os
import platform
import threading
import time

import numpy as np
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import UInt32

from uav_explorer import conversions, scoring, trial
from uav_explorer.msg import Collision, Coverage, Processed
from uav_explorer.nodes.common import fatal, load_world_or_exit
from uav_explorer.srv import SaveMap


class ExperimentMonitor:
    """Writes the trial directory (summary.json, coverage.csv, map.bt) and stops the trial.

    It is `required` in experiment.launch: when it exits, roslaunch ends every node. At sim time
    `~duration` (when octomap_server has acknowledged every scan up to it) it asks octomap_server
    to save map.bt, scores that file against the world's true surfaces, writes the files
    atomically and exits. A trial that cannot finish (no progress of sim time for
    ~stall_timeout wall seconds, a failed save, Ctrl-C) writes summary.json with status "failed"
    and the reason — never a half file.

    ROS Parameters:
        ~out (str): the trial directory. ~overwrite (bool): replace a complete trial (false).
        ~duration (float): [s] sim time (570). ~world, ~strategy, ~seed: recorded in the summary.
        ~tol (float): [m] scoring tolerance (0.10). ~density (float): [1/m²] surface samples (400).
        ~stall_timeout (float): [s] wall time without sim progress before the trial fails (120).

    Subscribed Topics:
        coverage (uav_explorer/Coverage); collisions (uav_explorer/Collision);
        ground_truth/state (nav_msgs/Odometry); octomap_point_cloud_centers (sensor_msgs/PointCloud2);
        replans (std_msgs/UInt32); processed (uav_explorer/Processed).

    Services Called:
        octomap_server/save_map (uav_explorer/SaveMap).
    """

    def __init__(self):
        p = lambda name, default: rospy.get_param('~' + name, default)  # noqa: E731
        self.world = load_world_or_exit()
        self.out = os.path.abspath(os.path.expanduser(p('out', 'results/trial')))
        self.duration = float(p('duration', 570.0))
        self.end_ns = int(round(self.duration * 1e9))
        self.info = {'world': self.world.name, 'world_file': self.world.path, 'strategy': p('strategy', ''),
                     'seed': int(p('seed', 0)), 'duration': self.duration, 'versions': versions()}
        self.stall_timeout = float(p('stall_timeout', 120.0))
        try:
            trial.prepare(self.out, bool(p('overwrite', False)))
        except (trial.TrialExists, OSError) as e:
            fatal('out: %s' % e)
        self.scorer = scoring.Scorer(self.world, density=float(p('density', 400.0)), tol=float(p('tol', 0.10)))
        self.lock = threading.Lock()
        self.rows = []
        self.scores = {'surface_completeness': 0.0, 'target_completeness': 0.0, 'surface_accuracy': 0.0,
                       'occupied_voxels': 0}
        self.collisions = 0
        self.collision_events = []
        self.replans = 0
        self.path_length = 0.0
        self.last_pos = None
        self.octomap_stamp = 0
        self.wall_start = None
        self.last_progress = (0, time.monotonic())
        self.finished = False
        rospy.Subscriber('coverage', Coverage, self.on_coverage, queue_size=None)
        rospy.Subscriber('collisions', Collision, self.on_collision, queue_size=None)
        rospy.Subscriber('ground_truth/state', Odometry, self.on_state, queue_size=None)
        rospy.Subscriber('octomap_point_cloud_centers', PointCloud2, self.on_centers, queue_size=None)
        rospy.Subscriber('replans', UInt32, self.on_replans, queue_size=None)
        rospy.Subscriber('processed', Processed, self.on_processed, queue_size=None)
        rospy.on_shutdown(self.on_shutdown)

    def on_state(self, msg):
        pos = conversions.odometry_position(msg)
        with self.lock:
            if self.wall_start is None and msg.header.stamp.to_nsec() > 0:
                self.wall_start = time.monotonic()
            if self.last_pos is not None:
                self.path_length += float(np.linalg.norm(pos - self.last_pos))
            self.last_pos = pos

    def on_collision(self, msg):
        with self.lock:
            self.collisions = max(self.collisions, msg.count)
            self.collision_events.append({'t': msg.header.stamp.to_sec(), 'other': msg.other,
                                          'position': [round(v, 3) for v in (msg.position.x, msg.position.y,
                                                                             msg.position.z)]})

    def on_replans(self, msg):
        with self.lock:
            self.replans = msg.data

    def on_centers(self, msg):
        centers, _ = conversions.cloud_arrays(msg)
        s = self.scorer.score(centers)
        with self.lock:
            self.scores = s

    def on_processed(self, msg):
        if msg.node == 'octomap_server':
            with self.lock:
                self.octomap_stamp = max(self.octomap_stamp, conversions.stamp_ns(msg.stamp))

    def on_coverage(self, msg):
        ns = conversions.stamp_ns(msg.header.stamp)
        with self.lock:
            self.last_progress = (ns, time.monotonic())
            row = {'t': ns * 1e-9, 'mesh_coverage': msg.mesh_coverage, 'cell_coverage': msg.cell_coverage,
                   'collisions': self.collisions, 'path_length_m': self.path_length, 'replans': self.replans}
            row.update({k: self.scores.get(k) for k in ('surface_completeness', 'target_completeness',
                                                         'surface_accuracy', 'occupied_voxels')})
            self.rows.append(row)

    def run(self):
        """Waits for the end of the trial (or a stall), then writes the results and exits."""
        while not rospy.is_shutdown():
            with self.lock:
                done = self.octomap_stamp >= self.end_ns and self.rows and self.rows[-1]['t'] * 1e9 >= self.end_ns
                stalled = time.monotonic() - self.last_progress[1] > self.stall_timeout
            if done:
                self.finish()
                return
            if stalled:
                self.fail('no progress of sim time for %.0f s (stuck at t=%.2f s)'
                          % (self.stall_timeout, self.last_progress[0] * 1e-9))
                return
            time.sleep(0.1)

    def finish(self):
        wall = time.monotonic() - (self.wall_start or time.monotonic())
        path = os.path.join(self.out, 'map.bt')
        try:
            rospy.wait_for_service('octomap_server/save_map', 30)
            resp = rospy.ServiceProxy('octomap_server/save_map', SaveMap)(path)
        except (rospy.ROSException, rospy.ServiceException) as e:
            return self.fail('could not ask octomap_server to save the map: %s' % e)
        if not resp.success:
            return self.fail('octomap_server could not save the map: %s' % resp.message)
        final = scoring.score_bt(path, self.world, scorer=self.scorer)
        with self.lock:
            last = dict(self.rows[-1])
            last.update({k: final[k] for k in ('surface_completeness', 'target_completeness', 'surface_accuracy',
                                               'occupied_voxels')})
            self.rows[-1] = last
            metrics = dict(last, collisions=self.collisions, path_length_m=self.path_length, replans=self.replans,
                           wall_s=wall, rtf=self.duration / max(wall, 1e-9),
                           collision_events=list(self.collision_events))
            metrics.pop('t')
            rows = list(self.rows)
        self.write('ok', '', metrics, rows)
        rospy.signal_shutdown('trial complete')

    def fail(self, reason):
        rospy.logerr('experiment_monitor: trial failed: %s', reason)
        with self.lock:
            rows = list(self.rows)
            metrics = dict(rows[-1]) if rows else {}
            metrics.pop('t', None)
            metrics.update(collisions=self.collisions, path_length_m=self.path_length, replans=self.replans)
        self.write('failed', reason, metrics, rows)
        rospy.signal_shutdown('trial failed')

    def write(self, status, reason, metrics, rows):
        if self.finished:
            return
        self.finished = True
        summary = trial.summary(status, reason, self.info, metrics)
        trial.write_atomic(os.path.join(self.out, 'coverage.csv'), trial.csv_text(rows))
        trial.write_atomic(os.path.join(self.out, 'summary.json'), json.dumps(summary, indent=2) + '\n')
        rospy.loginfo('experiment_monitor: %s; results in %s', status, self.out)
        print('TRIAL %s %s' % (status.upper(), json.dumps(summary)), flush=True)

    def on_shutdown(self):
        if not self.finished:
            t = self.last_progress[0] * 1e-9
            self.fail('interrupted at t=%.2f s of %.0f s' % (t, self.duration))


def versions():
    from importlib import metadata
    out = {'python': platform.python_version()}
    for dist in ('numpy', 'scipy', 'pybullet', 'octomap-python', 'opencv-python-headless'):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    return out


def main():
    rospy.init_node('experiment_monitor')
    ExperimentMonitor().run()
