"""The in-process engine (uav_explorer.engine): a trial's files, a component that raises, a stop, a full
disk, and the trial command's refusals and exit codes with engine:=inproc."""
import errno
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from uav_explorer.components import octomap_server
from uav_explorer.core import files, machine
from uav_explorer.engine import launch
from uav_explorer.engine.trial import Engine
from uav_explorer.trial import processes as trial_processes

pytestmark = pytest.mark.integration  # it runs trials: not in `make unit`


def engine(out, **args):
    args = dict({'duration': '3', 'out': str(out)}, **args)
    return Engine(launch.load(args), say=lambda text: None)


def left_over(folder):
    """Temporary files a write left (write_atomic's start with a dot)."""
    return [n for _, _, names in os.walk(folder) for n in names if n.startswith('.') and n != '.lock']


def test_a_short_trial_writes_every_file_and_says_which_engine_ran_it(tmp_path):
    out = tmp_path / 'trial'
    assert engine(out).run() == ('ok', '')
    for name in ('summary.json', 'coverage.csv', 'map.bt', 'reconstruction.ply', 'overview.png', 'targets/duck.ply'):
        assert (out / name).stat().st_size > 0, name
    s = json.load(open(out / 'summary.json'))
    assert s['status'] == 'ok' and s['engine'] == 'inproc' and s['duration'] == 3.0
    assert set(s['components_cpu_s']) >= {'sim', 'octomap_server', 'occupancy_grid', 'nbv_planner', 'controller',
                                          'experiment_monitor', 'laser_to_cloud', 'astar_planner'}
    assert s['components_cpu_s']['sim'] > 0 and not left_over(out)
    assert s['versions']['cpu'] == machine.cpu_kind()   # which kernels ran: records agree to the bit on one kind


def test_a_component_that_raises_fails_the_trial_naming_it_and_nothing_is_half_written(tmp_path, monkeypatch):
    real = octomap_server.OctomapMap.insert

    def insert(self, origin, points, returned):
        if self.inserter.pending > 20:
            raise RuntimeError('the tree is gone')
        return real(self, origin, points, returned)
    monkeypatch.setattr(octomap_server.OctomapMap, 'insert', insert)
    out = tmp_path / 'trial'
    status, reason = engine(out).run()
    assert status == 'failed'
    assert reason.startswith('octomap_server raised RuntimeError: the tree is gone at t=0.5')
    s = json.load(open(out / 'summary.json'))
    assert s['status'] == 'failed' and s['reason'] == reason
    assert not (out / 'map.bt').exists() and (out / 'coverage.csv').exists() and not left_over(out)


def test_a_stop_asked_for_ends_the_trial_as_interrupted(tmp_path):
    out = tmp_path / 'trial'
    status, reason = engine(out).run(stop=lambda: True)
    assert status == 'failed' and reason.startswith('interrupted at t=')
    assert json.load(open(out / 'summary.json'))['reason'] == reason


def test_a_full_disk_never_reports_a_map_as_saved(tmp_path, monkeypatch):
    real = files.write_atomic

    def write(path, data):
        if path.endswith('map.bt'):
            raise OSError(errno.ENOSPC, 'No space left on device')
        return real(path, data)
    monkeypatch.setattr(files, 'write_atomic', write)
    out = tmp_path / 'trial'
    status, reason = engine(out).run()
    assert status == 'failed' and reason.startswith(files.DISK_FULL + 'octomap_server could not save the map')
    assert not (out / 'map.bt').exists() and json.load(open(out / 'summary.json'))['status'] == 'failed'


@pytest.mark.parametrize('name', ['reconstruction.ply', 'duck.ply', 'overview.png'])
def test_a_promised_file_that_cannot_be_written_fails_the_trial_naming_it(tmp_path, monkeypatch, name):
    real = files.write_atomic

    def write(path, data):
        if path.endswith(name):
            raise OSError(errno.ENOSPC, 'No space left on device')
        return real(path, data)
    monkeypatch.setattr(files, 'write_atomic', write)
    out = tmp_path / 'trial'
    status, reason = engine(out).run()
    assert status == 'failed' and reason.startswith(files.DISK_FULL + 'cannot write ') and name in reason
    s = json.load(open(out / 'summary.json'))
    assert s['status'] == 'failed' and s['reason'] == reason and not left_over(out)


def trial(*args, **kw):
    return subprocess.run([sys.executable, '-m', 'uav_explorer.trial.command', 'engine:=inproc'] + list(args),
                          capture_output=True, text=True, timeout=300, **kw)


