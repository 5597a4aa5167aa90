"""The sweep's policy after a trial ends (uav_explorer.study.sweep.policy): count, retry, give up, stop."""
import errno

from uav_explorer.core.files import DISK_FULL
from uav_explorer.study.sweep.policy import after_trial, after_write_error


def test_an_ok_trial_is_counted_whatever_its_attempt():
    assert after_trial('done', True, '', 1, 1) == ('ok', '')
    assert after_trial('done', True, '', 2, 1) == ('ok', '')


def test_a_failed_trial_runs_again_until_its_retries_are_spent():
    assert after_trial('done', False, 'sim died (exit 1)', 1, 1).action == 'retry'
    assert after_trial('done', False, 'sim died (exit 1)', 2, 1).action == 'failed'
    assert after_trial('done', False, 'sim died (exit 1)', 1, 0).action == 'failed'
    assert after_trial('done', False, 'sim died (exit 1)', 3, 5).action == 'retry'
    assert after_trial('done', False, 'x', 1, 1).stop == ''


def test_a_refused_trial_is_not_run_again_and_the_sweep_goes_on():
    step = after_trial('refused', False, 'worker w has uav_explorer 0.1, the sweep has 0.2', 1, 3)
    assert step == ('failed', '')


def test_a_full_disk_fails_the_trial_without_a_retry_and_stops_the_sweep_naming_the_worker():
    step = after_trial('done', False, DISK_FULL + 'cannot write map.bt', 1, 3, where='tcp://10.0.0.2:4000')
    assert step.action == 'failed'
    assert 'disk full on tcp://10.0.0.2:4000' in step.stop and 'run the same command again' in step.stop


def test_an_aborted_trial_is_neither_counted_nor_run_again():
    assert after_trial('aborted', False, 'stopped by the sweep', 1, 1) == ('skip', '')


def test_a_sweep_directory_that_cannot_be_written_stops_the_sweep_only_when_the_disk_is_full():
    full = OSError(errno.ENOSPC, 'No space left on device')
    assert 'the disk holding /data/study is full' in after_write_error(full, '/data/study')
    assert after_write_error(OSError(errno.EACCES, 'Permission denied'), '/data/study') == ''
