#!/usr/bin/env python3
"""Benchmark: the view_gain planner's decision time (issue 14: median <= 50 ms, p95 <= 200 ms on the
seed world) and how it grows on the 25 x 20 m warehouse.

A partly explored state: the true surfaces as Occupied Cells and everything within ``--known`` metres
of the quadrotor Free, the rest Unknown; Regions holding an Occupied Cell are not passable, nor are
their 26 neighbours (the inflation). Each decision starts from another passable Region. Times
``choose`` (Cell weights, candidates, ray casting, utilities) after one warm-up call that compiles
the kernel.

    source env.sh && python bench/view_gain.py [--decisions 40] [--known 4]
"""
import argparse
import os
import sys
import time

import numpy as np
from scipy import ndimage

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.machine import describe  # noqa: E402

from uav_explorer.core import lidar  # noqa: E402

from uav_explorer.planning.view import CellMap, make_view

from uav_explorer.components.nbv_planner import from_config  # noqa: E402
from uav_explorer.planning import strategies

from uav_explorer.evaluation import scoring
from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN  # noqa: E402
from uav_explorer.core.world import load_world  # noqa: E402

CELL, REGION = 0.1, 0.5


def state(world, known, rng):
    """Cells (nx, ny, nz), Region passable mask, and a known-region centre."""
    lo, hi = world.bounds_min, world.bounds_max
    shape = tuple(int(round(v)) for v in (hi - lo) / CELL)
    occ = np.zeros(shape, bool)
    pts, _, _ = scoring.sample_surfaces(world, 400.0, 0)
    k = np.clip(np.floor((pts - lo) / CELL).astype(int), 0, np.array(shape) - 1)
    occ[tuple(k.T)] = True
    r = shape[0] // 5, shape[1] // 5, shape[2] // 5
    region_occ = occ.reshape(shape[0] // 5, 5, shape[1] // 5, 5, shape[2] // 5, 5).any(axis=(1, 3, 5))
    passable = ~ndimage.binary_dilation(region_occ, structure=np.ones((3, 3, 3), bool))
    passable[:, :, 0] = False
    return occ, passable, r


def sensor():
    mount = np.eye(4)
    mount[:3, :3] = np.diag([1.0, -1.0, -1.0])
    mount[2, 3] = -0.097
    return lidar.Sensor(-2.3562, 2.3562, 1081, 0.2, 30.0, mount)


def run(world_name, decisions, known, seed):
    world = load_world(world_name)
    rng = np.random.default_rng(seed)
    occ, passable, _ = state(world, known, rng)
    planner = from_config('view_gain', np.random.default_rng(seed), world)
    starts = np.argwhere(passable & (np.indices(passable.shape)[2] == int(1.25 / REGION)))
    centres = np.indices(occ.shape).reshape(3, -1).T * CELL + CELL / 2 + world.bounds_min
    times, goals = [], 0
    for n in range(decisions + 1):
        here = tuple(int(v) for v in starts[rng.integers(len(starts))])
        pos = world.bounds_min + (np.array(here) + 0.5) * REGION
        cells = np.where(occ, OCCUPIED, UNKNOWN).astype(np.uint8)
        near = (np.linalg.norm(centres - pos, axis=1) <= known).reshape(occ.shape)
        cells[near & ~occ] = FREE
        status = np.full(passable.shape, FREE, np.uint8)
        view = make_view(status, np.zeros(passable.shape, bool), passable, here, world.bounds_min, REGION,
                             bounds=(world.bounds_min, world.bounds_max), sensor=sensor(),
                             cells=CellMap(cells, world.bounds_min, CELL), pose=(pos, 0.0))
        t0 = time.perf_counter()
        goal = planner.choose(view)
        dt = time.perf_counter() - t0
        if n:  # the first call compiles the kernel
            times.append(dt * 1e3)
            goals += goal is not None
    t = np.array(times)
    size = world.bounds_max - world.bounds_min
    print('view_gain decision on %s (%.0f x %.0f x %.0f m, %d Cells, %d passable Regions, known within %g m): '
          'median %.1f ms, p95 %.1f ms over %d decisions, %d with a goal'
          % (world_name, size[0], size[1], size[2], occ.size, int(passable.sum()), known, np.median(t),
             np.percentile(t, 95), len(t), goals))
    return float(np.median(t))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--decisions', type=int, default=40)
    ap.add_argument('--known', type=float, default=4.0)
    ap.add_argument('--seed', type=int, default=0)
    a = ap.parse_args()
    print(describe())
    small = run('single_target', a.decisions, a.known, a.seed)
    big = run('warehouse', a.decisions, a.known, a.seed)
    print('warehouse / single_target median decision time: %.2fx for %.1fx the Cells' % (big / small, 2500 / 500))


if __name__ == '__main__':
    main()