def test_the_trial_command_refuses_what_only_the_graph_does_and_bad_values_with_exit_2(tmp_path):
    for arg, words in (('gui:=true', 'only the ROS graph'), ('record:=true', 'only the ROS graph'),
                       ('duration:=-1', 'duration:=-1'), ('duraton:=5', "did you mean 'duration'"),
                       ('engine:=fast', 'engine:=fast')):
        proc = trial('out:=%s' % (tmp_path / 'x'), arg) if not arg.startswith('engine') else subprocess.run(
            [sys.executable, '-m', 'uav_explorer.trial.command', arg, 'out:=%s' % (tmp_path / 'x')],
            capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2 and words in proc.stderr, (arg, proc.stderr)


def test_the_trial_command_exits_0_for_an_ok_trial_and_130_when_stopped(tmp_path):
    ok = trial('out:=%s' % (tmp_path / 'ok'), 'duration:=2')
    assert ok.returncode == 0, ok.stderr
    assert json.load(open(tmp_path / 'ok' / 'summary.json'))['status'] == 'ok'
    proc = subprocess.Popen([sys.executable, '-m', 'uav_explorer.trial.command', 'engine:=inproc',
                             'out:=%s' % (tmp_path / 'stop'), 'duration:=300'], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not os.path.exists(tmp_path / 'stop' / '.lock') and time.monotonic() < deadline:
        time.sleep(0.2)
    time.sleep(8)  # well into the trial
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    s = json.load(open(tmp_path / 'stop' / 'summary.json'))
    assert s['status'] == 'failed' and s['reason'].startswith('interrupted at t=')


@pytest.mark.parametrize('engine_name', ['inproc', 'ros'])
def test_a_ctrl_c_as_the_folder_is_taken_stops_the_trial_with_exit_130(tmp_path, monkeypatch, capsys, engine_name):
    # the moment the previous test can only hit by chance: the signal arrives while the folder's lock is
    # written, before anything of the trial is built
    from uav_explorer.trial import command
    taken = command.Owner.__init__

    def take_then_ctrl_c(self, *a, **kw):
        taken(self, *a, **kw)
        os.kill(os.getpid(), signal.SIGINT)
    monkeypatch.setattr(command.Owner, '__init__', take_then_ctrl_c)
    monkeypatch.setattr(command, 'Run', None)  # the graph must not be started
    out = tmp_path / 'stop'
    before = signal.getsignal(signal.SIGINT)  # Python's own, or SIG_IGN in a job started in the background
    assert command.run(['engine:=' + engine_name, 'out:=%s' % out, 'duration:=300']) == 130
    assert signal.getsignal(signal.SIGINT) is before  # handed back
    err = capsys.readouterr().err
    assert 'Traceback' not in err and 'stopped' in err
    if engine_name == 'inproc':  # the engine stops at its first step and says so
        s = json.load(open(out / 'summary.json'))
        assert s['status'] == 'failed' and s['reason'].startswith('interrupted at t=')
    else:
        assert not (out / 'summary.json').exists()


def test_a_ctrl_c_while_the_engine_is_being_built_stops_the_trial_with_exit_130(tmp_path):
    proc = subprocess.Popen([sys.executable, '-m', 'uav_explorer.trial.command', 'engine:=inproc',
                             'out:=%s' % (tmp_path / 'stop'), 'duration:=300'], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not os.path.exists(tmp_path / 'stop' / '.lock') and time.monotonic() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)  # the folder is taken: the scorer and the simulator are being built
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert 'Traceback' not in err
    s = json.load(open(tmp_path / 'stop' / 'summary.json'))
    assert s['status'] == 'failed' and s['reason'].startswith('interrupted at t=')


@pytest.mark.parametrize('after', [0.0, 0.5, 1.5, 4.0])
def test_a_trial_whose_sweep_worker_dies_removes_its_private_folder_whenever_it_dies(tmp_path, after):
    # what a sweep task does: the trial command in a private folder, told to die with the worker and to
    # remove the folder then. The worker dies `after` s in: while the trial command imports, checks its
    # arguments, builds the engine or runs the trial; in each case nothing of it may be left behind.
    work = tmp_path / 'uav_explorer_trial_x'
    work.mkdir()
    worker = subprocess.run(
        [sys.executable, '-c', 'import subprocess, sys, time, os\n'
         'p = subprocess.Popen([sys.executable, "-m", "uav_explorer.trial.command", "--die-with-parent", '
         '"--parent-pid", str(os.getpid()), "--orphan-cleanup", sys.argv[1], "engine:=inproc", "duration:=300", "out:=" + sys.argv[1] + "/trial"], '
         'stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)\n'
         'print(p.pid, flush=True); time.sleep(float(sys.argv[2])); os._exit(0)\n', str(work), str(after)],
        capture_output=True, text=True, timeout=60)
    pid = int(worker.stdout.split()[0])
    deadline = time.monotonic() + 60
    while (trial_processes.alive(pid) or work.exists()) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not trial_processes.alive(pid), 'the trial command lives on after its worker died'
    assert not work.exists(), 'the private folder is left: %s' % sorted(os.listdir(work))
