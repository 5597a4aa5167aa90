"""Many trials, J at a time, resumable (the reproduction study): ``make sweep ARGS='...'``.

Every world x strategy x seed trial runs through ``experiment.launch`` in its own process group, on
its own ROS master port, with its own ROS_HOME (logs) under ``DIR/logs/``, so trials never see each
other. A trial whose ``summary.json`` says ``ok`` for the same duration is never run again, so an
interrupted sweep picks up where it stopped; a trial that fails is run once more and then reported
(it keeps a ``summary.json`` with ``"status": "failed"`` and the reason, so it is never silently
missing from the report). Ctrl-C stops the trials it started (and only those) and exits.

Usage::

    sweep --worlds single_target multiple_targets --strategies predefined random_walk frontier
          frontier_random --seeds 10 --duration 570 --jobs 2 --out results/reproduction

The report (``uav_explorer.report``) is written into DIR at the end.
"""
import argparse
import fcntl
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

from uav_explorer import trial as trial_dir
from uav_explorer import registry
from uav_explorer.world import WorldError, load_world, world_names

#: Settings that make two trials of the same world, strategy and seed comparable.
SETTINGS = ('duration', 'record')


class SweepError(ValueError):
    """The sweep was refused before anything ran; the message says why."""


def free_port():
    """A TCP port nobody listens on now (for a private ROS master)."""
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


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


