"""What a Dask worker does for one trial of a sweep (uav_explorer.study.sweep): ROS-free, no shared disk.

:func:`run_trial` is the task. It runs ``python -m uav_explorer.trial.command`` (the ``trial`` command)
in a private folder of the worker, on its own ROS master port and ROS_HOME, and returns the trial's
folder and logs as the bytes of a tar archive, so the sweep can write them wherever it runs. The
trial dies with the task's worker (``--die-with-parent``), stops when the sweep sets its abort event
(Dask's cancel alone does not stop a running subprocess), and is refused when the worker's package
version differs from the sweep's (both named).
"""
import io
import os
import shutil
import signal
import socket
import subprocess
import sys
import tarfile
import tempfile
import time
from functools import lru_cache

from uav_explorer.core import resources
from uav_explorer.trial import processes as trial_processes

#: [s] between looks at the abort event (a round trip to the scheduler)
ABORT_POLL = 1.0
#: [s] the trial gets after SIGTERM to stop (roslaunch's own SIGINT then SIGTERM steps take ~20 s)
STOP_WAIT = 45.0
#: overrides the version a worker reports (a test's way to stand for a worker of another version)
VERSION_ENV = 'UAV_EXPLORER_VERSION'
#: a trial's private folder is PREFIX + '<host>-<worker pid>-' + a random part, so that the folder of
#: a worker that was killed (its own clean-up never ran) is known for one that nobody owns any more
PREFIX = 'uav_explorer_trial_'


def clear_stale(work_root=None):
    """Removes the private folders in `work_root` (default: the system's temp folder) of workers on
    this host that no longer run: a worker killed between its trial's end and its own clean-up leaves
    its folder, with the trial's files, behind. Every task calls it before it makes its own folder,
    and the sweep has every worker call it at the end. Returns the names it removed."""
    root = work_root or tempfile.gettempdir()
    mine = _own_prefix()
    removed = []
    try:
        names = os.listdir(root)
    except OSError:
        return removed
    for name in names:
        if not name.startswith(mine):
            continue
        parts = name[len(mine):].split('-')
        if len(parts) != 2 or not parts[0].isdigit():
            continue
        pid = int(parts[0])
        if pid == os.getpid() or trial_processes.alive(pid):
            continue
        shutil.rmtree(os.path.join(root, name), ignore_errors=True)
        removed.append(name)
    return removed


def _own_prefix(pid=None):
    """PREFIX + '<this host>-', and with `pid` the worker's part too."""
    return '%s%s-%s' % (PREFIX, socket.gethostname(), '' if pid is None else '%d-' % pid)


@lru_cache(maxsize=1)
def package_version():
    """This installation's version: package.xml's version and, in a git checkout, its commit
    (``0.1.0+118de82``, ``+dirty`` when the checkout has changes)."""
    if os.environ.get(VERSION_ENV):
        return os.environ[VERSION_ENV]
    import rospkg
    root = resources.package_dir()
    try:
        version = rospkg.RosPack().get_manifest(resources.PACKAGE).version
    except rospkg.ResourceNotFound:
        version = 'unknown'
    try:
        commit = subprocess.run(['git', '-C', os.path.dirname(os.path.realpath(os.path.join(root, 'package.xml'))),
                                 'describe', '--always', '--dirty', '--abbrev=12'],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, timeout=10)
        if commit.returncode == 0 and commit.stdout.strip():
            version += '+' + commit.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pass
    return version


def worker_name():
    try:
        from distributed import get_worker
        address = get_worker().address
        return 'the local cluster' if address.startswith('inproc://') else address
    except (ImportError, ValueError):
        return socket.gethostname()


def pack(folder):
    """The bytes of a gzip'd tar of folder's contents (paths relative to it)."""
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode='w:gz', compresslevel=1) as tar:
        for name in sorted(os.listdir(folder)):
            # without symbolic links (ROS's log/latest): they name the worker's own folders
            tar.add(os.path.join(folder, name), arcname=name, filter=lambda m: None if m.issym() else m)
    return buf.getvalue()


def trial_environ(environ):
    """The environment a trial runs in: the worker's, without what Dask's nanny set in it for its
    own tasks (``distributed.nanny.pre-spawn-environ``: MALLOC_TRIM_THRESHOLD_=65536 and one BLAS
    thread). Inherited, the trial's nodes ran 2 s slower per 30 s trial (sys time +2.4 s, from
    malloc trimming), and the same trial would run differently in a sweep and from a shell. A
    variable whose value differs from the nanny's is the user's, and kept."""
    env = dict(environ)
    try:
        import dask
        added = dask.config.get('distributed.nanny.pre-spawn-environ', default={}) or {}
    except ImportError:
        added = {}
    for name, value in added.items():
        if env.get(name) == str(value):
            del env[name]
    return env


