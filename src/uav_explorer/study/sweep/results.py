"""What a finished trial leaves in the sweep directory: the worker's archive written in place of the
trial's folder, the verdict, and a summary saying failed when it did. ROS-free."""
import io
import json
import os
import shutil
import tarfile
import tempfile

from uav_explorer.evaluation import trial_dir
from uav_explorer.study.sweep.args import is_done, trial_path, world_key


class Trial:
    """One trial of the sweep as the sweep sees it: where it goes, how often it was tried."""

    def __init__(self, out, world, strategy, seed, a):
        self.world, self.strategy, self.seed = world, strategy, seed
        self.dir = trial_path(out, world, strategy, seed)
        self.log_dir = os.path.join(out, 'logs', '%s_%s_%d' % (world_key(world), strategy, seed))
        self.a = a
        self.attempts = 0
        self.future = None

    @property
    def name(self):
        return '%s/%s/%d' % (world_key(self.world), self.strategy, self.seed)

    def spec(self):
        return {'name': self.name, 'world': self.world, 'strategy': self.strategy, 'seed': self.seed,
                'duration': float(self.a.duration), 'record': bool(self.a.record), 'brake': self.a.brake,
                'nbv_params': getattr(self.a, 'nbv_text', None), 'engine': self.a.engine}

    def write_result(self, tar):
        """Writes what a worker sent back (the bytes of a tar of ``trial/`` and ``logs/``): the
        trial folder replaced as a whole by one rename, the logs kept per attempt.

        Raises:
            OSError: the sweep directory cannot be written (ENOSPC: the disk is full).
            ValueError: the archive is not a readable tar, or it holds a path that would land outside
                the trial's folders (absolute, ``..``, a link, a device); nothing of it is written.
        """
        incoming = tempfile.mkdtemp(prefix='.incoming-', dir=self.a.out)
        try:
            try:
                with tarfile.open(fileobj=io.BytesIO(tar), mode='r:*') as archive:
                    members = archive.getmembers()
                    bad = [m.name for m in members if unsafe(m)]
                    if bad:
                        raise ValueError('a worker sent an archive with unsafe paths: %s' % ', '.join(bad[:3]))
                    # symbolic links (ROS's log/latest, absolute on the worker) are left out
                    archive.extractall(incoming, members=[m for m in members if not m.issym()])
            except (tarfile.TarError, EOFError) as e:
                raise ValueError('a worker sent an archive that cannot be read: %s' % e)
            got = os.path.join(incoming, 'trial')
            os.makedirs(got, exist_ok=True)
            os.makedirs(os.path.dirname(self.dir), exist_ok=True)
            old = None
            if os.path.exists(self.dir):
                old = os.path.join(self.a.out, '.old-%s' % os.path.basename(incoming))
                os.rename(self.dir, old)
            os.rename(got, self.dir)
            logs = os.path.join(incoming, 'logs')
            if os.path.isdir(logs):
                dest = os.path.join(self.log_dir, 'attempt%d' % self.attempts)
                os.makedirs(self.log_dir, exist_ok=True)
                shutil.rmtree(dest, ignore_errors=True)
                os.rename(logs, dest)
            if old:
                shutil.rmtree(old, ignore_errors=True)
        finally:
            shutil.rmtree(incoming, ignore_errors=True)

    def verdict(self, result):
        """(ok, reason) of a finished trial written into its folder."""
        s = trial_dir.read_summary(self.dir) or {}
        if is_done(s, self.a.duration) and not result.get('reason'):
            return True, ''
        reason = result.get('reason') or s.get('reason') or (
            'the trial command exited with %s and wrote no summary.json' % result.get('exit'))
        where = os.path.join(os.path.relpath(self.log_dir, self.a.out), 'attempt%d' % self.attempts, 'trial.log')
        reason = '%s (log: %s on %s)' % (reason, where, result.get('worker', '?'))
        self.write_failed(s, reason)
        return False, reason

    def write_failed(self, s, reason):
        """A failed trial keeps a summary saying so (s: what the trial wrote), so the report lists it."""
        os.makedirs(self.dir, exist_ok=True)
        s.update({'status': 'failed', 'reason': reason, 'world': self.world, 'strategy': self.strategy,
                  'seed': self.seed, 'duration': float(self.a.duration), 'attempts': self.attempts})
        trial_dir.write_atomic(os.path.join(self.dir, 'summary.json'), json.dumps(s, indent=2) + '\n')


def unsafe(member):
    """Whether a tar member could write outside the folder it is extracted into (symbolic links are
    never extracted, so they are not)."""
    if member.name.startswith('/') or '..' in member.name.split('/'):
        return True
    return not (member.isfile() or member.isdir() or member.issym())
