"""The `experiment_monitor` component: the record of one trial and its files, ROS-free.

It takes the trial's time series as they come — coverage rows (each grid period), the quadrotor's
states, collisions, replans, the map's occupied voxels (each publish period) — and writes the trial
directory: ``summary.json``, ``coverage.csv``, ``map.bt`` (saved by the map's owner), ``overview.png``,
``reconstruction.ply`` and ``targets/<name>.ply``, each atomically. Every value of a row is taken at the
row's own stamp (the newest value at or before it), so coverage.csv does not depend on the order in
which the series arrived.
"""
import bisect
import os
import platform
import threading
import time

import numpy as np

from uav_explorer.core import files, geometry, machine
from uav_explorer.core.params import Param, Spec, non_negative, positive
from uav_explorer.evaluation import trial_dir

# overview, reconstruction and scoring (matplotlib, trimesh, scipy: ~0.9 s to import) are imported
# where they are used, so that reading PARAMS (the trial command's argument check) stays quick

SCORES = ('surface_completeness', 'target_completeness', 'surface_accuracy', 'occupied_voxels')
#: the trail of overview.png keeps every 10th state (10 Hz)
TRAIL_EVERY = 10
#: [ns] of sim time between the targets' reconstruction scores in coverage.csv (0.2 Hz)
RECON_PERIOD = 5_000_000_000
#: coverage.csv's reconstruction columns <- the keys of reconstruction.scores
RECON_KEYS = {c: c[len('target_'):] for c in trial_dir.RECON_COLUMNS}

PARAMS = Spec('experiment_monitor', [
    Param('out', str, 'the trial directory (relative: to ROS_HOME; experiment.launch makes it absolute)'),
    Param('overwrite', bool, 'replace a complete trial in ~out'),
    Param('duration', float, '[s] sim time of the trial', positive),
    Param('world', str, 'a world name or path: scored against, recorded in the summary'),
    Param('strategy', str, 'recorded in the summary'),
    Param('seed', int, 'recorded in the summary', non_negative),
    Param('brake', str, "the cluttered-world settings the trial runs with ('auto': the world's), recorded "
          'in the summary'),
    Param('nbv_params', str, "the YAML file loaded over nbv_planner's defaults ('': none): its parameters are "
          'recorded in the summary'),
    Param('tol', float, '[m] scoring tolerance (docs/design.md, "Metrics")', positive),
    Param('density', float, '[1/m^2] samples on the true surfaces', positive),
    Param('map_resolution', float, "[m] octomap_server's voxel edge (the grid of the map's centres)", positive),
    Param('recon_density', float, '[1/m^2] samples on the reconstruction and the true surfaces for its scores',
          positive),
    Param('stall_timeout', float, '[s] wall time without sim progress before the trial fails', positive),
    Param('service_timeout', float, '[s] wall time to wait for octomap_server/save_map to appear', positive),
    Param('save_timeout', float, "[s] wall time for save_map's answer (octomap_server waits up to its own "
          'save_timeout for the last clouds first)', positive),
    Param('progress_period', float, '[s] sim time between progress lines on the screen (0: none)', non_negative),
    Param('watch_period', float, "[s] wall time between two checks that the trial's nodes are alive (asked of "
          'the master: a dead one fails the trial, named, at the sim time it was found; 0: no checks)',
          non_negative),
])


