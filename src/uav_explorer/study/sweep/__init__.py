"""Many trials, resumable, on a Dask cluster (the reproduction study): ``make sweep ARGS='...'``.

Each world x strategy x seed trial is one Dask task (:mod:`uav_explorer.study.sweep.task`) that asks for the
worker resource ``trial=1`` and runs the ``trial`` command (uav_explorer.trial.command) in a private
folder of its worker, on its own ROS master port and ROS_HOME, so trials never see each other. By
default the cluster is embedded and local (``--jobs J``: J trials at once); ``--scheduler
tcp://HOST:PORT`` or ``--scheduler-file FILE`` sends the trials to a running cluster, whose workers
were started with ``dask worker ADDRESS --resources trial=N``. No shared filesystem is assumed: a
trial's folder and logs come back as bytes and are written into DIR (the trial folder replaced by one
rename), then released from the cluster.

A trial whose ``summary.json`` says ``ok`` for the same duration is never run again, so an
interrupted sweep picks up where it stopped; a trial that fails is run once more and then reported
(it keeps a ``summary.json`` with ``"status": "failed"`` and the reason, so it is never silently
missing from the report). A worker that dies has its trial run again elsewhere (Dask's own
rescheduling); a trial's processes die with their worker. Ctrl-C (or SIGTERM, SIGHUP) sets the
sweep's abort event: every worker stops its running trials, the queued ones are cancelled. A worker
whose package version differs from the sweep's has its trials refused, with both versions named. A
full disk stops the sweep cleanly, saying so.

Usage::

    sweep --worlds single_target multiple_targets --strategies predefined random_walk frontier
          frontier_random --seeds 10 --duration 570 --jobs 2 --out results/reproduction
    sweep ... --scheduler tcp://10.0.0.5:8786 --out results/reproduction

The report (``uav_explorer.study.report``) is written into DIR at the end.
"""
from uav_explorer.study.sweep.args import SweepError  # noqa: F401 (what a caller catches)
from uav_explorer.study.sweep.run import main, run  # noqa: F401 (the command)
