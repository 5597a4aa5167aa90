#!/usr/bin/env python3
"""Benchmark (issue: the simulator): real-time factor of the sim alone and of sim + laser_to_cloud
over >= 60 s of sim time, and the ray cast per scan. Targets on 2 cores: >= 30x, >= 15x."""
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.launching import run_until_sim_stops  # noqa: E402
from bench.machine import describe  # noqa: E402

from uav_explorer.sim.simulator import Simulator  # noqa: E402
from uav_explorer.core.world import load_world  # noqa: E402

SIM_SECONDS = 60


def step_and_cast_ms():
    """Medians [ms] of one physics step (flight controller + pybullet) and one scan, on one thread
    (config/sim.yaml's ray_threads), as the sim node runs them."""
    sim = Simulator(load_world('single_target'), physics_rate=200.0, ray_threads=1)
    for _ in range(int(2 * sim.physics_rate)):
        sim.command([0, 0, 0.7], 0.3)
        sim.step()
    steps, casts = [], []
    for _ in range(400):
        sim.command([0.5, 0.2, 0.0], 0.3)
        t0 = time.perf_counter()
        sim.step()
        t1 = time.perf_counter()
        sim.scan()
        casts.append(time.perf_counter() - t1)
        steps.append(t1 - t0)
    return 1e3 * np.median(steps), 1e3 * np.median(casts), sim.physics_rate, sim.laser['rate']


def main():
    print(describe())
    step, cast, rate, scans = step_and_cast_ms()
    print('ray cast per 1081-beam scan (one rayTestBatch + noise): median %.2f ms' % cast)
    # the sim's own work per sim second, before any message: the most real-time factor it allows
    per_second = rate * step + scans * cast
    print('physics step (flight controller + pybullet, %g Hz): median %.3f ms; %g steps + %g scans = %.1f ms '
          'per sim second: at most %.1fx real time before any message is sent' % (rate, step, rate, scans,
                                                                                   per_second, 1e3 / per_second))
    _, wall, rtf = run_until_sim_stops('sim.launch', ['duration:=%d' % SIM_SECONDS, 'laser_to_cloud:=false'])
    print('sim alone: %d s sim in %.1f s wall, real-time factor %.1fx (target >= 30x)' % (SIM_SECONDS, wall, rtf))
    _, wall, rtf = run_until_sim_stops('sim.launch', ['duration:=%d' % SIM_SECONDS, 'wait_for:=[laser_to_cloud]'])
    print('sim + laser_to_cloud (lock-step): %d s sim in %.1f s wall, real-time factor %.1fx (target >= 15x)'
          % (SIM_SECONDS, wall, rtf))


if __name__ == '__main__':
    main()
