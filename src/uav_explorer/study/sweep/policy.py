"""What the sweep does with a trial that has ended: count it, run it again, or give up on it — and
whether the whole sweep must stop. A pure function of the trial's outcome, ROS-free.

- ok: counted.
- failed: run again while it has had at most ``retries`` attempts more than the first — unless another
  try would end the same way: a trial refused by its worker (another package version) or one that
  found the disk full.
- a full disk (the trial's own reason, or the sweep directory that cannot be written) stops the sweep,
  which can be run again once there is space: nothing that is done is run again.
- aborted (the sweep is stopping): neither counted nor run again.
"""
import collections

from uav_explorer.core.files import DISK_FULL, disk_full

#: action: 'ok', 'retry', 'failed' or 'skip'; stop: '' or why the sweep stops after this trial
Step = collections.namedtuple('Step', 'action stop')


def after_trial(status, ok, reason, attempts, retries, where='?'):
    """The step after one trial's result.

    Args:
        status (str): the task's status: 'done', 'refused' or 'aborted'.
        ok (bool): the trial is complete and ok. reason (str): why not.
        attempts (int): how often it has run, this time included. retries (int): ``--retries``.
        where (str): the worker, for the message.

    Returns:
        Step.
    """
    if status == 'aborted':
        return Step('skip', '')
    if ok:
        return Step('ok', '')
    full = str(reason).startswith(DISK_FULL)
    final = status == 'refused' or full  # another try would be refused the same way, or meet the same disk
    stop = ('a trial found the disk full on %s: free space and run the same command again' % where) if full else ''
    return Step('retry' if attempts <= retries and not final else 'failed', stop)


def after_write_error(error, out):
    """Why the sweep stops when writing a trial's result into ``out`` raised `error` (an OSError), or ''
    when it is not a full disk (the caller raises it then: a bug, not a condition to work around)."""
    if disk_full(error):
        return 'the disk holding %s is full (%s): free space and run the same command again' % (out, error)
    return ''
