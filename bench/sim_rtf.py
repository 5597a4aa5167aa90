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
from uav_explorer.world import load_world  # noqa: E402

SIM_SECONDS = 60


def ray_cast_ms():
    sim = Simulator(load_world('single_target'))
    for _ in range(int(2 * sim.physics_rate)):
        sim.command([0, 0, 0.7], 0.3)
        sim.step()
    times = []
    for _ in range(200):
        sim.step()
        t0 = time.perf_counter()
        sim.scan()
        times.append(time.perf_counter() - t0)
    return 1e3 * np.median(times)


def main():
    print(describe())
    print('ray cast per 1081-beam scan (one rayTestBatch + noise): median %.2f ms' % ray_cast_ms())
    _, wall, rtf = run_until_sim_stops('sim.launch', ['duration:=%d' % SIM_SECONDS, 'laser_to_cloud:=false'])
    print('sim alone: %d s sim in %.1f s wall, real-time factor %.1fx (target >= 30x)' % (SIM_SECONDS, wall, rtf))
    _, wall, rtf = run_until_sim_stops('sim.launch', ['duration:=%d' % SIM_SECONDS, 'wait_for:=[laser_to_cloud]'])
    print('sim + laser_to_cloud (lock-step): %d s sim in %.1f s wall, real-time factor %.1fx (target >= 15x)'
          % (SIM_SECONDS, wall, rtf))


if __name__ == '__main__':
    main()
