"""A sweep's settings, checked before anything runs: worlds, strategies, seeds, the sweep directory, a
parameter variant (``--nbv-params``). ROS-free."""
import argparse
import json
import os
import tempfile

from uav_explorer.core.world import WorldError, load_world, world_names
from uav_explorer.evaluation import trial_dir
from uav_explorer.planning import strategies
from uav_explorer.trial import interface


class SweepError(ValueError):
    """The sweep was refused before anything ran; the message says why."""


def world_key(world):
    """The folder name of a world: its name, or a world file's name without .yaml."""
    return os.path.splitext(os.path.basename(world))[0]


def trial_path(out, world, strategy, seed):
    return os.path.join(out, world_key(world), strategy, str(seed))


def plan(worlds, strategies, seeds, first=0):
    """The trials of a sweep, in the order they run: seed-major, so a partial sweep covers every cell."""
    return [(w, s, seed) for seed in range(first, first + seeds) for w in worlds for s in strategies]


def check_args(a):
    """Refuses bad settings before anything runs.

    Raises:
        SweepError: an unknown world or strategy (with the valid names), seeds/jobs/duration out of
            range, ``--tls`` without a tls:// scheduler (or a tls:// one without it, or its certificates
            missing), an unwritable DIR, or a DIR holding trials of other settings.
    """
    for w in a.worlds:
        try:
            load_world(w)
        except WorldError as e:
            raise SweepError('--worlds: %s' % e)
        except (OSError, ValueError) as e:
            raise SweepError('--worlds: unknown world %r (%s); valid names: %s'
                             % (w, e, ', '.join(world_names())))
    bad = [s for s in a.strategies if s not in strategies.names() and ':' not in s]
    if bad:
        raise SweepError('--strategies: unknown strategy %s; valid names: %s'
                         % (', '.join(repr(s) for s in bad), ', '.join(strategies.names())))
    if len(set(a.worlds)) != len(a.worlds) or len(set(a.strategies)) != len(a.strategies):
        raise SweepError('--worlds/--strategies: a name is given twice')
    if a.seeds <= 0:
        raise SweepError('--seeds must be a positive number of seeds (0 .. N-1 are run), got %d' % a.seeds)
    if a.first_seed < 0:
        raise SweepError('--first-seed must be >= 0, got %d' % a.first_seed)
    if a.jobs <= 0:
        raise SweepError('--jobs must be at least 1, got %d' % a.jobs)
    if not a.duration > 0:
        raise SweepError('--duration must be a positive number of sim seconds, got %g' % a.duration)
    check_tls(a)
    try:
        os.makedirs(a.out, exist_ok=True)
        tempfile.NamedTemporaryFile(dir=a.out, prefix='.probe-').close()
    except OSError as e:
        raise SweepError('--out %s is not a writable directory: %s' % (a.out, e.strerror or e))
    if a.engine == 'auto':
        a.engine = 'ros' if a.record else 'inproc'
    elif a.engine == 'inproc' and a.record:
        raise SweepError('--record needs the ROS graph (--engine ros): a bag records its topics')
    if a.nbv_params:
        a.nbv_text, a.nbv_tree = read_nbv_params(a.nbv_params, a.worlds, a.strategies)
    settings = settings_of(a)
    recorded = trial_dir.read_json(os.path.join(a.out, 'sweep.json'))
    if recorded is not None and recorded.get('settings') != settings:
        raise SweepError('--out %s holds a sweep of other settings (%s); these are %s: use another DIR'
                         % (a.out, json.dumps(recorded.get('settings')), json.dumps(settings)))
    for root, _dirs, files in os.walk(a.out):
        if 'summary.json' in files:
            s = trial_dir.read_summary(root)
            if s is not None and s.get('status') == 'ok' and not same_duration(s, a.duration):
                raise SweepError('--out %s holds a trial of duration %s s (%s), not %g s: use another DIR'
                                 % (a.out, s.get('duration'), root, a.duration))


def scheduler_address(a):
    """The address of ``--scheduler``, or the one in ``--scheduler-file`` (None if neither, or if the file
    cannot be read: the cluster reports that)."""
    if getattr(a, 'scheduler', None):
        return a.scheduler
    if getattr(a, 'scheduler_file', None):
        try:
            with open(a.scheduler_file) as f:
                return json.load(f).get('address')
        except (OSError, ValueError, AttributeError):
            return None
    return None


def check_tls(a):
    """``--tls DIR`` and the scheduler's address agree: with it, a ``tls://`` scheduler and a folder of
    readable certificates (uav_explorer.study.sweep.tls); without it, no ``tls://`` scheduler.

    Raises:
        SweepError: naming the option, and the file where a certificate is missing or unusable.
    """
    # imported here: python -m uav_explorer.study.sweep.tls imports this package (and so this module) first
    from uav_explorer.study.sweep import tls
    folder = getattr(a, 'tls', None)
    address = scheduler_address(a)
    if getattr(a, 'scheduler', None):
        given = '--scheduler'
    elif getattr(a, 'scheduler_file', None):
        given = '--scheduler-file %s: its address' % a.scheduler_file
    else:
        given = None
    scheme = address.split('://')[0].lower() if address and '://' in address else 'tcp' if address else None
    if not folder:
        if scheme == 'tls':
            raise SweepError('%s %s is a TLS scheduler: pass --tls DIR, the folder of its certificates '
                             '(python -m uav_explorer.study.sweep.tls DIR)' % (given, address))
        return
    if not given:
        raise SweepError('--tls %s is for a running TLS scheduler (--scheduler tls://HOST:PORT); the embedded '
                         'cluster is in-process and needs none' % folder)
    if scheme is not None and scheme != 'tls':
        raise SweepError('--tls %s: %s %s is not a tls:// address; a scheduler started with the certificates '
                         'listens on tls://HOST:PORT' % (folder, given, address))
    try:
        a.tls_files = tls.check_folder(folder)
    except tls.TLSError as e:
        raise SweepError('--tls %s: %s' % (folder, e))


