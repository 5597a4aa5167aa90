"""Why a trial touched something: one of its recorded collisions replayed in the in-process engine, and
what the planner had then: the plan being flown, the body's last seconds, and the Region grid round the
body and round the contact, with each Region's Cells layer by layer (Free, Occupied, Unknown).

    rosrun uav_explorer collision TRIAL_DIR [--event N] [--json]

A trial is a deterministic schedule (lock-step), so the same world, strategy, seed and settings fly the
same path again on the same kind of CPU (docs/design.md, "Same results"). The settings come from the
trial's summary.json: its world, strategy and seed, its cluttered-world settings (brake on when it
names ``brake_speed``), its ``known_below`` (0 when it names none: a record flown before the setting)
and its ``nbv_params``. The replay runs to a second after the contact, into a
folder of its own (the trial's folder is only read), and is checked against the record: it must meet
the same object at the same sim time, with the settings the summary states. If it does not (another
CPU kind, another commit), it says so and what it met instead, and exits 1.

Exit status: 0 replayed and shown, 1 the replay does not reproduce the record, 2 bad input (no
summary, no collision recorded, no such event, a world that is not found), with the reason.
"""
import argparse
import collections
import json
import math
import os
import shutil
import sys
import tempfile

import numpy as np

from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN
from uav_explorer.evaluation.trial_dir import read_summary
from uav_explorer.planning.astar import point_to_region
from uav_explorer.planning.view import inside

#: the settings a summary states that a replay must state alike (cluttered-world and variant ones)
SETTINGS = ('brake_speed', 'brake_decel', 'brake_sideways', 'surface_reach', 'known_below', 'visit_radius', 'nbv_params')
#: [s] of the body's positions kept before the contact, and [ns] between two of them
HISTORY_S = 3.0
HISTORY_EVERY_NS = 250_000_000
#: [s] sim times that count as the same contact (the record rounds them to 1 ms)
SAME_T = 0.0015
NAMES = {UNKNOWN: 'Unknown', FREE: 'Free', OCCUPIED: 'Occupied'}


class BadInput(ValueError):
    """The trial folder or the event cannot be replayed; the message says what and where."""


def read_record(trial_dir, event):
    """(summary, the event's dict) of a trial folder; event counts from 1.

    Raises:
        BadInput: no readable summary.json, no collision recorded, no such event.
    """
    path = os.path.join(trial_dir, 'summary.json')
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        raise BadInput('%s: cannot read it: %s' % (path, e))
    events = summary.get('collision_events') or []
    if not events:
        raise BadInput('%s: no collision recorded (collisions: %s): nothing to replay'
                       % (path, summary.get('collisions', 'not stated')))
    if not 1 <= event <= len(events):
        raise BadInput('%s: --event %d: it records %d collision event(s), 1 to %d'
                       % (path, event, len(events), len(events)))
    for key in ('world', 'strategy', 'seed'):
        if key not in summary:
            raise BadInput('%s: no %r: it cannot be replayed' % (path, key))
    return summary, events[event - 1]


def world_of(summary, where):
    """The world argument a replay flies (core.world.of_summary); BadInput naming ``where`` if none."""
    from uav_explorer.core.world import WorldError, of_summary
    try:
        return of_summary(summary)
    except WorldError as e:
        raise BadInput('%s: world %s' % (where, e.reason))


def replay_args(summary, event, out, where, params_file):
    """The trial command's name:=value items that fly the recorded trial again, to 1 s after the event."""
    items = ['world:=' + world_of(summary, where), 'strategy:=%s' % summary['strategy'],
             'seed:=%d' % int(summary['seed']), 'duration:=%d' % (math.floor(float(event['t'])) + 2),
             'out:=' + out, 'overwrite:=true', 'brake:=%s' % ('true' if 'brake_speed' in summary else 'false')]
    if summary.get('nbv_params'):
        import yaml
        with open(params_file, 'w') as f:
            yaml.safe_dump(summary['nbv_params'], f)
        items.append('nbv_params:=' + params_file)
    return items


