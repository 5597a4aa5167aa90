"""The `experiment_monitor` node: records a trial and ends it at `duration` of sim time."""
import bisect
import json
import os
import platform
import threading
import time

import numpy as np
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2

from uav_explorer import conversions, geometry, trial
from uav_explorer.msg import Collision, Counter, Coverage
from uav_explorer.nodes.common import Acknowledger, call_service, fatal, init_node, load_world_or_exit, read_params
from uav_explorer.params import Param, Spec, non_negative, positive
from uav_explorer.srv import SaveMap


# overview, reconstruction and scoring (matplotlib, trimesh, scipy: ~0.9 s to import) are imported
# where they are used, so that reading PARAMS (the trial command's argument check) stays quick

SCORES = ('surface_completeness', 'target_completeness', 'surface_accuracy', 'occupied_voxels')
#: the trail of overview.png keeps every 10th state (10 Hz)
TRAIL_EVERY = 10
#: [ns] of sim time between the targets' reconstruction scores in coverage.csv (0.2 Hz)
RECON_PERIOD = 5_000_000_000
#: coverage.csv's reconstruction columns <- the keys of reconstruction.scores
RECON_KEYS = {c: c[len('target_'):] for c in trial.RECON_COLUMNS}


PARAMS = Spec('experiment_monitor', [
    Param('out', str, 'the trial directory (relative: to ROS_HOME; experiment.launch makes it absolute)'),
    Param('overwrite', bool, 'replace a complete trial in ~out'),
    Param('duration', float, '[s] sim time of the trial', positive),
    Param('world', str, 'a world name or path: scored against, recorded in the summary'),
    Param('strategy', str, 'recorded in the summary'),
    Param('seed', int, 'recorded in the summary', non_negative),
    Param('nbv_params', str, "the YAML file loaded over nbv_planner's defaults ('': none): its parameters are "
          'recorded in the summary'),
    Param('tol', float, '[m] scoring tolerance (DESIGN.md section 5)', positive),
    Param('density', float, '[1/m^2] samples on the true surfaces', positive),
    Param('map_resolution', float, "[m] octomap_server's voxel edge (the grid of the map's centres)", positive),
    Param('recon_density', float, '[1/m^2] samples on the reconstruction and the true surfaces for its scores',
          positive),
    Param('stall_timeout', float, '[s] wall time without sim progress before the trial fails', positive),
    Param('service_timeout', float, '[s] wall time to wait for octomap_server/save_map to appear', positive),
    Param('save_timeout', float, "[s] wall time for save_map's answer (octomap_server waits up to its own "
          'save_timeout for the last clouds first)', positive),
    Param('progress_period', float, '[s] sim time between progress lines on the screen (0: none)', non_negative),
])


def cluttered_settings(get_param, strategy):
    """The settings of ``brake:=true`` (cluttered worlds) this trial ran with, for summary.json.

    Each is said only when on, so a summary of the paper's law (the default, as docs/reproduction was
    recorded) has none of them: the controller's brake (``brake_speed``, with the ``brake_decel`` its
    look-ahead assumed and ``brake_sideways`` when set), occupancy_grid's ``surface_reach`` and the
    strategy's ``visit_radius``.

    Args:
        get_param: ``rospy.get_param`` (name, default), names relative to the monitor's namespace.
        strategy (str): the trial's strategy: its block ``nbv_planner/<strategy>/`` is read.
    """
    said = {}
    brake = get_param('controller/brake_speed', 0.0)
    if brake:
        said['brake_speed'] = brake
        said['brake_decel'] = get_param('controller/brake_decel', 0.0)
        sideways = get_param('controller/brake_sideways', 0.0)
        if sideways:
            said['brake_sideways'] = sideways
    reach = get_param('occupancy_grid/surface_reach', 0.0)
    if reach:
        said['surface_reach'] = reach
    visit = get_param('nbv_planner/%s/visit_radius' % strategy, 0.0)
    if visit:
        said['visit_radius'] = visit
    return said


