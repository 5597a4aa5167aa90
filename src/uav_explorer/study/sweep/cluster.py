"""The Dask cluster a sweep's trials run on: an embedded local one or a running scheduler's workers. ROS-free."""
import os
import time

import yaml

from uav_explorer.core import resources
from uav_explorer.study.sweep.args import SweepError


#: [s] to reach a scheduler given with --scheduler / --scheduler-file
CONNECT_TIMEOUT = 10


#: Where the embedded cluster listens. processes=False: scheduler, worker and client talk in-process
#: (inproc://), no port at all. But each still starts an HTTP server (health, prometheus, info pages;
#: no dashboard), on every interface by default: the scheduler's on 8787 (or any port if taken), the
#: worker's on any port. Bound here to loopback, on a free port.
LOCAL_LISTEN = {'dashboard_address': None, 'scheduler_kwargs': {'dashboard_address': '127.0.0.1:0'},
                'worker_dashboard_address': '127.0.0.1:0'}


#: [s] for the running trials to stop after Ctrl-C (each stops its roslaunch) before they are cancelled
STOP_WAIT = 60.0


class Cluster:
    """The Dask cluster trials run on: an embedded local one (``--jobs J``: J trials at once; in-process,
    see LOCAL_LISTEN) or a running one (``--scheduler`` / ``--scheduler-file``, with ``--tls DIR`` a TLS
    one), whose workers offer the resource ``trial``.

    Raises (from the constructor):
        SweepError: the scheduler cannot be reached within CONNECT_TIMEOUT (naming the address), or
            no worker offering ``trial`` joins within ``--worker-wait`` seconds.
    """

    def __init__(self, a):
        import logging
        from distributed import Client
        logging.getLogger('distributed').setLevel(logging.ERROR)
        self.local = None
        self.where = a.scheduler or a.scheduler_file
        if self.where:
            security = None
            if getattr(a, 'tls', None):   # the sweep shows the cluster's certificate, trusts only its CA
                from uav_explorer.study.sweep import tls   # not at the top: python -m ...sweep.tls imports this package
                try:
                    security = tls.security(a.tls)
                except tls.TLSError as e:
                    raise SweepError('--tls %s: %s' % (a.tls, e))
            try:
                if a.scheduler:
                    self.client = Client(a.scheduler, timeout=CONNECT_TIMEOUT, security=security)
                else:
                    if not os.path.isfile(a.scheduler_file):
                        raise SweepError('--scheduler-file %s: no such file' % a.scheduler_file)
                    self.client = Client(scheduler_file=a.scheduler_file, timeout=CONNECT_TIMEOUT, security=security)
            except SweepError:
                raise
            except Exception as e:  # OSError, TimeoutError, a malformed address or file
                raise SweepError('%s %s: cannot reach the Dask scheduler within %d s (%s)'
                                 % ('--scheduler' if a.scheduler else '--scheduler-file', self.where,
                                    CONNECT_TIMEOUT, str(e).splitlines()[0] if str(e) else type(e).__name__))
        else:
            import dask
            from distributed import LocalCluster
            # config/dask.yaml: Dask's timers and profiler would take CPU from the trials
            with open(resources.config('dask.yaml')) as f:
                dask.config.update(dask.config.config, yaml.safe_load(f), priority='new')
            self.local = LocalCluster(n_workers=1, threads_per_worker=a.jobs, processes=False,
                                      resources={'trial': a.jobs}, **LOCAL_LISTEN)
            self.client = Client(self.local)
            self.where = 'an embedded local cluster'
        deadline = time.monotonic() + a.worker_wait
        while self.slots() == 0:
            if time.monotonic() > deadline:
                self.close()
                raise SweepError('the cluster at %s has no worker offering the resource "trial" (after %g s); '
                                 'start workers with: dask worker ADDRESS --resources trial=N'
                                 % (self.where, a.worker_wait))
            time.sleep(0.5)

    def slots(self):
        """How many trials the cluster's workers can run at once (the sum of their ``trial``)."""
        try:
            workers = self.client.scheduler_info(n_workers=-1)['workers'].values()
        except TypeError:   # an older distributed without n_workers
            workers = self.client.scheduler_info()['workers'].values()
        except Exception:
            return 0
        return int(sum(w.get('resources', {}).get('trial', 0) for w in workers))

    def clear_stale(self):
        """Has every worker remove the private folders that killed workers of its host left
        (task.clear_stale): a worker that is restarted after a SIGKILL may get no task again."""
        from uav_explorer.study.sweep import task
        try:
            self.client.run(task.clear_stale)
        except Exception:   # a worker or the scheduler gone: nothing to clear there
            pass

    def close(self):
        for thing in (self.client, self.local):
            if thing is not None:
                try:
                    thing.close()
                except Exception:
                    pass


def stop_all(cluster, event, pending):
    """Stops every trial of the sweep still on the cluster: the abort event stops the running ones
    (each task stops its trial and returns), then the rest are cancelled."""
    try:
        event.set()
    except Exception:
        pass
    deadline = time.monotonic() + STOP_WAIT
    futures = [t.future for t in pending.values() if t.future is not None]
    while time.monotonic() < deadline and not all(f.done() for f in futures):
        time.sleep(0.5)
    try:
        cluster.client.cancel(futures, force=True)
    except Exception:
        pass