def seconds(ns):
    """A stamp [ns] as float seconds, the way rospy's Time.to_sec computes them (secs + nsecs / 1e9)."""
    return float(ns // 1000000000) + float(ns % 1000000000) / 1e9


def unwritten(name, folder, error):
    """The reason of a trial whose file `name` could not be written (a full disk says so first)."""
    return '%scannot write %s in %s: %s' % (files.disk_full(error) if isinstance(error, OSError) else '', name,
                                          folder, error)


def cluttered_settings(get_param, strategy, world=None, brake='auto'):
    """The cluttered-world settings this trial ran with, for summary.json.

    Each is said only when on, so a summary of the paper's law (the paper's rooms, as docs/reproduction
    was recorded) has none of them: the controller's brake (``brake_speed``, with the ``brake_decel`` its
    look-ahead assumed and ``brake_sideways`` when set), occupancy_grid's ``surface_reach`` and
    ``known_below``, and the strategy's ``visit_radius``.

    Args:
        get_param: (name, default) -> value, names relative to the trial's namespace
            (``controller/brake_speed``); ``rospy.get_param`` in the graph. A value nobody set is the
            node's default for this world and `brake` (uav_explorer.components.config).
        strategy (str): the trial's strategy: its block ``nbv_planner/<strategy>/`` is read.
    """
    from uav_explorer.components import config, controller, nbv_planner, occupancy_grid
    specs = {'controller': controller.PARAMS, 'occupancy_grid': occupancy_grid.PARAMS,
             'nbv_planner': nbv_planner.PARAMS}
    cache = {}

    def get(node, name):
        if node not in cache:
            cache[node] = config.defaults(specs[node], world, brake)
        return get_param('%s/%s' % (node, name), cache[node].get(name, 0.0))
    said = {}
    speed = get('controller', 'brake_speed')
    if speed:
        said['brake_speed'] = speed
        said['brake_decel'] = get('controller', 'brake_decel')
        sideways = get('controller', 'brake_sideways')
        if sideways:
            said['brake_sideways'] = sideways
    reach = get('occupancy_grid', 'surface_reach')
    if reach:
        said['surface_reach'] = reach
    below = get('occupancy_grid', 'known_below')
    if below:
        said['known_below'] = below
    visit = get('nbv_planner', '%s/visit_radius' % strategy)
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


def versions():
    """summary.json's ``versions``: Python's and the packages' that a result depends on, and the kind of
    CPU (``cpu``: numpy's SIMD level on it), as two records agree to the last bit only on one kind."""
    from importlib import metadata
    out = {'python': platform.python_version()}
    for dist in ('numpy', 'scipy', 'pybullet', 'octomap-python', 'opencv-python-headless'):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    out['cpu'] = machine.cpu_kind()
    return out


class Recorder:
    """The record of one trial (thread-safe: the node's callbacks come on several threads).

    Args:
        P (dict): PARAMS' values. world (World). out (str): the trial directory, absolute.
        info (dict): what the summary says of the trial besides its metrics (world, strategy, seed, ...).
        say (callable): one line of progress text (the node logs it; ``trial`` reads it).
        extra (callable or None): () -> dict of more summary fields, asked when the summary is written
            (the engine's CPU per component).

    Raises (from the constructor):
        trial_dir.TrialExists, OSError: the directory holds a complete trial, or cannot be written.
    """

    def __init__(self, P, world, out, info, say=None, extra=None):
        self.world = world
        self.out = out
        self.duration = P['duration']
        self.end_ns = int(round(self.duration * 1e9))
        self.info = info
        self.say = say or (lambda text: None)
        self.extra = extra or (lambda: {})
        trial_dir.prepare(self.out, P['overwrite'])
        from uav_explorer.evaluation import reconstruction, scoring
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
        self.planning = []  # [s] the CPU time of each decision
        self.path_length = 0.0
        self.last_pos = None
        self.trail = []  # (3,) positions every TRAIL_EVERY-th state, for overview.png
        self.states = 0
        self.progress_period = int(round(P['progress_period'] * 1e9))
        self.next_progress = self.progress_period
        self.wall_start = None
        self.last_progress = (0, time.monotonic())
        self.finished = False

    # -- the series ------------------------------------------------------------------------------

    def on_state(self, ns, pos):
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

    def on_collision(self, ns, count, other, position):
        """A collision event: its stamp, the running count, the body touched, the contact point (3,)."""
        with self.lock:
            self.collisions = max(self.collisions, count)
            self.series['collisions'].append((ns, count))
            self.collision_events.append({'t': seconds(ns), 'other': other,
                                          'position': [round(v, 3) for v in position]})

    def on_replans(self, ns, count):
        with self.lock:
            self.replans = max(self.replans, count)
            self.series['replans'].append((ns, count))

    def on_decision(self, ns, seconds):
        with self.lock:
            self.planning.append(float(seconds))

    def planning_time(self):
        """The summary's planning figures: median and p95 [ms] of the decisions' CPU time, and how many (a
        machine's figure, like wall_s)."""
        t = np.array(self.planning, dtype=float) * 1e3
        if not t.size:
            return {'decisions': 0, 'median': None, 'p95': None}
        return {'decisions': int(t.size), 'median': round(float(np.median(t)), 3),
                'p95': round(float(np.percentile(t, 95)), 3)}

    def on_centers(self, ns, centers):
        """The map's occupied voxel centres (N, 3) of stamp ns: scored, and every RECON_PERIOD its
        reconstruction too."""
        s = self.scorer.score(centers)
        recon = None
        if ns % RECON_PERIOD == 0 and self.truth.targets:
            from uav_explorer.evaluation import reconstruction
            mean = reconstruction.mean_over_targets(
                reconstruction.score_targets(centers, self.map_res, self.truth, chamfer=False))
            recon = {c: mean[k] for c, k in RECON_KEYS.items()}
        with self.lock:
            self.series['scores'].append((ns, s))
            if recon is not None:
                self.series['recon'].append((ns, recon))

    def on_coverage(self, ns, mesh_coverage, cell_coverage):
        with self.lock:
            self.last_progress = (ns, time.monotonic())
            self.rows.append({'t': ns * 1e-9, 'ns': ns, 'mesh_coverage': mesh_coverage,
                              'cell_coverage': cell_coverage})
            if self.progress_period > 0 and ns >= self.next_progress:
                self.next_progress = ns - ns % self.progress_period + self.progress_period
                self.say(self.progress(ns, mesh_coverage))

    def progress(self, ns, mesh):
        """One line of progress (call locked): sim time, RTF, coverage, target completeness, ETA."""
        wall = time.monotonic() - (self.wall_start or time.monotonic())
        rtf = ns * 1e-9 / wall if wall > 0 else float('nan')
        scores = self.series['scores'][-1][1] if self.series['scores'] else {}
        target = scores.get('target_completeness')
        eta = (self.end_ns - ns) * 1e-9 / rtf if rtf > 0 else float('nan')
        return ('progress: t=%.0f/%.0f s sim, RTF %.1fx, mesh_coverage %.3f, target_completeness %s, ETA %s'
                % (ns * 1e-9, self.duration, rtf, mesh, '-' if target is None else '%.3f' % target,
                   '%dm%02ds' % divmod(int(round(eta)), 60) if eta == eta else '?'))

    # -- the end ---------------------------------------------------------------------------------

    def covered_to_end(self):
        """Whether the coverage rows have reached the trial's duration (the grid has seen it all)."""
        with self.lock:
            return bool(self.rows) and self.rows[-1]['ns'] >= self.end_ns

    def states_to_end(self):
        """Whether the state at the trial's duration has come."""
        with self.lock:
            series = self.series['path_length_m']
            return bool(series) and series[-1][0] >= self.end_ns

    def path_length_at_end(self):
        """[m] the path length over the states stamped up to `duration` (not the running sum of what
        has arrived, which would make the last bits depend on the timing)."""
        with self.lock:
            series = self.series['path_length_m']
            i = bisect.bisect_right([ns for ns, _ in series], self.end_ns)
            return series[i - 1][1] if i else 0.0

    def wall(self):
        return time.monotonic() - (self.wall_start or time.monotonic())

    def finish(self, map_path, wall, path_length):
        """Scores the saved map, writes every file and the summary: ('ok', '') or ('failed', reason).

        Args:
            map_path (str): the map.bt the map's owner saved. wall (float): [s] of the trial.
            path_length (float): [m] :meth:`path_length_at_end`, or the running sum when the last state
                did not come.
        """
        from uav_explorer.evaluation import scoring
        try:
            centers = scoring.occupied_centers(scoring.read_tree(map_path))
        except (OSError, ValueError) as e:
            return self.fail('the saved map cannot be read back: %s' % e)
        final = self.scorer.score(centers)
        recon, missing = self.write_reconstruction(centers)
        with self.lock:
            rows = self.filled_rows()
            last = rows[-1]
            last.update({k: final[k] for k in SCORES})
            if recon['targets']:
                from uav_explorer.evaluation import reconstruction
                mean = reconstruction.mean_over_targets(recon['targets'])
                last.update({c: mean[k] for c, k in RECON_KEYS.items()})
            metrics = dict(last, collisions=self.collisions, path_length_m=path_length, replans=self.replans,
                           wall_s=wall, rtf=self.duration / max(wall, 1e-9),
                           collision_events=list(self.collision_events), reconstruction=recon,
                           planning_time_ms=self.planning_time())
            metrics.pop('t')
            trail = np.array(self.trail).reshape(-1, 3)
        missing = missing or self.write_overview(centers, trail, rows)
        if missing:  # a promised file is missing: the trial is not ok, whatever its metrics
            return self.write('failed', missing, metrics, rows)
        return self.write('ok', '', metrics, rows)

    def write_reconstruction(self, centers):
        """reconstruction.ply (the mesh of the saved map), targets/<name>.ply (its part at each target)
        and their Tanks-and-Temples scores for summary.json.

        Returns:
            (scores, reason): the scores, and '' or why a file could not be written (naming it); the
            scores are computed either way, but a trial with a file missing is not ok.
        """
        from uav_explorer.evaluation import reconstruction
        import logging
        mesh = reconstruction.mesh_from_voxels(centers, self.map_res)
        out = {'world': reconstruction.scores(reconstruction.sample(mesh, self.truth.density), self.truth.points),
               'targets': {}, 'faces': int(len(mesh.faces))}
        written = [('reconstruction.ply', mesh)]
        for name, (lo, hi, pts) in self.truth.targets.items():
            part = reconstruction.crop(mesh, lo, hi)
            out['targets'][name] = reconstruction.scores(reconstruction.sample(part, self.truth.density), pts,
                                                         truth_tree=self.truth.tree(name))
            written.append((os.path.join('targets', name + '.ply'), part))
        for rel, m in written:
            try:
                os.makedirs(os.path.dirname(os.path.join(self.out, rel)), exist_ok=True)
                files.write_atomic(os.path.join(self.out, rel), reconstruction.ply_bytes(m))
            except (OSError, ValueError) as e:
                reason = unwritten(rel, self.out, e)
                logging.getLogger(__name__).error(reason)
                return out, reason
        return out, ''

    def write_overview(self, centers, trail, rows):
        """overview.png: the map from above and the side, trail, targets, curves. Returns '' or why it
        could not be written (the trial then fails: it promises the picture)."""
        import logging
        title = '%s, %s, seed %d' % (self.world.name, self.info['strategy'], self.info['seed'])
        try:
            from uav_explorer.evaluation import overview
            png = overview.render(self.world, centers, trail, rows, title)
            files.write_atomic(os.path.join(self.out, 'overview.png'), png)
        except (OSError, ValueError, RuntimeError) as e:
            reason = unwritten('overview.png', self.out, e)
            logging.getLogger(__name__).error(reason)
            return reason
        return ''

    def fail(self, reason):
        """Writes what there is with status failed and the reason; returns ('failed', reason)."""
        with self.lock:
            rows = self.filled_rows()
            metrics = dict(rows[-1]) if rows else {}
            metrics.pop('t', None)
            metrics.update(collisions=self.collisions, path_length_m=self.path_length, replans=self.replans,
                           planning_time_ms=self.planning_time())
        return self.write('failed', reason, metrics, rows)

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
        """coverage.csv and summary.json; a summary never says ok without its curve. Returns (status,
        reason) as written (None, None if the trial was already written)."""
        import json
        if self.finished:
            return None, None
        self.finished = True
        metrics = dict(metrics, **self.extra())
        summary = trial_dir.summary(status, reason, self.info, metrics)
        try:
            files.write_atomic(os.path.join(self.out, 'coverage.csv'), trial_dir.csv_text(rows))
            files.write_atomic(os.path.join(self.out, 'summary.json'), json.dumps(summary, indent=2) + '\n')
        except OSError as e:
            # the summary must not say ok without its curve: a failed one, if even that fits
            reason = '%scannot write the results in %s: %s%s' % (
                files.disk_full(e), self.out, e, ' (the trial had %s: %s)' % (status, reason) if reason else '')
            summary = trial_dir.summary('failed', reason, self.info, metrics)
            status = 'failed'
            try:
                files.write_atomic(os.path.join(self.out, 'summary.json'), json.dumps(summary, indent=2) + '\n')
            except OSError as e2:
                import logging
                logging.getLogger(__name__).critical('no summary written: %s', e2)
        self.summary = summary
        return status, reason
