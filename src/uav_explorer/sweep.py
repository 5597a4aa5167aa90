"""Many trials, resumable, on a Dask cluster (the reproduction study): ``make sweep ARGS='...'``.

Each world x strategy x seed trial is one Dask task (uav_explorer.sweep_task) that asks for the
worker resource ``trial=1`` and runs the ``trial`` command (uav_explorer.trial_run) in a private
folder of its worker, on its own ROS master port and ROS_HOME, so trials never see each other. By
default the cluster is embedded and local (``--jobs J``: J trials at once); ``--scheduler
tcp://HOST:PORT`` or ``--scheduler-file FILE`` sends the trials to a running cluster, whose workers
were started with ``dask worker ADDRESS --resources trial=N``. No shared filesystem is assumed: a
trial's folder and logs come back as bytes and are written into DIR (the trial folder replaced by one
rename), then released from the cluster.

A trial whose ``summary.json`` says ``ok`` for the same duration is never run again, so an
interrupted sweep picks up where it stopped; a trial that fails is run once more and then reported
(it keeps a ``summary.json`` with ``"status": "failed"`` and the reason, so it is never silently
missing from the report). A worker that dies has its trial run again elsewhere (Dask's own
rescheduling); a trial's processes die with their worker. Ctrl-C (or SIGTERM, SIGHUP) sets the
sweep's abort event: every worker stops its running trials, the queued ones are cancelled. A worker
whose package version differs from the sweep's has its trials refused, with both versions named. A
full disk stops the sweep cleanly, saying so.

Usage::

    sweep --worlds single_target multiple_targets --strategies predefined random_walk frontier
          frontier_random --seeds 10 --duration 570 --jobs 2 --out results/reproduction
    sweep ... --scheduler tcp://10.0.0.5:8786 --out results/reproduction

The report (``uav_explorer.report``) is written into DIR at the end.
"""
import argparse
import fcntl
import io
import json
import os
import shutil
import signal
import sys
import tarfile
import tempfile
import time
import uuid

import yaml

from uav_explorer import trial as trial_dir
from uav_explorer import registry, resources
from uav_explorer.trial_run import free_port  # noqa: F401 (tests and benches take it from here)
from uav_explorer.world import WorldError, load_world, world_names

#: [s] to reach a scheduler given with --scheduler / --scheduler-file
CONNECT_TIMEOUT = 10
#: [s] for the running trials to stop after Ctrl-C (each stops its roslaunch) before they are cancelled
STOP_WAIT = 60.0

class SweepError(ValueError):
    """The sweep was refused before anything ran; the message says why."""


def world_key(world):
    """The folder name of a world: its name, or a world file's name without .yaml."""
    return os.path.splitext(os.path.basename(world))[0]


def trial_path(out, world, strategy, seed):
    return os.path.join(out, world_key(world), strategy, str(seed))


def plan(worlds, strategies, seeds):
    """The trials of a sweep, in the order they run: seed-major, so a partial sweep covers every cell."""
    return [(w, s, seed) for seed in range(seeds) for w in worlds for s in strategies]


def check_args(a):
    """Refuses bad settings before anything runs.

    Raises:
        SweepError: an unknown world or strategy (with the valid names), seeds/jobs/duration out of
            range, an unwritable DIR, or a DIR holding trials of other settings.
    """
    for w in a.worlds:
        try:
            load_world(w)
        except WorldError as e:
            raise SweepError('--worlds: %s' % e)
        except (OSError, ValueError) as e:
            raise SweepError('--worlds: unknown world %r (%s); valid names: %s'
                             % (w, e, ', '.join(world_names())))
    bad = [s for s in a.strategies if s not in registry.names() and ':' not in s]
    if bad:
        raise SweepError('--strategies: unknown strategy %s; valid names: %s'
                         % (', '.join(repr(s) for s in bad), ', '.join(registry.names())))
    if len(set(a.worlds)) != len(a.worlds) or len(set(a.strategies)) != len(a.strategies):
        raise SweepError('--worlds/--strategies: a name is given twice')
    if a.seeds <= 0:
        raise SweepError('--seeds must be a positive number of seeds (0 .. N-1 are run), got %d' % a.seeds)
    if a.jobs <= 0:
        raise SweepError('--jobs must be at least 1, got %d' % a.jobs)
    if not a.duration > 0:
        raise SweepError('--duration must be a positive number of sim seconds, got %g' % a.duration)
    try:
        os.makedirs(a.out, exist_ok=True)
        tempfile.NamedTemporaryFile(dir=a.out, prefix='.probe-').close()
    except OSError as e:
        raise SweepError('--out %s is not a writable directory: %s' % (a.out, e.strerror or e))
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