def region_report(index, status, inflated, origin, res, cells, cell_origin, cell_res):
    """A Region's status and its Cells layer by layer: dict."""
    i, j, k = (int(v) for v in index)
    lo = origin + np.array([i, j, k]) * res
    out = {'index': [i, j, k], 'box_lo': np.round(lo, 3).tolist(), 'box_hi': np.round(lo + res, 3).tolist(),
           'status': NAMES.get(int(status[i, j, k]), str(int(status[i, j, k]))),
           'inflated': bool(inflated[i, j, k]), 'cell_layers': []}
    c_lo = np.floor((lo - cell_origin) / cell_res + 0.5).astype(int)
    n = int(round(res / cell_res))
    block = cells[c_lo[0]:c_lo[0] + n, c_lo[1]:c_lo[1] + n, c_lo[2]:c_lo[2] + n]
    for layer in range(block.shape[2]):
        z0 = cell_origin[2] + (c_lo[2] + layer) * cell_res
        sl = block[:, :, layer]
        out['cell_layers'].append({'z': [round(float(z0), 3), round(float(z0 + cell_res), 3)],
                                   'free': int((sl == FREE).sum()), 'occupied': int((sl == OCCUPIED).sum()),
                                   'unknown': int((sl == UNKNOWN).sum())})
    return out


def replay(trial_dir, event=1, say=lambda text: None):
    """Flies a recorded trial again up to one of its collisions; returns the report (dict).

    The report: ``recorded`` (the event), ``replayed`` (the replay's event of the same number, or None),
    ``reproduced`` (bool) and ``why_not``, ``settings`` (the summary's and the replay's, where they
    differ), and at the contact: ``t``, ``body`` (position), ``history`` (positions every 0.25 s over the
    last 3 s), ``plan`` (the path being flown and when it was given), ``grid_t`` (the stamp of the Region
    grid the planner had), ``regions`` (the body's Region and the contact's, as region_report says).

    Raises:
        BadInput: as read_record and world_of.
    """
    from uav_explorer.engine import launch
    from uav_explorer.engine.trial import Engine
    from uav_explorer.trial.args import Refused, check_args, parse_args
    where = os.path.join(trial_dir, 'summary.json')
    summary, recorded = read_record(trial_dir, event)
    work = tempfile.mkdtemp(prefix='uav_explorer_collision_')
    try:
        items = replay_args(summary, recorded, os.path.join(work, 'trial'), where, os.path.join(work, 'nbv_params.yaml'))
        try:
            args = check_args(parse_args(items))
        except Refused as e:
            raise BadInput('%s: its settings are refused now: %s' % (where, e))
        args.pop('engine', None)
        args.pop('master', None)
        say('collision: replaying %s, %s, seed %s to t=%s s (in-process engine)'
            % (args['world'], args['strategy'], args['seed'], args['duration']))
        tree = launch.load(args)
        # A Region's unseen Cells under the body were planned through before known_below (0 unless the
        # summary states it): the record flies again as it flew, whatever the overlay says today.
        tree.values[tree.ns + 'occupancy_grid/known_below'] = float(summary.get('known_below', 0.0))
        engine = Engine(tree, say=lambda text: None)
        seen = _watch(engine, event)
        engine.run()
        again = read_summary(os.path.join(work, 'trial')) or {}
    finally:
        shutil.rmtree(work, ignore_errors=True)
    report = dict(seen.get('at') or {}, recorded=recorded, trial=trial_dir)
    events = again.get('collision_events') or []
    report['replayed'] = events[event - 1] if len(events) >= event else None
    differ = {k: {'recorded': summary.get(k), 'replay': again.get(k)} for k in SETTINGS
              if summary.get(k) != again.get(k)}
    report['settings'] = differ
    mine = report['replayed']
    if differ:
        report['why_not'] = 'the replay ran with other settings than the summary states: %s' % ', '.join(sorted(differ))
    elif mine is None:
        report['why_not'] = ('the replay met %d object(s) by t=%s s, not %d: %s'
                             % (len(events), args['duration'], event,
                                ', '.join('%s at %.3f s' % (e['other'], e['t']) for e in events) or 'none'))
    elif mine['other'] != recorded['other'] or abs(float(mine['t']) - float(recorded['t'])) > SAME_T:
        report['why_not'] = ('the replay met %s at t=%.3f s, the record %s at t=%.3f s'
                             % (mine['other'], mine['t'], recorded['other'], recorded['t']))
    else:
        report['why_not'] = ''
    report['reproduced'] = not report['why_not']
    return report


