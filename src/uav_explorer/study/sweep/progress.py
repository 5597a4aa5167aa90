"""The sweep's one status line: redrawn in place on a terminal, a line per event otherwise. ROS-free."""
import time


def fmt_time(seconds):
    seconds = int(round(seconds))
    if seconds >= 3600:
        return '%dh%02dm' % (seconds // 3600, seconds % 3600 // 60)
    return '%dm%02ds' % (seconds // 60, seconds % 60)


class Progress:
    """One status line: redrawn in place on a terminal, a line per event otherwise."""

    def __init__(self, total, stream):
        self.total, self.stream = total, stream
        self.tty = stream.isatty()
        self.t0 = time.monotonic()

    def line(self, done, failed, running, walls, jobs):
        n = done + failed
        width = 30
        filled = int(width * n / self.total) if self.total else width
        remaining = self.total - n
        if walls:
            eta = fmt_time(sum(walls) / len(walls) * remaining / max(1, min(jobs, remaining or 1)))
        else:
            eta = '?'
        return '[%s%s] %d/%d trials, %d failed, %d running, %s elapsed, ETA %s' % (
            '#' * filled, '.' * (width - filled), n, self.total, failed, running,
            fmt_time(time.monotonic() - self.t0), eta)

    def show(self, text, event=None):
        if self.tty:
            if event:
                self.stream.write('\r\x1b[K%s\n' % event)
            self.stream.write('\r\x1b[K' + text)
        else:
            if event:
                self.stream.write('%s | %s\n' % (event, text))
        self.stream.flush()
