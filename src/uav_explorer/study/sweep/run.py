"""The sweep itself: its trials submitted one per free slot, their results written as they come, and the
report at the end. ROS-free."""
import fcntl
import json
import os
import signal
import socket
import sys
import time
import uuid

from uav_explorer.evaluation import trial_dir
from uav_explorer.study.sweep import policy
from uav_explorer.study.sweep.args import SweepError, check_args, is_done, parser, plan, settings_of
from uav_explorer.study.sweep.cluster import Cluster, stop_all
from uav_explorer.study.sweep.progress import Progress, fmt_time
from uav_explorer.study.sweep.results import Trial


def run(a, stream=None):
    """Runs the sweep; returns the process exit code (0: every trial ok)."""
    stream = stream or sys.stdout
    check_args(a)
    lock = open(os.path.join(a.out, '.sweep.lock'), 'a+')
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        lock.seek(0)
        owner = lock.read().strip() or 'an unknown process'
        lock.close()
        raise SweepError('--out %s: another sweep is running in it (%s); wait for it or stop it' % (a.out, owner))
    try:  # who holds it, for a second sweep's refusal (unbuffered: on a full disk the lock holds without it)
        os.ftruncate(lock.fileno(), 0)
        os.pwrite(lock.fileno(), ('pid %d on %s since %s\n' % (os.getpid(), socket.gethostname(),
                                                              time.strftime('%Y-%m-%d %H:%M:%S'))).encode(), 0)
    except OSError:
        pass
    record = trial_dir.read_json(os.path.join(a.out, 'sweep.json')) or {'settings': settings_of(a), 'runs': []}
    trials = [Trial(a.out, w, s, seed, a) for w, s, seed in plan(a.worlds, a.strategies, a.seeds, a.first_seed)]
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
    stream.write('sweep: %d trials (%d worlds x %d strategies x %d seeds from %d, %g s each), %d already complete, '
                 '%d to run, %d at a time on %s (%s), into %s\n'
                 % (len(trials), len(a.worlds), len(a.strategies), a.seeds, a.first_seed, a.duration, skipped, len(todo),
                    slots, cluster.where if cluster else 'no cluster (nothing to run)',
                    'in-process engine' if a.engine == 'inproc' else 'the ROS graph', a.out))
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
            from uav_explorer.study.sweep import task as sweep_task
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
                    why = policy.after_write_error(e, a.out)
                    if not why:
                        raise
                    stopped.append(why)
                    break
                except ValueError as e:   # a bad archive: this trial fails (and may run again elsewhere)
                    ok, reason = False, '%s (from %s)' % (e, result.get('worker', '?'))
                    t.write_failed(trial_dir.read_summary(t.dir) or {}, reason)
                step = policy.after_trial(result['status'], ok, reason, t.attempts, a.retries, result.get('worker', '?'))
                if step.action == 'ok':
                    done += 1
                    walls.append(result['wall_s'])
                    event_text = 'ok     %s in %s on %s' % (t.name, fmt_time(result['wall_s']), result['worker'])
                elif step.action == 'retry':
                    queue.insert(0, t)
                    event_text = 'retry  %s: %s' % (t.name, reason)
                else:
                    failed += 1
                    failures.append((t.name, reason))
                    event_text = 'FAILED %s after %d attempts: %s' % (t.name, t.attempts, reason)
                progress.show(progress.line(done, failed, len(started), walls, slots), event_text)
                if step.stop:
                    stopped.append(step.stop)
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
            cluster.clear_stale()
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
        from uav_explorer.study import report
        try:
            for path in report.write_report(a.out):
                stream.write('sweep: wrote %s\n' % path)
        except ValueError as e:
            stream.write('sweep: no report: %s\n' % e)
            return 1
    return 1 if failures else 0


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
