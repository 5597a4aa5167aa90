"""The trial command's own logic without ROS: argument checks, reading roslaunch's words about dead
nodes, the verdict, the folder lock, and the process tree it cleans up."""
import io
import os
import subprocess
import sys
import time

import pytest

from uav_explorer.trial import args as trial_args
from uav_explorer.trial import command as trial_command
from uav_explorer.trial import launch_log as trial_launch_log
from uav_explorer.trial import outcome as trial_outcome
from uav_explorer.trial import processes as trial_processes
@pytest.mark.parametrize('arg, expect', [
    ('duration:=-5', 'duration:=-5: must be > 0'),
    ('duration:=0', 'duration:=0: must be > 0'),
    ('duration:=nan', 'duration:=nan'),
    ('seed:=abc', "seed:=abc: expected an integer, got 'abc'"),
    ('seed:=-1', 'seed:=-1: must be >= 0'),
    ('strategy:=bogus', 'strategy:=bogus: unknown strategy'),
    ('world:=duck_pond', 'world:=duck_pond'),
    ('overwrite:=perhaps', 'overwrite:=perhaps: expected true or false'),
])
def test_bad_arguments_are_refused_by_name(arg, expect):
    with pytest.raises(trial_args.Refused, match=expect.replace('(', r'\(')):
        trial_args.check_args(trial_args.parse_args([arg]))


def test_good_arguments_pass_with_the_launch_defaults():
    a = trial_args.check_args(trial_args.parse_args(['seed:=3', 'duration:=12.5', 'world:=office']))
    assert (a['seed'], a['duration'], a['world'], a['strategy']) == ('3', '12.5', 'office', 'frontier_random')
    with pytest.raises(trial_args.Refused, match='expected name:=value'):
        trial_args.parse_args(['seed=3'])


def watch(lines):
    w = trial_launch_log.Watch(io.BytesIO(''.join(lines).encode()), io.StringIO())
    w.thread.join(5)
    return w


def test_the_first_required_death_is_the_one_named():
    w = watch(['[INFO] [1.0, 16.0]: progress: t=16/570 s sim, RTF 3.0x\n',
               '=' * 80 + 'REQUIRED process [occupancy_grid-5] has died!\n',
               'process has died [pid 4242, exit code -9, cmd /x/occupancy_grid __name:=occupancy_grid].\n',
               'log file: /tmp/occupancy_grid-5*.log\n', 'Initiating shutdown!\n',
               '[nbv_planner-7] process has died [pid 11, exit code -2, cmd x].\n'])
    assert w.death == ('occupancy_grid', -9) and w.t == 16.0


def test_a_monitor_that_finished_cleanly_is_no_death_of_a_node():
    w = watch(['REQUIRED process [experiment_monitor-9] has died!\n', 'process has finished cleanly\n'])
    assert w.death == ('experiment_monitor', 0)
    assert trial_outcome.verdict({'status': 'ok'}, w.death, False, 570.0) == (None, trial_outcome.EXIT_OK)


def test_a_dead_node_turns_interrupted_into_a_named_failure():
    s = {'status': 'failed', 'reason': 'interrupted at t=16.75 s of 570 s', 'seed': 0}
    fixed, code = trial_outcome.verdict(s, ('occupancy_grid', -9), False, 15.0)
    assert code == trial_outcome.EXIT_FAILED
    assert fixed['reason'] == 'occupancy_grid died (exit -9) at t=16.75 s of 570 s' and fixed['seed'] == 0
    # a stop asked for stays "interrupted"; a killed monitor leaves no summary: one is written
    assert trial_outcome.verdict(s, None, True, 15.0) == (None, trial_outcome.EXIT_STOPPED)
    fixed, code = trial_outcome.verdict(None, ('experiment_monitor', -9), False, 30.0)
    assert code == trial_outcome.EXIT_FAILED and fixed['status'] == 'failed'
    assert fixed['reason'] == 'experiment_monitor died (exit -9) at t=30.00 s and wrote no summary'
    # a failure of the trial's own (a stall) keeps its reason and exits 1
    stall = {'status': 'failed', 'reason': 'no progress of sim time for 60 s'}
    assert trial_outcome.verdict(stall, ('experiment_monitor', 0), False, 30.0) == (None, trial_outcome.EXIT_FAILED)


def test_the_node_the_monitor_found_dead_gets_the_exit_code_roslaunch_saw():
    s = {'status': 'failed', 'reason': 'occupancy_grid died at t=16.75 s of 570 s (its process is gone)'}
    fixed, code = trial_outcome.verdict(s, ('occupancy_grid', -9), False, 18.0)
    assert code == trial_outcome.EXIT_FAILED
    assert fixed['reason'] == 'occupancy_grid died (exit -9) at t=16.75 s of 570 s (its process is gone)'
    # under plain roslaunch nobody rewrites it: the monitor's own words name the node and the time
    assert trial_outcome.DIED_AT.match(s['reason']).group('node', 't') == ('occupancy_grid', '16.75')
    # the monitor's reason with roslaunch's exit code (read from its log) stays as it is
    s2 = {'status': 'failed', 'reason': 'occupancy_grid died (exit -9) at t=16.75 s of 570 s'}
    assert trial_outcome.verdict(s2, ('occupancy_grid', -9), False, 18.0)[0]['reason'] == s2['reason']
    # roslaunch's first death is the cause when the monitor found another one (the one that waited on it)
    fixed, _ = trial_outcome.verdict(s, ('laser_to_cloud', -9), False, 18.0)
    assert fixed['reason'] == 'laser_to_cloud died (exit -9) at t=18.00 s'


