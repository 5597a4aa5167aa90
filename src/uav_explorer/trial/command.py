"""One trial as a command that a script can trust: ``rosrun uav_explorer trial world:=... seed:=...``.

``roslaunch uav_explorer experiment.launch`` exits 0 whatever became of the trial, and a node that
dies takes the trial down with a summary that only says "interrupted". This command runs the same
launch file and adds what a user's script (and the sweep) needs:

- **Refused before anything runs**, by name, exit code 2: an unknown world or strategy, a seed that
  is not a non-negative integer, a duration that is not a positive number of seconds, a boolean that
  is not true/false, an ``out`` that holds a complete trial (without ``overwrite:=true``) or that
  another running trial owns.
- **One owner per trial folder**: ``out/.lock`` is locked (flock) by this command and inherited by
  roslaunch, so a second trial into the same folder is refused while any of them is alive; the
  file names the owner (pid, host, start).
- **A node that dies is a failure, named**: roslaunch's own "REQUIRED process [x] has died" line is
  read from its output; the summary then says ``occupancy_grid died (exit -9) at t=16.75 s of 570 s``.
  A killed experiment_monitor, which leaves no summary, gets one written here. Only a stop the user
  asked for (Ctrl-C, SIGTERM, the sweep's own stop) keeps the monitor's "interrupted".
- **Nothing outlives it**: it is the child subreaper of the trial (nodes that roslaunch started in
  their own sessions are re-parented to it, not to PID 1), roslaunch dies with it
  (``PR_SET_PDEATHSIG``), and whatever of the trial is left when roslaunch exits is killed. With
  ``--die-with-parent`` it stops its trial when its own parent dies (the sweep's worker does that).
- **Exit code**: 0 the trial is ok, 1 it failed, 2 refused, 130 stopped by the user.

Every ``name:=value`` is passed on to experiment.launch. ROS-free apart from launching roslaunch."""
import argparse
import fcntl
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

import yaml

from uav_explorer.evaluation import trial_dir
from uav_explorer.trial.args import Refused, check_args, parse_args
from uav_explorer.trial.launch_log import Watch
from uav_explorer.trial.outcome import EXIT_FAILED, EXIT_OK, EXIT_REFUSED, EXIT_STOPPED, verdict
from uav_explorer.trial.processes import (MARK, PR_SET_CHILD_SUBREAPER, prctl, descendants, die_with_parent,
                                          free_port, kill_all)


#: [s] wall time roslaunch gets to stop its nodes after our SIGINT before we kill what is left
STOP_GRACE = 25.0