#: nbv_planner parameters the sweep sets per trial (experiment.launch's args), not a --nbv-params file
PER_TRIAL = ('strategy', 'seed', 'world')


def read_nbv_params(path, worlds, strategies):
    """The text and the mapping of ``--nbv-params FILE``, checked before anything runs as nbv_planner
    would check them in every trial: each key a parameter of nbv_planner (its own or a strategy's block),
    each value of its kind and in range, and each of the sweep's strategies built with it in each of
    its worlds (a height band outside a world is refused here, not in the trial).

    Raises:
        SweepError: naming the file and the key.
    """
    import numpy as np
    from uav_explorer.nodes.nbv_planner import PARAMS
    from uav_explorer.params import ParamError
    where = '--nbv-params %s' % path
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise SweepError('%s: cannot be read (%s)' % (where, e.strerror or e))
    try:
        tree = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise SweepError('%s: not YAML: %s' % (where, ' '.join(str(e).split())))
    try:
        flat = PARAMS.flatten(tree if tree is not None else [], path)
        unknown = PARAMS.unknown(flat)
        if unknown:
            raise ParamError('%s is not a parameter of nbv_planner' % ', '.join('~' + n for n in unknown))
        fixed = sorted(set(flat) & set(PER_TRIAL))
        if fixed:
            raise ParamError('~%s is set per trial by the sweep (--worlds, --strategies, seeds), not here'
                             % ', '.join(fixed))
        for name, value in flat.items():
            PARAMS.by_name[name].convert(value)
    except ParamError as e:
        raise SweepError('%s: %s' % (where, str(e)[len(path) + 2:] if str(e).startswith(path + ': ') else e))
    for s in strategies:
        cls = registry.get(s)
        block = tree.get(registry.block_name(cls)) or {}
        for w in worlds:
            try:
                registry.from_config(s, np.random.default_rng(0), load_world(w), **block)
            except (ParamError, ValueError) as e:
                raise SweepError('%s: %s in world %s: %s' % (where, s, world_key(w), e))
    return text, tree


def settings_of(a):
    """The settings that make two trials of the same world, strategy and seed comparable (sweep.json)."""
    settings = {'duration': float(a.duration), 'record': bool(a.record)}
    if a.brake:  # only when set, so a sweep made before the option resumes with its settings
        settings['brake'] = True
    if getattr(a, 'nbv_params', None):  # the parameters themselves: the file may change or move
        settings['nbv_params'] = a.nbv_tree
    return settings


def same_duration(summary, duration):
    return float(summary.get('duration', -1)) == float(duration)


def is_done(summary, duration):
    """Whether a trial's summary (or None) is a complete trial of this duration."""
    return bool(summary) and summary.get('status') == 'ok' and same_duration(summary, duration)


