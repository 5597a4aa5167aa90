"""What roslaunch's output says of a trial: the first node that died (and its exit code) and the last sim
time the monitor reported. ROS-free: it reads the text."""
import re
import threading


from uav_explorer.core.roslaunch_log import Deaths


PROGRESS_AT = re.compile(r'progress: t=(?P<t>[0-9.]+)/')


#: a rospy log line's stamps: [LEVEL] [wall, sim]: the node's sim time when it logged
LOGGED_AT = re.compile(r'^\[\s*[A-Z]+\]\s*\[\s*\d+\.\d+,\s*(?P<t>\d+\.\d+)\]')


class Watch:
    """Reads roslaunch's output: echoes it and remembers the first death and the last sim time."""

    def __init__(self, stream, echo):
        self.stream, self.echo = stream, echo
        self.death = None           # (node name, exit code or None for exit 0)
        self.t = None               # [s] the last sim time a node logged (a progress line, any log line)
        self.deaths = Deaths()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        for raw in iter(self.stream.readline, b''):
            line = raw.decode('utf-8', 'replace')
            try:
                self.echo.write(line)
                self.echo.flush()
            except (OSError, ValueError):
                pass
            self.parse(line)

    def parse(self, line):
        for pattern in (PROGRESS_AT, LOGGED_AT):
            m = pattern.search(line)
            if m:
                self.t = max(self.t or 0.0, float(m.group('t')))
        self.deaths.feed(line)
        self.death = self.deaths.death
