"""What roslaunch's own words say of its nodes: the first one that died and its exit code. ROS-free (it
reads text: roslaunch's screen output, which the trial command reads, or its log file, which
experiment_monitor reads under plain roslaunch)."""
import re

#: roslaunch's own words (roslaunch/pmon.py, nodeprocess.py)
REQUIRED_DIED = re.compile(r'REQUIRED process \[(?P<name>[^\]]+)\] has died!')
DIED = re.compile(r'process has died \[pid (?P<pid>\d+), exit code (?P<code>-?\d+)')
CLEAN = 'process has finished cleanly'
OPTIONAL_DIED = re.compile(r'^\[(?P<name>[^\]]+)\] process has died \[pid \d+, exit code (?P<code>-?\d+)')


def node_name(process):
    """roslaunch's process name (``occupancy_grid-5``) as the node's name."""
    return re.sub(r'-\d+$', '', process)


class Deaths:
    """Fed roslaunch's lines one by one, remembers the first node that died: ``death`` is (node name,
    exit code), 0 for one that finished cleanly, or None."""

    def __init__(self):
        self.death = None
        self._pending = None

    def feed(self, line):
        if self._pending is not None:
            m = DIED.search(line)
            if m or CLEAN in line:
                if self.death is None:
                    self.death = (self._pending, int(m.group('code')) if m else 0)
                self._pending = None
            return
        m = REQUIRED_DIED.search(line)
        if m:
            self._pending = node_name(m.group('name'))
            return
        m = OPTIONAL_DIED.search(line)
        if m and self.death is None and node_name(m.group('name')) != 'rviz':
            self.death = (node_name(m.group('name')), int(m.group('code')))


def first_death(text):
    """(node, exit code) of the first node roslaunch saw die in `text`, or None."""
    d = Deaths()
    for line in text.splitlines():
        d.feed(line)
    return d.death