def read_nbv_params(path, worlds, names):
    """The text and the mapping of ``--nbv-params FILE``, checked before anything runs as nbv_planner
    would check them in every trial (uav_explorer.components.nbv_planner.read_variant).

    Raises:
        SweepError: naming the file and the key.
    """
    from uav_explorer.components.nbv_planner import read_variant
    try:
        return read_variant(path, worlds, names, world_key)
    except ValueError as e:
        raise SweepError('--nbv-params %s' % e)


def settings_of(a):
    """The settings that make two trials of the same world, strategy and seed comparable (sweep.json)."""
    settings = {'duration': float(a.duration), 'record': bool(a.record)}
    if a.brake != 'auto':  # only when set, so a sweep made before the option resumes with its settings
        settings['brake'] = a.brake == 'true'
    if getattr(a, 'nbv_params', None):  # the parameters themselves: the file may change or move
        settings['nbv_params'] = a.nbv_tree
    return settings


def same_duration(summary, duration):
    return float(summary.get('duration', -1)) == float(duration)


def is_done(summary, duration):
    """Whether a trial's summary (or None) is a complete trial of this duration."""
    return bool(summary) and summary.get('status') == 'ok' and same_duration(summary, duration)


def parser():
    ap = argparse.ArgumentParser(prog='sweep', description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--worlds', nargs='+', default=['single_target', 'multiple_targets'],
                    help='world names (or world YAML paths), space- or comma-separated')
    ap.add_argument('--strategies', nargs='+', default=list(strategies.names()), help='space- or comma-separated')
    ap.add_argument('--seeds', type=int, default=10, help='N: seeds 0 .. N-1 (from --first-seed on)')
    ap.add_argument('--first-seed', type=int, default=0, metavar='S',
                    help='the first seed: S .. S+N-1 are run (fresh seeds for a confirmatory test)')
    ap.add_argument('--duration', type=float, default=float(interface.defaults()['duration']),
                    help="[s] of sim time per trial (default: experiment.launch's)")
    ap.add_argument('--jobs', type=int, default=2,
                    help='trials at a time on the embedded local cluster (with --scheduler: the workers decide)')
    where = ap.add_mutually_exclusive_group()
    where.add_argument('--scheduler', metavar='tcp://HOST:PORT',
                       help='run the trials on this Dask scheduler\'s workers (dask worker ... --resources trial=N); '
                       'tls://HOST:PORT with --tls')
    where.add_argument('--scheduler-file', metavar='FILE', help='the same, with the scheduler named in FILE '
                       '(dask scheduler --scheduler-file FILE)')
    ap.add_argument('--tls', metavar='DIR',
                    help='connect to a TLS scheduler (tls://HOST:PORT) with the CA, certificate and key in DIR, '
                    'written by python -m uav_explorer.study.sweep.tls DIR: only machines holding them get in')
    ap.add_argument('--worker-wait', type=float, default=30.0,
                    help='[s] to wait for a worker offering the resource trial before giving up')
    ap.add_argument('--out', required=True, help='the sweep directory (trials, logs, report)')
    ap.add_argument('--retries', type=int, default=1, help='runs more of a failed trial')
    ap.add_argument('--timeout', type=float, default=None, help='[s] wall per trial (default 2 x duration + 600)')
    ap.add_argument('--record', action='store_true', help='record run.bag in every trial')
    ap.add_argument('--brake', nargs='?', const='true', default='auto', choices=('auto', 'true', 'false'),
                    help="the settings for cluttered worlds in every trial (experiment.launch brake:=): the "
                    "controller hovers before a turn-back near an obstacle, Unknown Cells beside Occupied ones "
                    "keep the planner away, and a frontier arrived at counts as visited. auto (the default): "
                    "as each world's file says; --brake alone: true")
    ap.add_argument('--engine', choices=('auto', 'inproc', 'ros'), default='auto',
                    help='how each trial runs: inproc (uav_explorer.engine: one process, the same files at a '
                    'fraction of the CPU) or ros (experiment.launch, the ROS graph); auto: inproc, or ros '
                    'with --record. Not a setting of the sweep: both give the same trial')
    ap.add_argument('--nbv-params', metavar='FILE',
                    help="a YAML file of nbv_planner parameters loaded over config/nbv_planner.yaml in every "
                    "trial (experiment.launch nbv_params:=, say a strategy's block): a study of a parameter "
                    "variant; checked before anything runs, and kept in sweep.json")
    ap.add_argument('--no-report', action='store_true', help='do not write the report at the end')
    return ap
