"""The sweep runner without ROS: a stand-in `roslaunch` on PATH writes the trial's summary (or fails,
or hangs) as each test asks, so refusals, resumption, retries and Ctrl-C are checked in seconds."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from uav_explorer.study import sweep
from uav_explorer.study.sweep import args as sweep_args
from uav_explorer.study.sweep import progress as sweep_progress
from uav_explorer.study.sweep import results as sweep_results
from uav_explorer.core.world import load_world

pytestmark = pytest.mark.integration  # it starts processes: not in `make unit`

FAKE = textwrap.dedent('''\
    #!%s
    """Stand-in roslaunch: behaves as FAKE_MODE says for the trial in out:=..."""
    import json, os, sys, time
    args = dict(a.split(':=', 1) for a in sys.argv[1:] if ':=' in a)
    out = args['out']
    log = os.environ['FAKE_LOG']
    with open(log, 'a') as f:
        f.write('%%s/%%s/%%s %%d %%s %%s brake=%%s\\n' %% (args['world'], args['strategy'], args['seed'], os.getpid(),
                                           os.environ['ROS_MASTER_URI'],
                                           ','.join('%%s=%%s' %% (k, os.environ.get(k)) for k in sorted(os.environ)
                                                    if k.endswith(('_NUM_THREADS', 'TRIM_THRESHOLD_'))),
                                           args.get('brake')))
    mode = os.environ.get('FAKE_MODE', 'ok')
    name = '%%s/%%s/%%s' %% (args['world'], args['strategy'], args['seed'])
    attempts = open(log).read().count(name + ' ')
    if mode == 'hang':
        time.sleep(600)
    if mode == 'fail_first' and attempts == 1 and args['seed'] == '0':
        sys.exit(1)
    if mode == 'fail_always' and args['seed'] == '0':
        sys.exit(1)
    os.makedirs(out, exist_ok=True)
    s = {'status': 'ok', 'reason': '', 'world': args['world'], 'strategy': args['strategy'],
         'seed': int(args['seed']), 'duration': float(args['duration']), 'mesh_coverage': 0.5,
         'target_completeness': 0.5, 'surface_completeness': 0.5, 'collisions': 0, 'rtf': 2.0}
    if args.get('nbv_params'):
        s['nbv_text'] = open(args['nbv_params']).read()   # what the trial was given to load
    with open(os.path.join(out, 'summary.json'), 'w') as f:
        json.dump(s, f)
''') % sys.executable


@pytest.fixture
def fake(tmp_path, monkeypatch):
    bin_dir = tmp_path / 'bin'
    bin_dir.mkdir()
    exe = bin_dir / 'roslaunch'
    exe.write_text(FAKE)
    exe.chmod(0o755)
    monkeypatch.setenv('PATH', '%s:%s' % (bin_dir, os.environ['PATH']))
    monkeypatch.setenv('FAKE_LOG', str(tmp_path / 'calls.log'))
    return tmp_path


def args(out, *extra):
    a = sweep_args.parser().parse_args(['--worlds', 'single_target', '--strategies', 'random_walk', 'frontier',
                                   '--seeds', '2', '--duration', '5', '--jobs', '2', '--out', str(out),
                                   '--no-report', '--engine', 'ros'] + list(extra))
    a.timeout = a.timeout or 60.0
    return a


def calls(fake):
    path = fake / 'calls.log'
    return path.read_text().splitlines() if path.exists() else []


def test_plan_is_seed_major_so_a_partial_sweep_covers_every_cell():
    trials = sweep_args.plan(['a', 'b'], ['x', 'y'], 2)
    assert trials[:4] == [('a', 'x', 0), ('a', 'y', 0), ('b', 'x', 0), ('b', 'y', 0)]
    assert len(trials) == 8


@pytest.mark.parametrize('bad, expect', [
    (['--worlds', 'duck_pond'], 'single_target'),
    (['--strategies', 'zigzag'], 'frontier_random'),
    (['--seeds', '0'], 'seeds'),
    (['--seeds', '-3'], 'seeds'),
    (['--jobs', '0'], 'jobs'),
    (['--duration', '0'], 'duration'),
])
def test_bad_settings_are_refused_before_anything_runs(fake, bad, expect):
    a = sweep_args.parser().parse_args(['--out', str(fake / 'out')] + bad)
    a.timeout = 10.0
    with pytest.raises(sweep.SweepError, match=expect):
        sweep.run(a)
    assert calls(fake) == []


def test_unwritable_out_is_refused(fake):
    blocker = fake / 'file'
    blocker.write_text('not a directory')
    with pytest.raises(sweep.SweepError, match='not a writable directory'):
        sweep.run(args(blocker / 'out'))
    assert calls(fake) == []


def test_out_holding_trials_of_another_duration_is_refused(fake):
    out = fake / 'out'
    assert sweep.run(args(out)) == 0
    a = args(out)
    a.duration = 7.0
    with pytest.raises(sweep.SweepError, match='other settings'):
        sweep.run(a)
    (out / 'sweep.json').unlink()  # even without the sweep's record, the trials say it
    with pytest.raises(sweep.SweepError, match='duration'):
        sweep.run(a)


def test_each_trial_has_its_own_master_and_a_rerun_runs_nothing(fake, capsys):
    out = fake / 'out'
    assert sweep.run(args(out)) == 0
    first = calls(fake)
    assert len(first) == 4
    assert len({line.split()[2] for line in first}) == 4  # four masters
    for w, s, seed in sweep_args.plan(['single_target'], ['random_walk', 'frontier'], 2):
        assert json.load(open(out / w / s / str(seed) / 'summary.json'))['status'] == 'ok'
    assert sweep.run(args(out)) == 0
    assert calls(fake) == first  # nothing ran again
    assert '4 already complete, 0 to run' in capsys.readouterr().out
    # more seeds later: only the new ones run
    a = args(out)
    a.seeds = 3
    assert sweep.run(a) == 0
    assert len(calls(fake)) == 6


def test_brake_reaches_every_trial_and_is_a_setting_of_the_sweep(fake):
    out = fake / 'out'
    assert sweep.run(args(out)) == 0
    assert {line.split()[-1] for line in calls(fake)} == {'brake=None'}    # not passed: each world's file says
    with pytest.raises(sweep.SweepError, match='other settings'):
        sweep.run(args(out, '--brake'))                                   # not mixed into one sweep
    braked = fake / 'braked'
    assert sweep.run(args(braked, '--brake')) == 0
    assert {line.split()[-1] for line in calls(fake)[4:]} == {'brake=true'}
    assert json.load(open(braked / 'sweep.json'))['settings']['brake'] is True
    unbraked = fake / 'unbraked'
    assert sweep.run(args(unbraked, '--brake', 'false')) == 0
    assert {line.split()[-1] for line in calls(fake)[8:]} == {'brake=false'}
    assert json.load(open(unbraked / 'sweep.json'))['settings']['brake'] is False


VARIANT = 'frontier:\n  visit_radius: 0.3   # [m]\n'


def test_nbv_params_reach_every_trial_and_are_a_setting_of_the_sweep(fake, capsys):
    variant = fake / 'variant.yaml'
    variant.write_text(VARIANT)
    out = fake / 'out'
    assert sweep.run(args(out, '--nbv-params', str(variant))) == 0
    assert 'parameters of every trial from %s: {"frontier": {"visit_radius": 0.3}}' % variant \
        in capsys.readouterr().out
    for w, s, seed in sweep_args.plan(['single_target'], ['random_walk', 'frontier'], 2):
        assert json.load(open(out / w / s / str(seed) / 'summary.json'))['nbv_text'] == VARIANT
    assert json.load(open(out / 'sweep.json'))['settings']['nbv_params'] == {'frontier': {'visit_radius': 0.3}}
    with pytest.raises(sweep.SweepError, match='other settings'):
        sweep.run(args(out))                                # the defaults are not mixed into it
    variant.write_text(VARIANT.replace('0.3', '0.5'))
    with pytest.raises(sweep.SweepError, match='other settings'):
        sweep.run(args(out, '--nbv-params', str(variant)))   # nor the same file changed
    assert len(calls(fake)) == 4
    plain = fake / 'plain'
    assert sweep.run(args(plain)) == 0
    assert 'nbv_params' not in json.load(open(plain / 'sweep.json'))['settings']
    assert 'nbv_text' not in json.load(open(plain / 'single_target' / 'frontier' / '0' / 'summary.json'))


@pytest.mark.parametrize('text, strategies, expect', [
    (None, ['frontier'], 'cannot be read'),
    ('view_gain: [1, 2\n', ['frontier'], 'not YAML'),
    ('- view_gain\n', ['frontier'], 'expected a mapping'),
    ('', ['frontier'], 'expected a mapping'),
    ('view_gain:\n  lamda: 0.1\n', ['frontier'], '~view_gain/lamda is not a parameter of nbv_planner'),
    ('view_gain:\n  lam: -0.25\n', ['frontier'], '~view_gain/lam: must be >= 0'),
    ('view_gain:\n  yaws: 0\n', ['view_gain'], '~view_gain/yaws'),
    ('seed: 3\n', ['frontier'], '~seed is set per trial'),
    ('view_gain:\n  heights: [0.5, 7.0]\n', ['view_gain'], 'view_gain in world single_target: ~view_gain/heights: 7 m'),
])
def test_bad_nbv_params_are_refused_naming_the_file_and_key(fake, text, strategies, expect):
    variant = fake / 'variant.yaml'
    if text is not None:
        variant.write_text(text)
    a = args(fake / 'out', '--nbv-params', str(variant))
    a.strategies = strategies
    with pytest.raises(sweep.SweepError) as e:
        sweep.run(a)
    assert str(e.value).startswith('--nbv-params %s: ' % variant)
    assert expect in str(e.value)
    assert calls(fake) == []
    assert not (fake / 'out' / 'sweep.json').exists()


def test_a_failed_trial_is_retried_once(fake, monkeypatch):
    monkeypatch.setenv('FAKE_MODE', 'fail_first')
    out = fake / 'out'
    assert sweep.run(args(out)) == 0
    seed0 = [c for c in calls(fake) if c.startswith('single_target/random_walk/0 ')]
    assert len(seed0) == 2
    assert json.load(open(out / 'single_target' / 'random_walk' / '0' / 'summary.json'))['status'] == 'ok'


def test_a_trial_failing_twice_is_reported_not_dropped(fake, monkeypatch, capsys):
    monkeypatch.setenv('FAKE_MODE', 'fail_always')
    out = fake / 'out'
    assert sweep.run(args(out)) == 1
    text = capsys.readouterr().out
    assert 'FAILED single_target/random_walk/0' in text and 'FAILED single_target/frontier/0' in text
    s = json.load(open(out / 'single_target' / 'random_walk' / '0' / 'summary.json'))
    assert s['status'] == 'failed' and 'wrote no summary' in s['reason'] and s['attempts'] == 2
    # the next run tries the failed trials again, and only those
    monkeypatch.setenv('FAKE_MODE', 'ok')
    before = len(calls(fake))
    assert sweep.run(args(out)) == 0
    assert len(calls(fake)) == before + 2


def test_a_hanging_trial_times_out_and_is_killed(fake, monkeypatch):
    monkeypatch.setenv('FAKE_MODE', 'hang')
    a = args(fake / 'out', '--retries', '0')
    a.timeout = 1.0
    a.seeds = 1
    # The fake trial never ends by itself: that sweep.run returns at all is the timeout at work (a wall
    # bound here failed a loaded CI run, 46 s with a second worker slow to start, and proved no more).
    assert sweep.run(a) == 1
    for line in calls(fake):
        pid = int(line.split()[1])
        assert not os.path.exists('/proc/%d' % pid) or open('/proc/%d/stat' % pid).read().split()[2] == 'Z'
    s = json.load(open(fake / 'out' / 'single_target' / 'frontier' / '0' / 'summary.json'))
    assert s['status'] == 'failed' and '--timeout' in s['reason']


def test_ctrl_c_stops_only_its_own_trials_and_the_sweep_resumes(fake):
    out = fake / 'out'
    bystander = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])
    env = dict(os.environ, FAKE_MODE='hang')
    cmd = [sys.executable, '-m', 'uav_explorer.study.sweep', '--worlds', 'single_target', '--strategies',
           'random_walk', 'frontier', '--seeds', '1', '--duration', '5', '--jobs', '2', '--out', str(out),
           '--no-report', '--engine', 'ros']
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + 30
        while len(calls(fake)) < 2 and time.monotonic() < deadline:
            time.sleep(0.1)
        assert len(calls(fake)) == 2
        proc.send_signal(signal.SIGINT)
        text, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, text
    assert 'run the same command again' in text
    for line in calls(fake):
        pid = int(line.split()[1])
        assert not os.path.exists('/proc/%d' % pid)
    assert bystander.poll() is None  # a process it did not start lives on
    bystander.kill()
    # resumes: the interrupted trials run again
    env['FAKE_MODE'] = 'ok'
    assert subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL).returncode == 0
    assert len(calls(fake)) == 4


def test_progress_line_counts_and_eta():
    import io
    p = sweep_progress.Progress(10, io.StringIO())
    line = p.line(done=3, failed=1, running=2, walls=[100.0, 200.0], jobs=2)
    # 4 of 10 ended; 6 left at a mean 150 s per trial, 2 at a time: 450 s
    assert '4/10 trials, 1 failed, 2 running' in line and 'ETA 7m30s' in line
    assert line.startswith('[' + '#' * 12 + '.' * 18 + ']')
    assert 'ETA ?' in p.line(0, 0, 2, [], 2)
    assert sweep_progress.fmt_time(3 * 3600 + 125) == '3h02m'


def test_a_result_replaces_the_trial_folder_whole_and_unsafe_archives_are_refused(tmp_path):
    import io
    import tarfile
    from uav_explorer.study.sweep import task as sweep_task
    out = tmp_path / 'out'
    out.mkdir()
    t = sweep_results.Trial(str(out), 'single_target', 'frontier', 0, args(out))
    t.attempts = 1
    old = out / 'single_target' / 'frontier' / '0'
    old.mkdir(parents=True)
    (old / 'stale.txt').write_text('from an earlier attempt')
    work = tmp_path / 'work'
    (work / 'trial').mkdir(parents=True)
    (work / 'logs').mkdir()
    (work / 'trial' / 'summary.json').write_text('{"status": "ok"}')
    (work / 'logs' / 'trial.log').write_text('roslaunch said')
    os.symlink(str(tmp_path), str(work / 'logs' / 'latest'))   # as ROS's log/latest: absolute, left out
    t.write_result(sweep_task.pack(str(work)))
    assert not os.path.lexists(out / 'logs' / 'single_target_frontier_0' / 'attempt1' / 'latest')
    assert sorted(os.listdir(old)) == ['summary.json']
    assert (out / 'logs' / 'single_target_frontier_0' / 'attempt1' / 'trial.log').read_text() == 'roslaunch said'
    assert not [n for n in os.listdir(out) if n.startswith('.incoming-') or n.startswith('.old-')]
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode='w:gz') as tar:
        info = tarfile.TarInfo('../evil')
        tar.addfile(info, io.BytesIO(b''))
    with pytest.raises(ValueError, match='unsafe paths: ../evil'):
        t.write_result(buf.getvalue())
    assert not (tmp_path / 'evil').exists()


def test_a_bad_archive_fails_only_its_trial_which_runs_again(fake, monkeypatch, capsys):
    import io
    import tarfile
    from uav_explorer.study.sweep import task as sweep_task
    real, sent = sweep_task.pack, []

    def pack(folder):   # the first trial to end sends an archive that would write outside DIR
        if sent:
            return real(folder)
        sent.append(folder)
        buf = io.BytesIO()
        with tarfile.open(fileobj=buf, mode='w:gz') as tar:
            link = tarfile.TarInfo('trial/escape')
            link.type, link.linkname = tarfile.LNKTYPE, '/etc/passwd'
            tar.addfile(link)
        return buf.getvalue()
    monkeypatch.setattr(sweep_task, 'pack', pack)
    out = fake / 'out'
    assert sweep.run(args(out)) == 0   # the retry of that trial is ok
    text = capsys.readouterr().out
    assert 'retry  ' in text and 'unsafe paths: trial/escape (from the local cluster)' in text
    assert len(calls(fake)) == 5
    assert not [p for p in out.rglob('escape')]


def test_a_trial_on_a_dask_worker_runs_in_the_environment_of_a_shell(fake, monkeypatch):
    # what Dask's nanny sets in a worker for its own tasks made every trial 2 s slower; a value the
    # user set (another than the nanny's) is theirs and stays
    monkeypatch.setenv('MALLOC_TRIM_THRESHOLD_', '65536')
    monkeypatch.setenv('OPENBLAS_NUM_THREADS', '1')
    monkeypatch.setenv('OMP_NUM_THREADS', '3')
    assert sweep.run(args(fake / 'out', '--seeds', '1')) == 0
    envs = {line.split()[3] for line in calls(fake)}
    assert envs == {'OMP_NUM_THREADS=3'}


def test_the_version_sent_with_a_task_names_the_commit():
    from uav_explorer.study.sweep import task as sweep_task
    import re
    from uav_explorer.core import resources
    v = sweep_task.package_version()
    xml = open(os.path.join(resources.package_dir(), 'package.xml')).read()
    assert v.split('+')[0] == re.search(r'<version>([^<]+)</version>', xml).group(1)
    if os.path.isdir(os.path.join(os.path.dirname(os.path.realpath(os.path.join(resources.package_dir(),
                                                                                 'package.xml'))), '.git')):
        assert '+' in v  # a git checkout: the commit is part of it


def test_a_sweep_killed_hard_leaves_no_trial_running(fake):
    # kill -9 of the sweep (the embedded cluster's workers are its threads): each trial command gets
    # SIGTERM from the kernel (PR_SET_PDEATHSIG) and stops its roslaunch
    out = fake / 'out'
    env = dict(os.environ, FAKE_MODE='hang')
    cmd = [sys.executable, '-m', 'uav_explorer.study.sweep', '--worlds', 'single_target', '--strategies',
           'random_walk', 'frontier', '--seeds', '1', '--duration', '5', '--jobs', '2', '--out', str(out),
           '--no-report', '--engine', 'ros']
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while len(calls(fake)) < 2 and time.monotonic() < deadline:
        time.sleep(0.1)
    assert len(calls(fake)) == 2
    proc.kill()
    proc.wait()
    pids = [int(line.split()[1]) for line in calls(fake)]
    deadline = time.monotonic() + 60
    while any(os.path.exists('/proc/%d' % p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not [p for p in pids if os.path.exists('/proc/%d' % p)]
    # and the sweep can run again at once: the interrupted trials run again
    env['FAKE_MODE'] = 'ok'
    assert subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL).returncode == 0
    assert len(calls(fake)) == 4


def test_a_full_disk_stops_the_sweep_cleanly(fake, tmp_path):
    disk = tmp_path / 'disk'
    disk.mkdir()
    if subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=1m', 'tmpfs', str(disk)],
                      stderr=subprocess.DEVNULL).returncode != 0:
        pytest.skip('cannot mount a small tmpfs here (needs root): the full-disk case is not tried')
    try:
        out = disk / 'out'
        a = args(out, '--jobs', '1')
        os.makedirs(out)
        try:
            with open(disk / 'filler', 'wb') as f:   # until the disk is full
                while True:
                    f.write(b'\0' * 65536)
                    f.flush()
        except OSError:
            pass
        import io
        text = io.StringIO()
        assert sweep.run(a, stream=text) == 1
        assert 'sweep: stopped: the disk holding %s is full' % out in text.getvalue()
        assert len(calls(fake)) <= 2   # it stopped instead of running every trial into a full disk
    finally:
        subprocess.run(['umount', '-l', str(disk)])


@pytest.mark.parametrize('high', [3, 4, 5])
def test_a_low_plane_variant_is_the_default_planes_and_one_at_half_a_metre(high):
    """config/variants/view_gain_low_plane_<H>m.yaml, the studies of view_gain's height band, is a valid
    --nbv-params in every world H m high and changes only what it says: a 0.5 m plane below the
    default ones."""
    from uav_explorer.core import resources
    from uav_explorer.planning.strategies.view_gain import ViewGain
    from uav_explorer.core.world import world_names
    path = resources.config('variants/view_gain_low_plane_%dm.yaml' % high)
    worlds = [load_world(n) for n in world_names()]
    worlds = [w for w in worlds if float(w.bounds_max[2] - w.bounds_min[2]) == high]
    assert worlds
    _text, tree = sweep_args.read_nbv_params(path, [w.path for w in worlds], ['view_gain'])
    assert set(tree) == {'view_gain'} and set(tree['view_gain']) == {'heights'}
    for w in worlds:
        default = ViewGain.world_heights(float(w.bounds_min[2]), float(w.bounds_max[2]))
        assert tree['view_gain']['heights'] == [0.5] + default, w.name


def test_trials_run_in_process_unless_they_record_a_bag():
    from uav_explorer.study.sweep import task as sweep_task
    plain = sweep_args.parser().parse_args(['--out', 'x'])
    assert plain.engine == 'auto'
    spec = {'world': 'office', 'strategy': 'frontier', 'seed': 3, 'duration': 30.0, 'engine': 'inproc'}
    assert 'engine:=inproc' in sweep_task.launch_args(spec, '/tmp/t')
    assert 'engine:=ros' in sweep_task.launch_args(dict(spec, engine='ros'), '/tmp/t')


def test_record_needs_the_graph(tmp_path):
    a = sweep_args.parser().parse_args(['--worlds', 'single_target', '--strategies', 'frontier', '--out', str(tmp_path),
                                        '--record'])
    sweep_args.check_args(a)
    assert a.engine == 'ros'
    a = sweep_args.parser().parse_args(['--worlds', 'single_target', '--strategies', 'frontier', '--out', str(tmp_path),
                                        '--record', '--engine', 'inproc'])
    with pytest.raises(sweep.SweepError, match='--record needs the ROS graph'):
        sweep_args.check_args(a)


def test_first_seed_runs_fresh_seeds_and_the_trials_land_under_their_own_seed(fake):
    out = fake / 'fresh'
    assert sweep.run(args(out, '--first-seed', '10', '--seeds', '1')) == 0
    assert sorted(line.split()[0] for line in calls(fake)) == ['single_target/frontier/10', 'single_target/random_walk/10']
    assert (out / 'single_target' / 'frontier' / '10' / 'summary.json').is_file()
    with pytest.raises(sweep.SweepError, match='--first-seed must be >= 0'):
        sweep.run(args(out, '--first-seed', '-1'))


def test_a_second_sweep_on_a_folder_is_refused_naming_the_owner(tmp_path):
    import fcntl
    out = tmp_path / 'study'
    out.mkdir()
    with open(out / '.sweep.lock', 'w') as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        held.write('pid 4242 on somewhere since 2026-12-21 10:00:00\n')
        held.flush()
        a = sweep_args.parser().parse_args(['--worlds', 'single_target', '--strategies', 'frontier', '--out', str(out)])
        with pytest.raises(sweep.SweepError, match=r'another sweep is running in it \(pid 4242 on somewhere since'):
            sweep.run(a)


def test_the_folder_a_killed_worker_left_is_removed_and_no_other(fake, monkeypatch):
    # a worker killed (SIGKILL) between its trial's end and its own clean-up leaves its private folder,
    # with the trial's files; a later task, or the sweep's end, removes it, and only folders of
    # workers that no longer run on this host
    import socket
    import tempfile
    from uav_explorer.study.sweep import task as sweep_task
    tmp = fake / 'tmp'
    tmp.mkdir()
    monkeypatch.setattr(tempfile, 'tempdir', str(tmp))
    gone = subprocess.Popen(['true'])
    gone.wait()
    host = socket.gethostname()
    left = tmp / ('%s%s-%d-abc123' % (sweep_task.PREFIX, host, gone.pid))
    alive = tmp / ('%s%s-%d-def456' % (sweep_task.PREFIX, host, os.getppid()))
    elsewhere = tmp / ('%sother-host-%d-ghi789' % (sweep_task.PREFIX, gone.pid))
    for d in (left, alive, elsewhere):
        (d / 'trial').mkdir(parents=True)
        (d / 'trial' / 'map.bt').write_bytes(b'x' * 100)
    assert sweep.run(args(fake / 'out', '--seeds', '1')) == 0
    assert sorted(n for n in os.listdir(tmp) if n.startswith(sweep_task.PREFIX)) == sorted([alive.name, elsewhere.name])
