"""Files written so that a reader never sees half of one, and read with errors that name them. ROS-free."""
import errno
import io
import json
import os
import tempfile


#: how a reason that comes from a full disk starts (a summary's, a service answer's); the sweep stops on it
DISK_FULL = 'disk full: '


def disk_full(error):
    """DISK_FULL if an OSError says the disk (or the quota) is full, else ''."""
    return DISK_FULL if getattr(error, 'errno', None) in (errno.ENOSPC, errno.EDQUOT) else ''


def write_atomic(path, text):
    """Writes text (str, or bytes) to path through a temporary file in the same folder and a rename."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix='.' + os.path.basename(path) + '.', dir=folder)
    try:
        os.chmod(tmp, 0o644)  # mkstemp's 0600 would hide results from the rest of a team
        with os.fdopen(fd, 'wb' if isinstance(text, bytes) else 'w') as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_png(path, fig, dpi=110):
    """Writes a matplotlib figure to path as PNG, atomically (the caller closes the figure)."""
    buf = io.BytesIO()
    fig.savefig(buf, format='png', dpi=dpi)
    write_atomic(path, buf.getvalue())


def read_json(path):
    """The JSON document in path, or None if there is none (or it is unreadable)."""
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def read_object(path):
    """The JSON object in path.

    Raises:
        OSError: path cannot be read. ValueError: it is not a JSON object (the message names the file).
    """
    with open(path) as f:
        try:
            doc = json.load(f)
        except ValueError as e:
            raise ValueError('%s: malformed %s (%s)' % (path, os.path.basename(path), e)) from None
    if not isinstance(doc, dict):
        raise ValueError('%s: malformed %s (not a JSON object)' % (path, os.path.basename(path)))
    return doc