def _watch(engine, event):
    """Hooks a built Engine to keep what the planner had at collision number `event`; returns the dict
    the report's contact fields are written into (under 'at')."""
    seen = {'count': 0}
    history = collections.deque(maxlen=int(HISTORY_S * 1e9 / HISTORY_EVERY_NS) + 1)
    plans = []
    cells = {}
    publish_state, on_region_grid, take_plan = engine.publish_state, engine.on_region_grid, engine.follower.take_plan
    publish_collision = engine.publish_collision

    def state(ns):
        publish_state(ns)
        if ns % HISTORY_EVERY_NS == 0:
            pos, _, _, _ = engine.sim.state()
            history.append((round(ns * 1e-9, 3), [round(float(v), 3) for v in pos]))

    def region_grid(ns, grid):
        cells['ns'], cells['state'] = ns, engine.grid.grid.cell_state().copy()
        cells['lo'], cells['res'] = np.array(engine.grid.grid.cells.lo, dtype=np.float64), float(engine.grid.grid.cells.res)
        return on_region_grid(ns, grid)

    def plan(ns, points, yaw):
        plans[:] = [(round(ns * 1e-9, 3), np.round(points, 3).tolist())]
        return take_plan(ns, points, yaw)

    def collision(ev):
        publish_collision(ev)
        seen['count'] += 1
        if seen['count'] != event or not engine.grids:
            return
        pos, _, _, _ = engine.sim.state()
        body = np.array([float(v) for v in pos])
        grid_ns = max(engine.grids)
        status, _, inflated, origin, res = engine.grids[grid_ns]
        regions = []
        for what, point in (('body', body), ('contact', np.asarray(ev.point, dtype=np.float64))):
            idx = point_to_region(point, origin, res)
            if not inside(idx, status.shape):
                continue
            r = region_report(idx, status, inflated, origin, res, cells['state'], cells['lo'], cells['res'])
            r['holds'] = what
            if regions and regions[-1]['index'] == r['index']:
                regions[-1]['holds'] = 'body, contact'
            else:
                regions.append(r)
        seen['at'] = {'t': round(ev.stamp_ns * 1e-9, 3), 'other': ev.other,
                      'contact': [round(float(v), 3) for v in ev.point], 'body': np.round(body, 3).tolist(),
                      'history': list(history), 'plan': ({'given_t': plans[0][0], 'points': plans[0][1]}
                                                          if plans else None),
                      'grid_t': round(grid_ns * 1e-9, 3), 'cells_t': round(cells['ns'] * 1e-9, 3),
                      'regions': regions}

    engine.publish_state, engine.on_region_grid, engine.follower.take_plan = state, region_grid, plan
    engine.publish_collision = collision
    return seen


def text(report):
    """The report as lines a user reads."""
    rec = report['recorded']
    lines = ['%s: recorded collision with %s at t=%.3f s, contact at %s'
             % (report['trial'], rec['other'], rec['t'], rec['position'])]
    if not report['reproduced']:
        lines.append('not reproduced: %s' % report['why_not'])
        return lines
    lines.append('replayed: the same contact, with %s at t=%.3f s; the body at %s'
                 % (report['other'], report['t'], report['body']))
    lines.append('the body over the last %g s: %s' % (HISTORY_S, '; '.join(
        '%.2f s %s' % (t, p) for t, p in report['history'][::2])))
    if report['plan']:
        lines.append('the path it was flying (given at t=%.2f s): %s' % (report['plan']['given_t'],
                                                                         report['plan']['points']))
    lines.append('the Region grid the planner had (t=%.2f s), Cells as of t=%.2f s:'
                 % (report['grid_t'], report['cells_t']))
    for r in report['regions']:
        lines.append('  Region %s (%s): x %.2f-%.2f, y %.2f-%.2f, z %.2f-%.2f: %s%s'
                     % (r['index'], r['holds'], r['box_lo'][0], r['box_hi'][0], r['box_lo'][1], r['box_hi'][1],
                        r['box_lo'][2], r['box_hi'][2], r['status'], ', inflated' if r['inflated'] else ', not inflated'))
        for c in r['cell_layers']:
            lines.append('    Cells z %.2f-%.2f: %d Free, %d Occupied, %d Unknown'
                         % (c['z'][0], c['z'][1], c['free'], c['occupied'], c['unknown']))
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser(prog='collision', description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('trial_dir', metavar='TRIAL_DIR', help="a trial's folder (its summary.json is read)")
    ap.add_argument('--event', type=int, default=1, help='which of its collision events, from 1 (default 1)')
    ap.add_argument('--json', action='store_true', help='the report as JSON')
    a = ap.parse_args(argv)
    import logging
    logging.basicConfig(level=logging.ERROR)
    try:
        report = replay(a.trial_dir, a.event, say=lambda t: print(t, file=sys.stderr))
    except BadInput as e:
        print('collision: %s' % e, file=sys.stderr)
        return 2
    if a.json:
        print(json.dumps(report, indent=1))
    else:
        print('\n'.join(text(report)))
    return 0 if report['reproduced'] else 1


if __name__ == '__main__':
    sys.exit(main())
