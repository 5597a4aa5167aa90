#!/usr/bin/env python3
"""Does a task cost more CPU-seconds when the other core is busy too? A fixed amount of work, run
alone and then as two copies side by side (one per core), measured by the CPU-seconds of each copy.

A sweep runs two trials at a time on two cores. If the machine's two cores are two full cores, a copy
beside another costs what it costs alone (ratio 1.0) and two trials at a time take half the wall of
one after the other. If they share one physical core (hyper-threads) or its caches and memory
bandwidth, the ratio rises above 1, and so does every trial's CPU in a sweep. Three kinds of work,
like a trial's: pure Python (rospy's (de)serialisation and callbacks), numpy on small arrays (the
flight controller, the ray traversal's set-up), and numpy streaming arrays larger than the caches
(map updates); and two processes handing a message back and forth (lock-step), where "alone" is one
such pair and "side by side" two pairs, four processes on two cores.

Usage::

    python bench/cores.py [--repeats 3] [--seconds 3]

Prints the machine, the load average, and one line per kind of work: the median CPU-seconds of a
copy alone and of each of two side by side, and their ratio. Run it on a quiet machine: other load
on the cores makes both figures, and the ratio, larger.
"""
import argparse
import multiprocessing
import os
import resource
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.machine import describe  # noqa: E402


def python_work(n):
    s = 0
    for i in range(n):
        s += (i * 7) % 13
    return s


def small_numpy_work(n):
    v = np.array([0.3, -0.2, 0.9])
    m = np.eye(3) * 1.01
    for _ in range(n):
        v = m @ v
        v = v / np.linalg.norm(v)
    return float(v[0])


def streaming_work(n):
    a = np.ones(8 * 1024 * 1024)            # 64 MiB: far beyond the caches
    b = np.empty_like(a)
    for _ in range(n):
        np.multiply(a, 1.000001, out=b)
        np.add(b, 1.0, out=a)
    return float(a[0])


def ping_pong_work(n):
    """Lock-step in miniature: this process and a partner hand a small message back and forth over a
    socket, each waiting for the other (as the sim and the nodes do at every sync point). The
    CPU-seconds are both processes'."""
    import socket
    a, b = socket.socketpair()
    pid = os.fork()
    if pid == 0:
        a.close()
        for _ in range(n):
            b.sendall(b.recv(64))
        os._exit(0)
    b.close()
    msg = b'x' * 64
    for _ in range(n):
        a.sendall(msg)
        a.recv(64)
    os.waitpid(pid, 0)
    return 0


KINDS = {'pure Python loop': (python_work, 2_000_000),
         'numpy on 3-vectors': (small_numpy_work, 40_000),
         'numpy streaming 64 MiB arrays': (streaming_work, 6),
         'ping-pong of two processes': (ping_pong_work, 20_000)}


def cpu_seconds():
    """User + system CPU-seconds of this process and of its waited-for children (the ping-pong
    partner)."""
    ru, rc = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime + rc.ru_utime + rc.ru_stime


def child(kind, reps, start, out):
    fn, n = KINDS[kind]
    start.wait()
    before = cpu_seconds()          # the work only, not the process's start
    fn(n * reps)
    out.put(cpu_seconds() - before)


def run(kind, copies, reps):
    """CPU-seconds of each of `copies` processes started together."""
    ctx = multiprocessing.get_context('fork')
    start, out = ctx.Event(), ctx.Queue()
    procs = [ctx.Process(target=child, args=(kind, reps, start, out)) for _ in range(copies)]
    for p in procs:
        p.start()
    time.sleep(0.2)
    start.set()
    results = [out.get() for _ in procs]
    for p in procs:
        p.join()
    return results


def calibrate(kind, seconds):
    """How many units of the kind's work take about `seconds` of CPU alone."""
    cpu = run(kind, 1, 1)[0]
    return max(1, int(round(seconds / max(cpu, 1e-3))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--repeats', type=int, default=3, help='runs of each measurement (medians)')
    ap.add_argument('--seconds', type=float, default=3.0, help='CPU-seconds of one copy alone, about')
    a = ap.parse_args()
    print('%s; load average %.2f' % (describe(), os.getloadavg()[0]))
    for kind in KINDS:
        reps = calibrate(kind, a.seconds)
        alone, side = [], []
        for _ in range(a.repeats):
            alone.extend(run(kind, 1, reps))
            side.extend(run(kind, 2, reps))
        m1, m2 = statistics.median(alone), statistics.median(side)
        print('%-30s alone %.2f CPU-s, two side by side %.2f CPU-s each (median of %d and %d): ratio %.2f'
              % (kind, m1, m2, len(alone), len(side), m2 / m1))


if __name__ == '__main__':
    main()