def variant_settings(path):
    """The nbv_planner parameters of an ``nbv_params:=`` file, for summary.json: ``{'nbv_params':
    {...}}``, or ``{}`` without one (so a summary of the defaults keeps its keys).

    Raises:
        ValueError: the file cannot be read or is not a YAML mapping (naming it).
    """
    if not path:
        return {}
    import yaml
    try:
        with open(path) as f:
            tree = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ValueError('~nbv_params: cannot read %s: %s' % (path, ' '.join(str(e).split())))
    if not isinstance(tree, dict):
        raise ValueError('~nbv_params: %s is not a mapping of parameters' % path)
    return {'nbv_params': tree}


class ExperimentMonitor:
    """Writes the trial directory (summary.json, coverage.csv, map.bt, overview.png, reconstruction.ply,
    targets/<name>.ply) and stops the trial.

    It is `required` in experiment.launch: when it exits, roslaunch ends every node. At sim time
    `~duration` (when occupancy_grid's coverage has reached it) it asks octomap_server to save
    map.bt once every cloud up to that time is in, scores that file against the world's true surfaces, writes the files
    atomically and exits. A trial that cannot finish (no progress of sim time for
    ~stall_timeout wall seconds, a failed save, Ctrl-C) writes summary.json with status "failed"
    and the reason — never a half file.

    ROS Parameters: PARAMS above; the defaults are config/experiment_monitor.yaml's (README, "Parameters").

    Subscribed Topics:
        coverage (uav_explorer/Coverage); collisions (uav_explorer/Collision);
        ground_truth/state (nav_msgs/Odometry); octomap_point_cloud_centers (sensor_msgs/PointCloud2);
        replans (uav_explorer/Counter).

    Services Called:
        octomap_server/save_map (uav_explorer/SaveMap).
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.world = load_world_or_exit(P['world'])
        self.out = os.path.abspath(os.path.expanduser(P['out']))
        self.duration = P['duration']
        self.end_ns = int(round(self.duration * 1e9))
        self.info = {'world': self.world.name, 'world_file': self.world.path, 'strategy': P['strategy'],
                     'seed': P['seed'], 'duration': self.duration, 'versions': versions()}
        self.info.update(cluttered_settings(rospy.get_param, P['strategy']))
        try:
            self.info.update(variant_settings(P['nbv_params']))
        except ValueError as e:
            fatal(str(e))
        self.stall_timeout = P['stall_timeout']
        self.service_timeout = P['service_timeout']
        self.save_timeout = P['save_timeout']
        try:
            trial.prepare(self.out, P['overwrite'])
        except (trial.TrialExists, OSError) as e:
            fatal('out: %s' % e)
        from uav_explorer import reconstruction, scoring
        self.scorer = scoring.Scorer(self.world, density=P['density'], tol=P['tol'])
        self.truth = reconstruction.Truth(self.world, density=P['recon_density'])
        self.map_res = P['map_resolution']
        self.lock = threading.Lock()
        self.rows = []
        self.collisions = 0
        self.collision_events = []
        # (stamp ns, value) in arrival order, per source; rows take the newest value at or before
        # their own stamp when they are written, so coverage.csv does not depend on message timing
        self.series = {'path_length_m': [], 'collisions': [], 'replans': [], 'scores': [], 'recon': []}
        self.replans = 0
        self.path_length = 0.0
        self.last_pos = None
        self.trail = []  # (3,) positions every TRAIL_EVERY-th state, for overview.png
        self.states = 0
        self.progress_period = int(round(P['progress_period'] * 1e9))
        self.next_progress = self.progress_period
        self.wall_start = None
        self.last_progress = (0, time.monotonic())
        self.finished = False
        subs = [rospy.Subscriber('coverage', Coverage, self.on_coverage, queue_size=None),
                rospy.Subscriber('collisions', Collision, self.on_collision, queue_size=None),
                rospy.Subscriber('ground_truth/state', Odometry, self.on_state, queue_size=None),
                rospy.Subscriber('octomap_point_cloud_centers', PointCloud2, self.on_centers, queue_size=None),
                rospy.Subscriber('replans', Counter, self.on_replans, queue_size=None)]
        # Listed in the sim's ~wait_for only so that the sim starts after every subscription here is
        # connected (no early row is lost); unclocked, it never holds the sim back after that.
        Acknowledger(subs, clocked=False)
        rospy.on_shutdown(self.on_shutdown)

    def on_state(self, msg):
        pos = conversions.odometry_position(msg)
        ns = conversions.stamp_ns(msg.header.stamp)
        with self.lock:
            if self.wall_start is None and ns > 0:
                self.wall_start = time.monotonic()
            if self.last_pos is not None:
                self.path_length += geometry.step_length(self.last_pos, pos)  # the same on every CPU
            self.last_pos = pos
            self.series['path_length_m'].append((ns, self.path_length))
            if self.states % TRAIL_EVERY == 0:
                self.trail.append(pos)
            self.states += 1

    def on_collision(self, msg):
        with self.lock:
            self.collisions = max(self.collisions, msg.count)
            self.series['collisions'].append((conversions.stamp_ns(msg.header.stamp), msg.count))
            self.collision_events.append({'t': msg.header.stamp.to_sec(), 'other': msg.other,
                                          'position': [round(v, 3) for v in (msg.position.x, msg.position.y,
                                                                             msg.position.z)]})

    def on_replans(self, msg):
        with self.lock:
            self.replans = max(self.replans, msg.count)
            self.series['replans'].append((conversions.stamp_ns(msg.header.stamp), msg.count))

    def on_centers(self, msg):
        try:
            centers, _ = conversions.cloud_arrays(msg)
        except ValueError as e:
            rospy.logwarn_throttle(5.0, 'experiment_monitor: occupied_cells skipped: %s' % e)
            return
        ns = conversions.stamp_ns(msg.header.stamp)
        s = self.scorer.score(centers)
        recon = None
        if ns % RECON_PERIOD == 0 and self.truth.targets:
            from uav_explorer import reconstruction
            mean = reconstruction.mean_over_targets(
                reconstruction.score_targets(centers, self.map_res, self.truth, chamfer=False))
            recon = {c: mean[k] for c, k in RECON_KEYS.items()}
        with self.lock:
            self.series['scores'].append((ns, s))
            if recon is not None:
                self.series['recon'].append((ns, recon))

    def on_coverage(self, msg):
        ns = conversions.stamp_ns(msg.header.stamp)
        with self.lock:
            self.last_progress = (ns, time.monotonic())
            self.rows.append({'t': ns * 1e-9, 'ns': ns, 'mesh_coverage': msg.mesh_coverage,
                              'cell_coverage': msg.cell_coverage})
            if self.progress_period > 0 and ns >= self.next_progress:
                self.next_progress = ns - ns % self.progress_period + self.progress_period
                self.say_progress(ns, msg.mesh_coverage)

    def say_progress(self, ns, mesh):
        """One line of progress (call locked): sim time, RTF, coverage, target completeness, ETA."""
        wall = time.monotonic() - (self.wall_start or time.monotonic())
        rtf = ns * 1e-9 / wall if wall > 0 else float('nan')
        scores = self.series['scores'][-1][1] if self.series['scores'] else {}
        target = scores.get('target_completeness')
        eta = (self.end_ns - ns) * 1e-9 / rtf if rtf > 0 else float('nan')
        rospy.loginfo('progress: t=%.0f/%.0f s sim, RTF %.1fx, mesh_coverage %.3f, target_completeness %s, '
                      'ETA %s', ns * 1e-9, self.duration, rtf, mesh, '-' if target is None else '%.3f' % target,
                      '%dm%02ds' % divmod(int(round(eta)), 60) if eta == eta else '?')

    def run(self):
        """Waits for the end of the trial (or a stall), then writes the results and exits."""
        while not rospy.is_shutdown():
            with self.lock:
                # occupancy_grid has covered the whole trial; octomap_server (which may lag) is
                # waited for by save_map itself
                done = self.rows and self.rows[-1]['ns'] >= self.end_ns
                stalled = time.monotonic() - self.last_progress[1] > self.stall_timeout
            if done:
                self.finish()
                return
            if stalled:
                self.fail('no progress of sim time for %.0f s (stuck at t=%.2f s)'
                          % (self.stall_timeout, self.last_progress[0] * 1e-9))
                return
            time.sleep(0.1)

    def path_length_at_end(self):
        """[m] the path length over the states stamped up to `duration`. This node is not clocked,
        so the sim's last states may still be on their way when the coverage has reached the end:
        it waits for them (up to ~service_timeout of wall time) rather than take the running sum of
        whatever has arrived, which made the last bits of the summary's path_length_m depend on the
        machine's timing."""
        deadline = time.monotonic() + self.service_timeout
        while not rospy.is_shutdown():
            with self.lock:
                series = self.series['path_length_m']
                arrived = bool(series) and series[-1][0] >= self.end_ns
                if arrived or time.monotonic() > deadline:
                    if not arrived:
                        rospy.logwarn('experiment_monitor: the state at t=%.2f s did not come; path length '
                                      'up to the last one', self.duration)
                    i = bisect.bisect_right([ns for ns, _ in series], self.end_ns)
                    return series[i - 1][1] if i else 0.0
            time.sleep(0.01)
        return self.path_length

    def finish(self):
        wall = time.monotonic() - (self.wall_start or time.monotonic())
        path = os.path.join(self.out, 'map.bt')
        try:
            rospy.wait_for_service('octomap_server/save_map', self.service_timeout)
            resp = call_service(rospy.ServiceProxy('octomap_server/save_map', SaveMap), self.save_timeout, path,
                                conversions.to_stamp(self.end_ns))
        except (rospy.ROSException, rospy.ServiceException) as e:
            return self.fail('could not ask octomap_server to save the map: %s' % e)
        if not resp.success:
            full = trial.DISK_FULL if resp.message.startswith(trial.DISK_FULL) else ''
            return self.fail('%soctomap_server could not save the map: %s' % (full, resp.message[len(full):]))
        from uav_explorer import scoring
        try:
            centers = scoring.occupied_centers(scoring.read_tree(path))
        except (OSError, ValueError) as e:
            return self.fail('the saved map cannot be read back: %s' % e)
        final = self.scorer.score(centers)
        path_length = self.path_length_at_end()
        recon = self.write_reconstruction(centers)
        with self.lock:
            rows = self.filled_rows()
            last = rows[-1]
            last.update({k: final[k] for k in SCORES})
            if recon['targets']:
                from uav_explorer import reconstruction
                mean = reconstruction.mean_over_targets(recon['targets'])
                last.update({c: mean[k] for c, k in RECON_KEYS.items()})
            metrics = dict(last, collisions=self.collisions, path_length_m=path_length, replans=self.replans,
                           wall_s=wall, rtf=self.duration / max(wall, 1e-9),
                           collision_events=list(self.collision_events), reconstruction=recon)
            metrics.pop('t')
            trail = np.array(self.trail).reshape(-1, 3)
        self.write_overview(centers, trail, rows)
        self.write('ok', '', metrics, rows)
        rospy.signal_shutdown('trial complete')

    def write_reconstruction(self, centers):
        """reconstruction.ply (the mesh of the saved map), targets/<name>.ply (its part at each target)
        and their Tanks-and-Temples scores for summary.json. A mesh that cannot be written is logged
        and scored anyway; the scores are results, the files are for viewing."""
        from uav_explorer import reconstruction
        mesh = reconstruction.mesh_from_voxels(centers, self.map_res)
        out = {'world': reconstruction.scores(reconstruction.sample(mesh, self.truth.density), self.truth.points),
               'targets': {}, 'faces': int(len(mesh.faces))}
        files = [('reconstruction.ply', mesh)]
        for name, (lo, hi, pts) in self.truth.targets.items():
            part = reconstruction.crop(mesh, lo, hi)
            out['targets'][name] = reconstruction.scores(reconstruction.sample(part, self.truth.density), pts,
                                                         truth_tree=self.truth.tree(name))
            files.append((os.path.join('targets', name + '.ply'), part))
        try:
            for rel, m in files:
                os.makedirs(os.path.dirname(os.path.join(self.out, rel)), exist_ok=True)
                trial.write_atomic(os.path.join(self.out, rel), reconstruction.ply_bytes(m))
        except (OSError, ValueError) as e:
            rospy.logwarn('experiment_monitor: the reconstruction mesh was not written: %s', e)
        return out

    def write_overview(self, centers, trail, rows):
        """overview.png: the map from above and the side, trail, targets, curves (a picture only: a
        failure to draw it is logged, never a failed trial)."""
        title = '%s, %s, seed %d' % (self.world.name, self.info['strategy'], self.info['seed'])
        try:
            from uav_explorer import overview
            png = overview.render(self.world, centers, trail, rows, title)
            trial.write_atomic(os.path.join(self.out, 'overview.png'), png)
        except (OSError, ValueError, RuntimeError) as e:
            rospy.logwarn('experiment_monitor: no overview.png: %s', e)

    def fail(self, reason):
        rospy.logerr('experiment_monitor: trial failed: %s', reason)
        with self.lock:
            rows = self.filled_rows()
            metrics = dict(rows[-1]) if rows else {}
            metrics.pop('t', None)
            metrics.update(collisions=self.collisions, path_length_m=self.path_length, replans=self.replans)
        self.write('failed', reason, metrics, rows)
        rospy.signal_shutdown('trial failed')

    def filled_rows(self):
        """The coverage rows with every other column taken at the row's own stamp (call locked)."""
        stamps = {k: [t for t, _ in v] for k, v in self.series.items()}
        out = []
        for row in self.rows:
            r = {'t': row['t'], 'mesh_coverage': row['mesh_coverage'], 'cell_coverage': row['cell_coverage']}
            for key, default in (('path_length_m', 0.0), ('collisions', 0), ('replans', 0), ('scores', None),
                                 ('recon', None)):
                i = bisect.bisect_right(stamps[key], row['ns'])
                value = self.series[key][i - 1][1] if i else default
                if key == 'scores':
                    r.update({k: (value or {}).get(k, 0.0) for k in SCORES})
                elif key == 'recon':
                    r.update(value or {})  # blank until the first (and in a world without targets)
                else:
                    r[key] = value
            out.append(r)
        return out

    def write(self, status, reason, metrics, rows):
        if self.finished:
            return
        self.finished = True
        summary = trial.summary(status, reason, self.info, metrics)
        try:
            trial.write_atomic(os.path.join(self.out, 'coverage.csv'), trial.csv_text(rows))
            trial.write_atomic(os.path.join(self.out, 'summary.json'), json.dumps(summary, indent=2) + '\n')
        except OSError as e:
            # the summary must not say ok without its curve: a failed one, if even that fits
            summary = trial.summary('failed', '%scannot write the results in %s: %s%s' % (
                trial.disk_full(e), self.out, e, ' (the trial had %s: %s)' % (status, reason)
                if reason else ''), self.info, metrics)
            status = 'failed'
            try:
                trial.write_atomic(os.path.join(self.out, 'summary.json'), json.dumps(summary, indent=2) + '\n')
            except OSError as e2:
                rospy.logfatal('experiment_monitor: no summary written: %s', e2)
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
    init_node('experiment_monitor')
    ExperimentMonitor().run()