class Owner:
    """The lock that makes one running trial the owner of its folder.

    Raises (from the constructor):
        Refused: another live trial holds it (naming its pid, host and start), or the folder holds a
            complete trial and overwrite is False, or the folder cannot be written.
    """

    def __init__(self, folder, overwrite):
        try:
            os.makedirs(folder, exist_ok=True)
            self.fd = os.open(os.path.join(folder, '.lock'), os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as e:
            raise Refused('out:=%s: cannot write there: %s' % (folder, e.strerror or e))
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            who = os.pread(self.fd, 4096, 0).decode('utf-8', 'replace').strip() or 'unknown'
            os.close(self.fd)
            raise Refused('out:=%s: another trial is running into this folder (%s); wait for it or stop it'
                          % (folder, who))
        if trial_dir.is_complete(folder) and not overwrite:
            self.release()
            raise Refused('out:=%s: already holds a complete trial (summary.json status ok); pass '
                          'overwrite:=true to replace it' % folder)
        os.ftruncate(self.fd, 0)
        os.pwrite(self.fd, ('pid %d on %s since %s\n' % (os.getpid(), socket.gethostname(),
                                                         time.strftime('%Y-%m-%d %H:%M:%S'))).encode(), 0)

    def release(self):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None


class Run:
    """One trial: roslaunch under this process, watched, stopped and cleaned up."""

    def __init__(self, args, port=None, echo=None, pass_fds=(), master=None):
        self.args = args
        self.port = port
        self.master = master
        self.echo = echo or sys.stdout
        self.pass_fds = tuple(pass_fds)  # the owner lock, so roslaunch holds it too
        self.stopped = False
        self.proc = None

    def command(self):
        cmd = ['roslaunch']
        if self.port:
            cmd += ['-p', str(self.port)]
        return cmd + ['uav_explorer', 'experiment.launch'] + ['%s:=%s' % kv for kv in self.args.items()]

    def start(self):
        env = dict(os.environ, PYTHONUNBUFFERED='1')
        env.setdefault(MARK, '%s:%d' % (socket.gethostname(), os.getpid()))
        if self.port:  # a private master, and every node of it, on loopback only
            env.update(ROS_MASTER_URI='http://127.0.0.1:%d' % self.port, ROS_IP='127.0.0.1', ROS_HOSTNAME='localhost')
        elif self.master:
            env['ROS_MASTER_URI'] = self.master
        prctl(PR_SET_CHILD_SUBREAPER, 1)
        self.proc = subprocess.Popen(self.command(), env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, pass_fds=self.pass_fds,
                                     preexec_fn=lambda: die_with_parent(signal.SIGTERM))
        self.watch = Watch(self.proc.stdout, self.echo)

    def stop(self, *_):
        """Asks roslaunch to shut the trial down (its own SIGINT handling); the rest is in wait()."""
        self.stopped = True
        if self.proc is not None and self.proc.poll() is None:
            try:
                self.proc.send_signal(signal.SIGINT)
            except ProcessLookupError:
                pass

    def wait(self):
        stop_at = None
        while True:
            try:
                rc = self.proc.wait(0.5)
                break
            except subprocess.TimeoutExpired:
                pass
            if self.stopped and stop_at is None:
                stop_at = time.monotonic() + STOP_GRACE
            if stop_at is not None and time.monotonic() > stop_at:
                kill_all(descendants(os.getpid()), signal.SIGKILL)
        self.cleanup()
        self.watch.thread.join(5)
        return rc

    def cleanup(self):
        """Whatever of the trial is still alive once roslaunch has exited: SIGTERM, then SIGKILL."""
        left = descendants(os.getpid())
        if not left:
            return
        kill_all(left, signal.SIGTERM)
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and descendants(os.getpid()):
            time.sleep(0.2)
            self._reap()
        kill_all(descendants(os.getpid()), signal.SIGKILL)
        self._reap()

    @staticmethod
    def _reap():
        while True:
            try:
                pid, _ = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                return
            if pid == 0:
                return


def run(items, port=None, echo=None, err=None):
    """Runs one trial; returns the exit code (see the module docstring)."""
    err = err or sys.stderr
    try:
        args = check_args(parse_args(items))
    except Refused as e:
        err.write('trial: refused: %s\n' % e)
        return EXIT_REFUSED
    out = args['out'] if os.path.isabs(args['out']) else os.path.join(os.getcwd(), args['out'])
    args['out'] = out
    # from the moment the folder is taken, a Ctrl-C (or SIGTERM, SIGHUP) is a request to stop: the
    # engine stops at its first step, the graph is not started; both exit 130
    asked = []
    early = {s: signal.signal(s, lambda *_: asked.append(1)) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    try:
        return _run_owned(args, out, asked, port, echo, err)
    finally:
        for s, h in early.items():
            signal.signal(s, h)


def _run_owned(args, out, asked, port, echo, err):
    try:
        owner = Owner(out, args.get('overwrite', 'false').lower() in ('true', '1'))
    except Refused as e:
        err.write('trial: refused: %s\n' % e)
        return EXIT_REFUSED
    echo = echo or sys.stdout
    engine = args.pop('engine', 'ros')
    master = args.pop('master', '')
    echo.write('trial: running %s, %s, seed %s, %s s of sim time, into %s%s\n'
               % (args['world'], args['strategy'], args['seed'], args['duration'], out,
                  ' (in-process engine)' if engine == 'inproc' else ''))
    echo.flush()
    if engine == 'inproc':
        try:
            return run_inproc(args, echo, err, asked)
        finally:
            owner.release()
    if asked:
        owner.release()
        err.write('trial: stopped before the graph was started\n')
        return EXIT_STOPPED
    if master:  # the user's own master (master:=URI): the trial shares it
        port = None
    elif port is None or port == 0:  # a master of its own, on a free port: two trials never meet
        port = free_port()
    r = Run(args, port=port, echo=echo, pass_fds=(owner.fd,), master=master or None)
    old = {s: signal.signal(s, r.stop) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    try:
        r.start()
        rc = r.wait()
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    summary = trial_dir.read_summary(out)
    fixed, code = verdict(summary, r.watch.death, r.stopped, r.watch.t, rc)
    if fixed is not None:
        fixed.setdefault('roslaunch_exit', rc)
        for k in ('world', 'strategy', 'seed', 'duration'):
            fixed.setdefault(k, args[k] if k in ('world', 'strategy') else yaml.safe_load(args[k]))
        try:
            trial_dir.write_atomic(os.path.join(out, 'summary.json'), json.dumps(fixed, indent=2) + '\n')
        except OSError as e:
            err.write('trial: could not write %s: %s%s\n' % (os.path.join(out, 'summary.json'),
                                                            trial_dir.disk_full(e), e))
        err.write('trial: failed: %s\n' % fixed['reason'])
    elif summary is not None and summary.get('status') != 'ok':
        err.write('trial: %s: %s\n' % ('stopped' if code == EXIT_STOPPED else 'failed', summary.get('reason')))
    owner.release()
    return code


def run_inproc(args, echo, err, asked):
    """The trial in this process (uav_explorer.engine): the same checks, files and exit codes.

    asked (list): non-empty once a stop was asked for (run's signal handlers append to it). One while
    the engine is loaded and built (the scorer's grids take seconds) stops the trial at its first
    step, as one during the run does: exit code 130 and a summary that says stopped."""
    import logging
    from uav_explorer.core import params
    from uav_explorer.core.world import WorldError
    from uav_explorer.engine import launch
    from uav_explorer.engine.trial import Engine
    logging.basicConfig(level=logging.INFO, format='[%(levelname)s] %(name)s: %(message)s', stream=echo)
    logging.getLogger('uav_explorer').setLevel(logging.INFO)
    try:
        engine = Engine(launch.load(args), say=lambda text: (echo.write(text + '\n'), echo.flush()))
    except (params.ParamError, WorldError, trial_dir.TrialExists, OSError, ValueError) as e:
        err.write('trial: refused: %s\n' % e)
        return EXIT_REFUSED
    status, reason = engine.run(stop=lambda: bool(asked))
    if status == 'ok':
        return EXIT_OK
    err.write('trial: %s: %s\n' % ('stopped' if asked else 'failed', reason))
    return EXIT_STOPPED if asked else EXIT_FAILED


def main(argv=None):
    ap = argparse.ArgumentParser(prog='trial', description=__doc__.split('\n\n')[0],
                                 epilog='Exit code: 0 ok, 1 the trial failed, 2 refused, 130 stopped.')
    ap.add_argument('--port', type=int, default=0,
                    help='the port of the trial\'s own ROS master (default 0: a free one); master:=URI runs it on '
                    'a master that is already running instead')
    ap.add_argument('--die-with-parent', action='store_true',
                    help='stop the trial when the process that started this one dies')
    ap.add_argument('--orphan-cleanup', metavar='DIR',
                    help='with --die-with-parent: remove DIR at the end if the parent has died (nobody '
                    'is left to collect the trial; a sweep worker passes its private folder)')
    ap.add_argument('--parent-pid', type=int, metavar='PID',
                    help='with --die-with-parent: the pid of the process that started this one, so that a '
                    'parent that died while this one was still starting is seen too (default: the parent now)')
    ap.add_argument('args', nargs='*', metavar='name:=value', help='experiment.launch arguments')
    a = ap.parse_args(argv)
    parent = a.parent_pid or os.getppid()
    if not a.die_with_parent:
        return run(a.args, port=a.port)
    # The parent's death sends SIGTERM. Until run() puts its own handlers in place (the argument
    # checks import the world, the strategies and their parameter specs: seconds on a loaded machine)
    # Python's default would end this process on the spot, leaving the orphan folder behind.
    old = {s: signal.signal(s, _stop_before_the_trial) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        die_with_parent(signal.SIGTERM)
        if os.getppid() != parent:  # it died before the request took hold
            return EXIT_STOPPED
        return run(a.args, port=a.port)
    except _StoppedEarly:
        return EXIT_STOPPED
    finally:
        # the parent's SIGTERM may come now, after the trial: it must not end the clean-up half way
        for s in old:
            signal.signal(s, signal.SIG_IGN)
        if a.orphan_cleanup and os.getppid() != parent:
            shutil.rmtree(a.orphan_cleanup, ignore_errors=True)
        for s, h in old.items():
            signal.signal(s, h)


class _StoppedEarly(BaseException):
    """SIGTERM or SIGHUP before the trial's own handlers were in place."""


def _stop_before_the_trial(signum, frame):
    raise _StoppedEarly()


if __name__ == '__main__':
    sys.exit(main())