def settings_of(a):
    return {'duration': float(a.duration), 'record': bool(a.record)}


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
    def __init__(self, out, world, strategy, seed, a):
        self.world, self.strategy, self.seed = world, strategy, seed
        self.dir = trial_path(out, world, strategy, seed)
        self.log_dir = os.path.join(out, 'logs', '%s_%s_%d' % (world_key(world), strategy, seed))
        self.a = a
        self.attempts = 0
        self.proc = None
        self.started = None

    @property
    def name(self):
        return '%s/%s/%d' % (world_key(self.world), self.strategy, self.seed)

    def start(self):
        self.attempts += 1
        os.makedirs(self.log_dir, exist_ok=True)
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port, ROS_HOME=self.log_dir,
                   ROS_LOG_DIR=os.path.join(self.log_dir, 'log'))
        cmd = ['roslaunch', '-p', str(port), 'uav_explorer', 'experiment.launch',
               'world:=' + self.world, 'strategy:=' + self.strategy, 'seed:=%d' % self.seed,
               'duration:=%g' % self.a.duration, 'out:=' + os.path.abspath(self.dir), 'overwrite:=true',
               'record:=%s' % ('true' if self.a.record else 'false')]
        self.log = open(os.path.join(self.log_dir, 'roslaunch-attempt%d.log' % self.attempts), 'w')
        self.proc = subprocess.Popen(cmd, env=env, stdout=self.log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, start_new_session=True)
        self.started = time.monotonic()

    def poll(self):
        """None while running; else (ok, reason)."""
        if self.proc.poll() is None:
            if time.monotonic() - self.started > self.a.timeout:
                self.stop()
                return self.finish('no result after %g s wall (--timeout)' % self.a.timeout)
            return None
        return self.finish(None)

    def finish(self, reason):
        self.log.close()
        s = trial_dir.read_summary(self.dir) or {}
        if reason is None and is_done(s, self.a.duration):
            return True, ''
        if reason is None:
            reason = s.get('reason') or ('roslaunch exited with %s and wrote no summary.json'
                                         % self.proc.returncode)
        reason = '%s (log: %s)' % (reason, os.path.relpath(self.log.name, self.a.out))
        self.write_failed(s, reason)
        return False, reason

    def write_failed(self, s, reason):
        """A failed trial keeps a summary saying so (s: what the trial wrote), so the report lists it."""
        os.makedirs(self.dir, exist_ok=True)
        s.update({'status': 'failed', 'reason': reason, 'world': self.world, 'strategy': self.strategy,
                  'seed': self.seed, 'duration': float(self.a.duration), 'attempts': self.attempts})
        trial_dir.write_atomic(os.path.join(self.dir, 'summary.json'), json.dumps(s, indent=2) + '\n')

    def stop(self):
        """Stops this trial's process group: SIGINT (roslaunch's own shut-down), then harder."""
        if self.proc is None or self.proc.poll() is not None:
            return
        for sig, wait in ((signal.SIGINT, 15), (signal.SIGTERM, 5), (signal.SIGKILL, 5)):
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                return
            try:
                self.proc.wait(wait)
                return
            except subprocess.TimeoutExpired:
                continue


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
    stream.write('sweep: %d trials (%d worlds x %d strategies x %d seeds, %g s each), %d already complete, '
                 '%d to run, %d at a time, into %s\n' % (len(trials), len(a.worlds), len(a.strategies), a.seeds,
                                                          a.duration, skipped, len(todo), a.jobs, a.out))
    progress = Progress(len(trials), stream)
    done, failed, walls, running, failures = skipped, 0, [], [], []
    queue = list(todo)
    interrupted = []

    def on_signal(signum, _frame):
        interrupted.append(signum)
    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    t0 = time.monotonic()
    try:
        progress.show(progress.line(done, failed, 0, walls, a.jobs))
        while (queue or running) and not interrupted:
            while queue and len(running) < a.jobs and not interrupted:
                t = queue.pop(0)
                t.start()
                running.append(t)
            progress.show(progress.line(done, failed, len(running), walls, a.jobs))
            time.sleep(0.5)
            for t in list(running):
                result = t.poll()
                if result is None:
                    continue
                running.remove(t)
                ok, reason = result
                wall = time.monotonic() - t.started
                if ok:
                    done += 1
                    walls.append(wall)
                    event = 'ok     %s in %s' % (t.name, fmt_time(wall))
                elif t.attempts <= a.retries:
                    queue.insert(0, t)
                    event = 'retry  %s: %s' % (t.name, reason)
                else:
                    failed += 1
                    failures.append((t.name, reason))
                    event = 'FAILED %s after %d attempts: %s' % (t.name, t.attempts, reason)
                progress.show(progress.line(done, failed, len(running), walls, a.jobs), event)
    finally:
        if interrupted or running:
            stream.write('\nsweep: stopping %d running trial(s)...\n' % len(running))
            for t in running:
                t.stop()
                t.log.close()
        for s, h in old.items():
            signal.signal(s, h)
        wall = time.monotonic() - t0
        record['runs'].append({'jobs': a.jobs, 'trials_run': len(walls), 'failed': failed, 'wall_s': wall,
                               'trial_wall_s': walls, 'interrupted': bool(interrupted), 'finished': time.time()})
        trial_dir.write_atomic(os.path.join(a.out, 'sweep.json'), json.dumps(record, indent=2) + '\n')
        lock.close()
    stream.write('\nsweep: %d ok, %d failed, %d not run, %s wall for %d trials run (%d at a time)\n'
                 % (done, failed, len(queue) + len(running), fmt_time(wall), len(walls), a.jobs))
    for name, reason in failures:
        stream.write('sweep: FAILED %s: %s\n' % (name, reason))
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


def parser():
    ap = argparse.ArgumentParser(prog='sweep', description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--worlds', nargs='+', default=['single_target', 'multiple_targets'],
                    help='world names (or world YAML paths), space- or comma-separated')
    ap.add_argument('--strategies', nargs='+', default=list(registry.names()), help='space- or comma-separated')
    ap.add_argument('--seeds', type=int, default=10, help='N: seeds 0 .. N-1')
    ap.add_argument('--duration', type=float, default=570.0, help='[s] of sim time per trial')
    ap.add_argument('--jobs', type=int, default=2, help='trials at a time')
    ap.add_argument('--out', required=True, help='the sweep directory (trials, logs, report)')
    ap.add_argument('--retries', type=int, default=1, help='runs more of a failed trial')
    ap.add_argument('--timeout', type=float, default=None, help='[s] wall per trial (default 2 x duration + 600)')
    ap.add_argument('--record', action='store_true', help='record run.bag in every trial')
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