def test_one_live_trial_owns_a_folder(tmp_path):
    first = trial_command.Owner(str(tmp_path), overwrite=False)
    with pytest.raises(trial_args.Refused, match='another trial is running into this folder \\(pid %d ' % os.getpid()):
        trial_command.Owner(str(tmp_path), overwrite=False)
    first.release()
    (tmp_path / 'summary.json').write_text('{"status": "ok"}')
    with pytest.raises(trial_args.Refused, match='already holds a complete trial'):
        trial_command.Owner(str(tmp_path), overwrite=False)
    trial_command.Owner(str(tmp_path), overwrite=True).release()


@pytest.mark.integration  # it starts processes
def test_descendants_and_marks_find_the_whole_tree():
    env = dict(os.environ, **{trial_processes.MARK: 'test-%d' % os.getpid()})
    parent = subprocess.Popen([sys.executable, '-c', 'import subprocess, sys, time; '
                               'subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"]); '
                               'time.sleep(60)'], env=env)
    try:
        deadline = time.monotonic() + 20
        while len(trial_processes.descendants(parent.pid)) < 1 and time.monotonic() < deadline:
            time.sleep(0.1)
        kids = trial_processes.descendants(parent.pid)
        assert len(kids) == 1
        assert sorted(trial_processes.marked('test-%d' % os.getpid())) == sorted([parent.pid] + kids)
    finally:
        trial_processes.kill_all([parent.pid] + trial_processes.descendants(parent.pid), 9)
        parent.wait()


def test_the_last_sim_time_is_read_from_any_nodes_log_line():
    import io
    w = trial_launch_log.Watch(io.BytesIO(b''), io.StringIO())
    w.parse('[INFO] [1797869029.542393, 12.350000]: octomap_server: map saved\n')
    assert w.t == 12.35
    w.parse('[ WARN] [1797869030.0, 13.0]: sim: collision\n')
    w.parse('[INFO] [1797869029.5, 480.000000]: progress: t=480/570 s sim, RTF 2.8x\n')
    w.parse('nothing of a stamp in it\n')
    assert w.t == 480.0


def test_a_killed_monitor_is_named_with_its_sim_time():
    summary, code = trial_outcome.verdict(None, ('experiment_monitor', -9), False, 22.0)
    assert code == trial_outcome.EXIT_FAILED and summary['reason'] == \
        'experiment_monitor died (exit -9) at t=22.00 s and wrote no summary'


def test_master_must_be_a_uri_and_is_the_trial_commands_own_argument():
    with pytest.raises(trial_args.Refused, match='master:=localhost: expected a ROS master URI'):
        trial_args.check_args({'master': 'localhost'})
    assert trial_args.check_args({'master': 'http://127.0.0.1:11311'})['master'] == 'http://127.0.0.1:11311'


def test_the_first_death_in_roslaunchs_log_file_is_found_with_its_exit_code():
    from uav_explorer.core.roslaunch_log import first_death
    log = ('[roslaunch][INFO] 2026-12-21 18:04:19,100: process[occupancy_grid-4]: started with pid [18219]\n'
           '[roslaunch][ERROR] 2026-12-21 18:04:19,940: ' + '=' * 80 + 'REQUIRED process [occupancy_grid-4] has died!\n'
           'process has died [pid 18219, exit code -9, cmd /x/occupancy_grid __name:=occupancy_grid].\n'
           '[roslaunch][INFO] 2026-12-21 18:04:19,941: [nbv_planner-6] killing on exit\n')
    assert first_death(log) == ('occupancy_grid', -9)
    assert first_death('[roslaunch][INFO] ...: process[sim-1]: started with pid [1]\n') is None


def test_a_bad_nbv_params_file_is_refused_naming_the_file_and_the_line_or_the_key(tmp_path):
    bad_yaml = tmp_path / 'broken.yaml'
    bad_yaml.write_text('view_gain:\n  heights: [0.5, 1.5\n  yaws: 8\n')
    with pytest.raises(trial_args.Refused) as e:
        trial_args.check_args(trial_args.parse_args(['strategy:=view_gain', 'nbv_params:=%s' % bad_yaml]))
    assert str(bad_yaml) in str(e.value) and 'line' in str(e.value)
    typo = tmp_path / 'typo.yaml'
    typo.write_text('view_gain:\n  lamda: 0.5\n')
    with pytest.raises(trial_args.Refused) as e:
        trial_args.check_args(trial_args.parse_args(['strategy:=view_gain', 'nbv_params:=%s' % typo]))
    assert str(typo) in str(e.value) and 'lamda' in str(e.value)
