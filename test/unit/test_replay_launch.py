"""replay.launch refuses a bag that does not exist or is not a rosbag before anything starts (no
master needed: roslaunch stops while it reads the file), with exit code 1 and the path named."""
import pytest
import os
import subprocess

pytestmark = pytest.mark.integration  # it starts processes: not in `make unit`


def replay(bag, tmp_path):
    return subprocess.run(['roslaunch', 'uav_explorer', 'replay.launch', 'bag:=%s' % bag, 'rviz:=false'],
                          capture_output=True, text=True, timeout=60, cwd=str(tmp_path), stdin=subprocess.DEVNULL,
                          env=dict(os.environ, ROS_HOME=str(tmp_path), PWD=str(tmp_path)))  # as a shell there


def test_a_missing_bag_is_refused(tmp_path):
    r = replay('nowhere/run.bag', tmp_path)
    assert r.returncode == 1
    assert 'No such file or directory' in r.stdout + r.stderr
    assert str(tmp_path / 'nowhere' / 'run.bag') in r.stdout + r.stderr  # relative to where it was typed


def test_a_file_that_is_not_a_bag_is_refused(tmp_path):
    (tmp_path / 'notes.bag').write_text('these are not the scans you are looking for\n')
    r = replay(str(tmp_path / 'notes.bag'), tmp_path)
    assert r.returncode == 1
    assert '%s is not a rosbag' % (tmp_path / 'notes.bag') in r.stdout + r.stderr