def launch_args(spec, out, nbv_file=None):
    """The trial command's name:=value arguments for a trial spec (dict: world, strategy, seed,
    duration, record, brake, nbv_params, engine), with ``nbv_file`` the file its nbv_params text was written to."""
    args = ['world:=' + spec['world'], 'strategy:=' + spec['strategy'], 'seed:=%d' % spec['seed'],
            'duration:=%g' % spec['duration'], 'out:=' + out, 'overwrite:=true',
            'record:=%s' % ('true' if spec.get('record') else 'false'), 'engine:=' + spec.get('engine', 'ros')]
    brake = spec.get('brake', 'auto')
    if brake is True or brake is False:  # a spec from before brake was three-valued
        brake = 'true' if brake else 'false'
    if brake not in (None, 'auto'):
        args.append('brake:=' + brake)
    if spec.get('nbv_params'):
        args.append('nbv_params:=' + nbv_file)
    return args


def run_trial(spec, version, abort=None, timeout=None, topic=None, work_root=None):
    """Runs one trial on this worker; returns what the sweep writes.

    Args:
        spec (dict): world, strategy, seed, duration, record, brake, nbv_params (the YAML's text or
            None), name.
        version (str): the sweep's package_version(); a different one here refuses the trial.
        abort (str or None): the name of the sweep's distributed.Event; set means stop now.
        timeout (float or None): [s] wall time after which the trial is stopped and failed.
        topic (str or None): the sweep's event topic; the trial's name is logged there as it starts.
        work_root (str or None): where the private folder goes (default: the system's temp folder).

    Returns:
        dict: status ('done', 'refused' or 'aborted'), exit (the trial command's code), reason,
        wall_s, worker, version, and tar (bytes: ``trial/`` the trial folder, ``logs/`` its logs).
    """
    started = time.time()
    mine = package_version()
    base = {'name': spec.get('name'), 'worker': worker_name(), 'version': mine, 'started': started}
    if mine != version:
        return dict(base, status='refused', exit=None, wall_s=0.0, tar=None,
                    reason='worker %s has uav_explorer %s, the sweep has %s: set up the same version on '
                           'both' % (base['worker'], mine, version))
    if topic:
        try:
            from distributed import get_worker
            get_worker().log_event(topic, spec.get('name'))
        except (ImportError, ValueError):
            pass
    event = None
    if abort:
        from distributed import Event
        event = Event(abort)
        if event.is_set():   # queued when the sweep stopped: nothing to start
            return dict(base, status='aborted', exit=None, wall_s=0.0, tar=None, reason='stopped by the sweep')
    clear_stale(work_root)
    work = tempfile.mkdtemp(prefix=_own_prefix(os.getpid()), dir=work_root)
    try:
        out, logs = os.path.join(work, 'trial'), os.path.join(work, 'logs')
        os.makedirs(logs)
        nbv_file = None
        if spec.get('nbv_params'):  # the text travels with the task: workers need not share a filesystem
            nbv_file = os.path.join(work, 'nbv_params.yaml')
            with open(nbv_file, 'w') as f:
                f.write(spec['nbv_params'])
        mark = '%s:%d:%s' % (socket.gethostname(), os.getpid(), os.path.basename(work))
        env = dict(trial_environ(os.environ), ROS_HOME=logs, ROS_LOG_DIR=os.path.join(logs, 'log'))
        env[trial_processes.MARK] = mark
        cmd = [sys.executable, '-m', 'uav_explorer.trial.command', '--port', '0', '--die-with-parent',
               '--parent-pid', str(os.getpid()), '--orphan-cleanup', work] \
            + launch_args(spec, out, nbv_file)
        with open(os.path.join(logs, 'trial.log'), 'wb') as log:
            proc = subprocess.Popen(cmd, cwd=work, env=env, stdout=log, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, start_new_session=True)
            status, reason = wait(proc, event, timeout, started, mark)
        result = dict(base, status=status, exit=proc.returncode, reason=reason, wall_s=time.time() - started)
        result['tar'] = pack(work)
        return result
    finally:
        shutil.rmtree(work, ignore_errors=True)


def wait(proc, event, timeout, started, mark):
    """Waits for the trial command; stops it on the abort event or the timeout. Returns (status, reason)."""
    next_look = time.monotonic() + ABORT_POLL
    while proc.poll() is None:
        time.sleep(0.2)
        if timeout and time.time() - started > timeout:
            stop(proc, mark)
            return 'done', 'no result after %g s wall (--timeout)' % timeout
        if event is not None and time.monotonic() >= next_look:
            next_look = time.monotonic() + ABORT_POLL
            try:
                aborted = event.is_set()
            except Exception:   # the scheduler is gone: the sweep has ended, so stop too
                aborted = True
            if aborted:
                stop(proc, mark)
                return 'aborted', 'stopped by the sweep'
    return 'done', ''


def stop(proc, mark):
    """SIGTERM to the trial command (it stops roslaunch and cleans up); if it has not ended after
    STOP_WAIT, SIGKILL to every process that carries the trial's mark."""
    try:
        proc.send_signal(signal.SIGTERM)
        proc.wait(STOP_WAIT)
    except subprocess.TimeoutExpired:
        trial_processes.kill_all(trial_processes.marked(mark), signal.SIGKILL)
        proc.wait()
    except ProcessLookupError:
        pass
