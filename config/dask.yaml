# Dask settings for the processes that run trials: the sweep's embedded cluster reads this file, and
# `make setup` links it into the venv's etc/dask/, so every `dask scheduler` and `dask worker` started
# from the venv reads it too (a user's ~/.config/dask or DASK_* variables still override it).
# A trial keeps both cores of a 2-core machine busy, so what Dask does in the background comes out of
# the trials' wall time. bench/sweep.py: a scheduler and two idle workers take 5.1 % of a core with
# Dask's defaults, 0.6 % with these.
distributed:
  worker:
    profile:
      enabled: false          # the sampling profiler (every 10 ms): trials are subprocesses, not profiled
    memory:
      monitor-interval: 1s    # default 100 ms; a task here holds at most a few MB of archive
  admin:
    tick:
      interval: 1s            # default 20 ms: the event loop's blocked-loop watchdog
    system-monitor:
      interval: 2s            # default 500 ms: CPU and memory figures for the dashboard