def fmt_time(seconds):
    seconds = int(round(seconds))
    if seconds >= 3600:
        return '%dh%02dm' % (seconds // 3600, seconds % 3600 // 60)
    return '%dm%02ds' % (seconds // 60, seconds % 60)


class Progress:
    """One status line: redrawn in place on a terminal, a line per event otherwise."""

    def __init__(self, total, stream):
        self.total, self.stream = total, stream
        self.tty = stream.isatty()
        self.t0 = time.monotonic()

    def line(self, done, failed, running, walls, jobs):
        n = done + failed
        width = 30
        filled = int(width * n / self.total) if self.total else width
        remaining = self.total - n
        if walls:
            eta = fmt_time(sum(walls) / len(walls) * remaining / max(1, min(jobs, remaining or 1)))
        else:
            eta = '?'
        return '[%s%s] %d/%d trials, %d failed, %d running, %s elapsed, ETA %s' % (
            '#' * filled, '.' * (width - filled), n, self.total, failed, running,
            fmt_time(time.monotonic() - self.t0), eta)

    def show(self, text, event=None):
        if self.tty:
            if event:
                self.stream.write('\r\x1b[K%s\n' % event)
            self.stream.write('\r\x1b[K' + text)
        else:
            if event:
                self.stream.write('%s | %s\n' % (event, text))
        self.stream.flush()


class Trial:
    """One trial of the sweep as the sweep sees it: where it goes, how often it was tried."""

    def __init__(self, out, world, strategy, seed, a):
        self.world, self.strategy, self.seed = world, strategy, seed
        self.dir = trial_path(out, world, strategy, seed)
        self.log_dir = os.path.join(out, 'logs', '%s_%s_%d' % (world_key(world), strategy, seed))
        self.a = a
        self.attempts = 0
        self.future = None

    @property
    def name(self):
        return '%s/%s/%d' % (world_key(self.world), self.strategy, self.seed)

    def spec(self):
        return {'name': self.name, 'world': self.world, 'strategy': self.strategy, 'seed': self.seed,
                'duration': float(self.a.duration), 'record': bool(self.a.record), 'brake': bool(self.a.brake),
                'nbv_params': getattr(self.a, 'nbv_text', None)}

    def write_result(self, tar):
        """Writes what a worker sent back (the bytes of a tar of ``trial/`` and ``logs/``): the
        trial folder replaced as a whole by one rename, the logs kept per attempt.

        Raises:
            OSError: the sweep directory cannot be written (ENOSPC: the disk is full).
            ValueError: the archive is not a readable tar, or it holds a path that would land outside
                the trial's folders (absolute, ``..``, a link, a device); nothing of it is written.
        """
        incoming = tempfile.mkdtemp(prefix='.incoming-', dir=self.a.out)
        try:
            try:
                with tarfile.open(fileobj=io.BytesIO(tar), mode='r:*') as archive:
                    members = archive.getmembers()
                    bad = [m.name for m in members if unsafe(m)]
                    if bad:
                        raise ValueError('a worker sent an archive with unsafe paths: %s' % ', '.join(bad[:3]))
                    # symbolic links (ROS's log/latest, absolute on the worker) are left out
                    archive.extractall(incoming, members=[m for m in members if not m.issym()])
            except (tarfile.TarError, EOFError) as e:
                raise ValueError('a worker sent an archive that cannot be read: %s' % e)
            got = os.path.join(incoming, 'trial')
            os.makedirs(got, exist_ok=True)
            os.makedirs(os.path.dirname(self.dir), exist_ok=True)
            old = None
            if os.path.exists(self.dir):
                old = os.path.join(self.a.out, '.old-%s' % os.path.basename(incoming))
                os.rename(self.dir, old)
            os.rename(got, self.dir)
            logs = os.path.join(incoming, 'logs')
            if os.path.isdir(logs):
                dest = os.path.join(self.log_dir, 'attempt%d' % self.attempts)
                os.makedirs(self.log_dir, exist_ok=True)
                shutil.rmtree(dest, ignore_errors=True)
                os.rename(logs, dest)
            if old:
                shutil.rmtree(old, ignore_errors=True)
        finally:
            shutil.rmtree(incoming, ignore_errors=True)

    def verdict(self, result):
        """(ok, reason) of a finished trial written into its folder."""
        s = trial_dir.read_summary(self.dir) or {}
        if is_done(s, self.a.duration) and not result.get('reason'):
            return True, ''
        reason = result.get('reason') or s.get('reason') or (
            'the trial command exited with %s and wrote no summary.json' % result.get('exit'))
        where = os.path.join(os.path.relpath(self.log_dir, self.a.out), 'attempt%d' % self.attempts, 'trial.log')
        reason = '%s (log: %s on %s)' % (reason, where, result.get('worker', '?'))
        self.write_failed(s, reason)
        return False, reason

    def write_failed(self, s, reason):
        """A failed trial keeps a summary saying so (s: what the trial wrote), so the report lists it."""
        os.makedirs(self.dir, exist_ok=True)
        s.update({'status': 'failed', 'reason': reason, 'world': self.world, 'strategy': self.strategy,
                  'seed': self.seed, 'duration': float(self.a.duration), 'attempts': self.attempts})
        trial_dir.write_atomic(os.path.join(self.dir, 'summary.json'), json.dumps(s, indent=2) + '\n')


def unsafe(member):
    """Whether a tar member could write outside the folder it is extracted into (symbolic links are
    never extracted, so they are not)."""
    if member.name.startswith('/') or '..' in member.name.split('/'):
        return True
    return not (member.isfile() or member.isdir() or member.issym())


class Cluster:
    """The Dask cluster trials run on: an embedded local one (``--jobs J``: J trials at once) or a
    running one (``--scheduler`` / ``--scheduler-file``), whose workers offer the resource ``trial``.

    Raises (from the constructor):
        SweepError: the scheduler cannot be reached within CONNECT_TIMEOUT (naming the address), or
            no worker offering ``trial`` joins within ``--worker-wait`` seconds.
    """

    def __init__(self, a):
        import logging
        from distributed import Client
        logging.getLogger('distributed').setLevel(logging.ERROR)
        self.local = None
        self.where = a.scheduler or a.scheduler_file
        if self.where:
            try:
                if a.scheduler:
                    self.client = Client(a.scheduler, timeout=CONNECT_TIMEOUT)
                else:
                    if not os.path.isfile(a.scheduler_file):
                        raise SweepError('--scheduler-file %s: no such file' % a.scheduler_file)
                    self.client = Client(scheduler_file=a.scheduler_file, timeout=CONNECT_TIMEOUT)
            except SweepError:
                raise
            except Exception as e:  # OSError, TimeoutError, a malformed address or file
                raise SweepError('%s %s: cannot reach the Dask scheduler within %d s (%s)'
                                 % ('--scheduler' if a.scheduler else '--scheduler-file', self.where,
                                    CONNECT_TIMEOUT, str(e).splitlines()[0] if str(e) else type(e).__name__))
        else:
            import dask
            from distributed import LocalCluster
            # config/dask.yaml: Dask's timers and profiler would take CPU from the trials
            with open(resources.config('dask.yaml')) as f:
                dask.config.update(dask.config.config, yaml.safe_load(f), priority='new')
            self.local = LocalCluster(n_workers=1, threads_per_worker=a.jobs, processes=False,
                                      resources={'trial': a.jobs}, dashboard_address=None)
            self.client = Client(self.local)
            self.where = 'an embedded local cluster'
        deadline = time.monotonic() + a.worker_wait
        while self.slots() == 0:
            if time.monotonic() > deadline:
                self.close()
                raise SweepError('the cluster at %s has no worker offering the resource "trial" (after %g s); '
                                 'start workers with: dask worker ADDRESS --resources trial=N'
                                 % (self.where, a.worker_wait))
            time.sleep(0.5)

    def slots(self):
        """How many trials the cluster's workers can run at once (the sum of their ``trial``)."""
        try:
            workers = self.client.scheduler_info(n_workers=-1)['workers'].values()
        except TypeError:   # an older distributed without n_workers
            workers = self.client.scheduler_info()['workers'].values()
        except Exception:
            return 0
        return int(sum(w.get('resources', {}).get('trial', 0) for w in workers))

    def close(self):
        for thing in (self.client, self.local):
            if thing is not None:
                try:
                    thing.close()
                except Exception:
                    pass


def run(a, stream=None):
    """Runs the sweep; returns the process exit code (0: every trial ok)."""
    stream = stream or sys.stdout
    check_args(a)
    lock = open(os.path.join(a.out, '.sweep.lock'), 'w')
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        raise SweepError('--out %s: another sweep is running in it' % a.out)
    record = trial_dir.read_json(os.path.join(a.out, 'sweep.json')) or {'settings': settings_of(a), 'runs': []}
    trials = [Trial(a.out, w, s, seed, a) for w, s, seed in plan(a.worlds, a.strategies, a.seeds)]
    todo = [t for t in trials if not is_done(trial_dir.read_summary(t.dir), a.duration)]
    skipped = len(trials) - len(todo)
    if not todo:
        cluster = None
    else:
        try:
            cluster = Cluster(a)
        except SweepError:
            lock.close()
            raise
    slots = cluster.slots() if cluster else a.jobs
    stream.write('sweep: %d trials (%d worlds x %d strategies x %d seeds, %g s each), %d already complete, '
                 '%d to run, %d at a time on %s, into %s\n'
                 % (len(trials), len(a.worlds), len(a.strategies), a.seeds, a.duration, skipped, len(todo),
                    slots, cluster.where if cluster else 'no cluster (nothing to run)', a.out))
    if a.nbv_params:
        stream.write('sweep: nbv_planner parameters of every trial from %s: %s\n'
                     % (a.nbv_params, json.dumps(a.nbv_tree, sort_keys=True)))
    progress = Progress(len(trials), stream)
    done, failed, walls, failures = skipped, 0, [], []
    interrupted, stopped = [], []
    started, moved = set(), []
    pending = {}   # submitted: future key -> Trial
    queue = list(todo)   # not yet submitted

    def on_signal(signum, _frame):
        interrupted.append(signum)
    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    t0 = time.monotonic()
    event = None
    try:
        if cluster:
            from distributed import Event
            from uav_explorer import sweep_task
            tag = 'uav_explorer-%s' % uuid.uuid4().hex[:12]
            event = Event(tag + '-abort', client=cluster.client)
            version = sweep_task.package_version()
            def on_start(ev):   # a task's first line (runs on the client's thread)
                if ev[1] in started:
                    moved.append(ev[1])
                started.add(ev[1])
            cluster.client.subscribe_topic(tag, on_start)

            def submit(t):
                t.attempts += 1
                t.future = cluster.client.submit(sweep_task.run_trial, t.spec(), version, tag + '-abort',
                                                 a.timeout, topic=tag, key='%s-%s-%d' % (tag, t.name, t.attempts),
                                                 resources={'trial': 1}, pure=False, retries=0)
                pending[t.future.key] = t

        def fill():
            # One task per free slot, the next one when a trial ends (as a pool would): submitted
            # all at once, resource-restricted tasks are shared among the workers up front, and a
            # worker given the longer trials runs on while the other one idles.
            while cluster and queue and len(pending) < slots:
                submit(queue.pop(0))
        fill()
        no_slots_since = None
        progress.show(progress.line(done, failed, 0, walls, slots))
        while (pending or queue) and not interrupted and not stopped:
            time.sleep(0.5)
            running = len(started & {t.name for t in pending.values()})
            now = cluster.slots()  # one round trip to the scheduler per look
            slots = now or slots
            progress.show(progress.line(done, failed, running, walls, slots))
            if now == 0:
                no_slots_since = no_slots_since or time.monotonic()
                if time.monotonic() - no_slots_since > a.worker_wait:
                    stopped.append('no worker of %s offers the resource "trial" any more (for %g s)'
                                   % (cluster.where, a.worker_wait))
            else:
                no_slots_since = None
            while moved:
                progress.show(progress.line(done, failed, running, walls, slots),
                              'moved  %s: its worker was lost; running it again' % moved.pop(0))
            for key, t in list(pending.items()):
                if not t.future.done():
                    continue
                del pending[key]
                started.discard(t.name)
                try:
                    result = t.future.result()
                except Exception as e:  # KilledWorker (its worker died too often), a lost scheduler
                    result = {'status': 'done', 'exit': None, 'tar': None, 'wall_s': 0.0,
                              'reason': 'the task failed on the cluster: %s: %s' % (type(e).__name__, e)}
                t.future.release()
                t.future = None
                if result['status'] == 'aborted':
                    continue
                try:
                    if result.get('tar'):
                        t.write_result(result.pop('tar'))
                    if result['status'] == 'refused':
                        t.write_failed(trial_dir.read_summary(t.dir) or {}, result['reason'])
                        ok, reason = False, result['reason']
                    else:
                        ok, reason = t.verdict(result)
                except OSError as e:
                    if trial_dir.disk_full(e):
                        stopped.append('the disk holding %s is full (%s): free space and run the same '
                                       'command again' % (a.out, e))
                        break
                    raise
                except ValueError as e:   # a bad archive: this trial fails (and may run again elsewhere)
                    ok, reason = False, '%s (from %s)' % (e, result.get('worker', '?'))
                    t.write_failed(trial_dir.read_summary(t.dir) or {}, reason)
                full = not ok and str(reason).startswith(trial_dir.DISK_FULL)
                # another try would be refused the same way, or meet the same full disk
                final = result['status'] == 'refused' or full
                if ok:
                    done += 1
                    walls.append(result['wall_s'])
                    event_text = 'ok     %s in %s on %s' % (t.name, fmt_time(result['wall_s']), result['worker'])
                elif t.attempts <= a.retries and not final:
                    queue.insert(0, t)
                    event_text = 'retry  %s: %s' % (t.name, reason)
                else:
                    failed += 1
                    failures.append((t.name, reason))
                    event_text = 'FAILED %s after %d attempts: %s' % (t.name, t.attempts, reason)
                progress.show(progress.line(done, failed, len(started), walls, slots), event_text)
                if full:
                    stopped.append('a trial found the disk full on %s: free space and run the same command '
                                   'again' % result.get('worker', '?'))
                    break
            if not stopped:
                fill()
    finally:
        left = len(pending) + len(queue)
        if pending:
            stream.write('\nsweep: stopping %d trial(s) on %s...\n' % (len(pending), cluster.where))
            stop_all(cluster, event, pending)
        for s, h in old.items():
            signal.signal(s, h)
        if cluster:
            cluster.close()
        wall = time.monotonic() - t0
        record['runs'].append({'jobs': slots, 'scheduler': a.scheduler or a.scheduler_file or None,
                               'trials_run': len(walls), 'failed': failed, 'wall_s': wall,
                               'trial_wall_s': walls, 'interrupted': bool(interrupted or stopped),
                               'finished': time.time()})
        try:
            trial_dir.write_atomic(os.path.join(a.out, 'sweep.json'), json.dumps(record, indent=2) + '\n')
        except OSError as e:
            stream.write('sweep: could not write sweep.json: %s\n' % e)
        lock.close()
    stream.write('\nsweep: %d ok, %d failed, %d not run, %s wall for %d trials run (%d at a time)\n'
                 % (done, failed, left, fmt_time(wall), len(walls), slots))
    for name, reason in failures:
        stream.write('sweep: FAILED %s: %s\n' % (name, reason))
    if stopped:
        stream.write('sweep: stopped: %s\n' % stopped[0])
        return 1
    if interrupted:
        stream.write('sweep: interrupted; run the same command again to go on where it stopped\n')
        return 130
    if not a.no_report:
        from uav_explorer import report
        try:
            for path in report.write_report(a.out):
                stream.write('sweep: wrote %s\n' % path)
        except ValueError as e:
            stream.write('sweep: no report: %s\n' % e)
            return 1
    return 1 if failures else 0


def stop_all(cluster, event, pending):
    """Stops every trial of the sweep still on the cluster: the abort event stops the running ones
    (each task stops its trial and returns), then the rest are cancelled."""
    try:
        event.set()
    except Exception:
        pass
    deadline = time.monotonic() + STOP_WAIT
    futures = [t.future for t in pending.values() if t.future is not None]
    while time.monotonic() < deadline and not all(f.done() for f in futures):
        time.sleep(0.5)
    try:
        cluster.client.cancel(futures, force=True)
    except Exception:
        pass


def parser():
    ap = argparse.ArgumentParser(prog='sweep', description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--worlds', nargs='+', default=['single_target', 'multiple_targets'],
                    help='world names (or world YAML paths), space- or comma-separated')
    ap.add_argument('--strategies', nargs='+', default=list(registry.names()), help='space- or comma-separated')
    ap.add_argument('--seeds', type=int, default=10, help='N: seeds 0 .. N-1')
    ap.add_argument('--duration', type=float, default=570.0, help='[s] of sim time per trial')
    ap.add_argument('--jobs', type=int, default=2,
                    help='trials at a time on the embedded local cluster (with --scheduler: the workers decide)')
    where = ap.add_mutually_exclusive_group()
    where.add_argument('--scheduler', metavar='tcp://HOST:PORT',
                       help='run the trials on this Dask scheduler\'s workers (dask worker ... --resources trial=N)')
    where.add_argument('--scheduler-file', metavar='FILE', help='the same, with the scheduler named in FILE '
                       '(dask scheduler --scheduler-file FILE)')
    ap.add_argument('--worker-wait', type=float, default=30.0,
                    help='[s] to wait for a worker offering the resource trial before giving up')
    ap.add_argument('--out', required=True, help='the sweep directory (trials, logs, report)')
    ap.add_argument('--retries', type=int, default=1, help='runs more of a failed trial')
    ap.add_argument('--timeout', type=float, default=None, help='[s] wall per trial (default 2 x duration + 600)')
    ap.add_argument('--record', action='store_true', help='record run.bag in every trial')
    ap.add_argument('--brake', action='store_true', help="trials with brake:=true, the setting for cluttered worlds: "
                    "the controller hovers before a turn-back near an obstacle, Unknown Cells beside "
                    "Occupied ones keep the planner away, and a frontier arrived at counts as visited "
                    "(without it, the paper's law)")
    ap.add_argument('--nbv-params', metavar='FILE',
                    help="a YAML file of nbv_planner parameters loaded over config/nbv_planner.yaml in every "
                    "trial (experiment.launch nbv_params:=, say a strategy's block): a study of a parameter "
                    "variant; checked before anything runs, and kept in sweep.json")
    ap.add_argument('--no-report', action='store_true', help='do not write the report at the end')
    return ap


def main(argv=None):
    a = parser().parse_args(argv)
    a.worlds = [w for item in a.worlds for w in item.split(',') if w]
    a.strategies = [s for item in a.strategies for s in item.split(',') if s]
    if a.timeout is None:
        a.timeout = 2.0 * a.duration + 600.0
    try:
        sys.exit(run(a))
    except SweepError as e:
        sys.stderr.write('sweep: refused: %s\n' % e)
        sys.exit(2)


if __name__ == '__main__':
    main()
