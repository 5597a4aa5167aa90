"""Linux process control for a trial: die with the parent, the child subreaper, the processes a trial
left, and a free port for a private master. ROS-free."""
import ctypes
import signal
import os
import socket


#: prctl(2) options
PR_SET_PDEATHSIG = 1


PR_SET_CHILD_SUBREAPER = 36


#: the environment variable every process of a trial carries (tests find strays by it)
MARK = 'UAV_EXPLORER_TRIAL'


def prctl(option, value):
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(option, value, 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def die_with_parent(sig=signal.SIGTERM):
    """Asks the kernel to send `sig` to this process when its parent dies (Linux; False elsewhere)."""
    return prctl(PR_SET_PDEATHSIG, int(sig))


def free_port():
    """A TCP port nobody listens on now (for a private ROS master)."""
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def alive(pid):
    """Whether process `pid` runs (from /proc: a zombie does not; one whose stat cannot be read as
    expected counts as running, so that nothing of it is taken for left behind)."""
    try:
        with open('/proc/%d/stat' % pid) as f:
            stat = f.read()
    except OSError:
        return False
    fields = stat[stat.rfind(')') + 2:].split()
    return not fields or fields[0] != 'Z'


def descendants(root):
    """The pids of every living descendant of `root` (from /proc), deepest last."""
    children = {}
    for entry in os.listdir('/proc'):
        if not entry.isdigit():
            continue
        try:
            with open('/proc/%s/stat' % entry) as f:
                stat = f.read()
        except OSError:
            continue
        fields = stat[stat.rfind(')') + 2:].split()
        if fields[0] == 'Z':
            continue
        children.setdefault(int(fields[1]), []).append(int(entry))
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        for c in children.get(pid, ()):
            out.append(c)
            todo.append(c)
    return out


def environ_pids(match):
    """The pids (but this process's) whose environment's ``NAME=value`` entries (a list of bytes)
    `match` accepts."""
    out = []
    for entry in os.listdir('/proc'):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            with open('/proc/%s/environ' % entry, 'rb') as f:
                if match(f.read().split(b'\0')):
                    out.append(int(entry))
        except OSError:
            continue
    return out


def marked(mark):
    """The pids of every process whose environment carries ``UAV_EXPLORER_TRIAL=mark``."""
    needle = ('%s=%s' % (MARK, mark)).encode()
    return environ_pids(lambda env: needle in env)


def kill_all(pids, sig):
    for pid in pids:
        try:
            os.kill(pid, sig)
        except (ProcessLookupError, PermissionError):
            pass
