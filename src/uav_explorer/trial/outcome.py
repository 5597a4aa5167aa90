"""A trial's outcome: the summary it ends with and the exit code a script can trust (0 ok, 1 failed,
2 refused, 130 stopped). ROS-free."""
import re


INTERRUPTED_AT = re.compile(r'interrupted at t=(?P<t>[0-9.]+) s')
#: how experiment_monitor names a node it found dead (with roslaunch's exit code when its log had it)
DIED_AT = re.compile(r'^(?P<node>\S+) died (?:\(exit -?\d+\) )?at t=(?P<t>[0-9.]+) s')


EXIT_OK, EXIT_FAILED, EXIT_REFUSED, EXIT_STOPPED = 0, 1, 2, 130


def verdict(summary, death, stopped, t, rc=None):
    """The summary a trial ends with (None to keep what the monitor wrote) and the exit code.

    Args:
        summary (dict or None): what experiment_monitor wrote.
        death ((str, int) or None): the first node roslaunch saw die, and its exit code.
        stopped (bool): the user (or the sweep) asked the trial to stop.
        t (float or None): [s] the last sim time reported.
        rc (int or None): roslaunch's exit code.
    """
    if stopped and (summary is None or summary.get('status') != 'ok'):
        return None, EXIT_STOPPED
    if death is not None and death[0] != 'experiment_monitor':
        if summary is not None and summary.get('status') == 'ok':
            return None, EXIT_OK  # died after the trial was complete (while it shut down)
        said = str((summary or {}).get('reason', ''))
        m = INTERRUPTED_AT.search(said) or DIED_AT.match(said)
        if m and m.groupdict().get('node') not in (None, death[0]):
            m = None  # the monitor found another node dead: roslaunch's first death is the cause
        when = float(m.group('t')) if m else t
        reason = '%s died (exit %d) at %s' % (death[0], death[1],
                                              't=%.2f s' % when if when is not None else 'an unknown time')
        if m:
            reason += said[m.end():]
        out = dict(summary or {})
        out.update(status='failed', reason=reason)
        return out, EXIT_FAILED
    if summary is None:
        if death is not None:
            reason = 'experiment_monitor died (exit %d)%s and wrote no summary' % (
                death[1], ' at t=%.2f s' % t if t is not None else '')
        else:
            reason = 'roslaunch exited with %s and experiment_monitor wrote no summary' % rc
        return {'status': 'failed', 'reason': reason}, EXIT_FAILED
    return None, EXIT_OK if summary.get('status') == 'ok' else EXIT_FAILED
