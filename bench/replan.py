#!/usr/bin/env python3
"""Benchmark: replan latency (docs/benchmarks.md): frontiers + NBV choice (path costs from the quadrotor) + A*
to the goal.

A seed-like Region grid: walls occupied in the border Regions up to 2.5 m, the floor, a duck-sized
block (more of them and some crates in the big world), only the Regions within ``--known`` metres of
the quadrotor known (a partially explored state), Occupied Regions inflated by one Region (26
neighbours) to make ``passable``. Frontiers are a plain 26-neighbour test here (the grid node's own
module is timed by its benchmark). Each replan starts from a different passable Region.

    source env.sh && python bench/replan.py [--replans 200] [--seed 0] [--strategy frontier_random]
"""
import argparse
import os
import sys
import time

import numpy as np
from scipy import ndimage

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.machine import describe  # noqa: E402

from uav_explorer.components.nbv_planner import from_config  # noqa: E402
from uav_explorer.planning import astar, strategies  # noqa: E402

from uav_explorer.planning.view import make_view

from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN  # noqa: E402
RES = 0.5


def box(occ, lo, hi):
    """Marks the Regions overlapping the world box [lo, hi] [m] occupied."""
    a = np.floor(np.asarray(lo) / RES).astype(int)
    b = np.ceil(np.asarray(hi) / RES).astype(int)
    occ[a[0]:b[0], a[1]:b[1], a[2]:b[2]] = True


def world(size_xy, height, ducks, crates=()):
    """The true occupancy (rx, ry, rz) bool of a walled room with ducks and crates."""
    shape = (int(size_xy / RES), int(size_xy / RES), int(height / RES))
    occ = np.zeros(shape, dtype=bool)
    wall = int(2.5 / RES)
    occ[[0, -1], :, :wall] = True
    occ[:, [0, -1], :wall] = True
    occ[:, :, 0] = True  # the floor
    for x, y in ducks:
        box(occ, (x - 0.825, y - 0.575, 0), (x + 0.825, y + 0.575, 1.54))
    for x, y, s in crates:
        box(occ, (x - s / 2, y - s / 2, 0), (x + s / 2, y + s / 2, s))
    return occ


def frontier_mask(status):
    """Free Regions with an Unknown one among their 26 neighbours (outside the grid is not Unknown)."""
    unknown = np.pad(status == UNKNOWN, 1)
    near = ndimage.binary_dilation(unknown, structure=np.ones((3, 3, 3), dtype=bool))[1:-1, 1:-1, 1:-1]
    return (status == FREE) & near


def observed(occ, centre, radius):
    """status (rx, ry, rz) uint8: the truth within radius [m] of centre [m], Unknown elsewhere."""
    idx = np.indices(occ.shape).reshape(3, -1).T
    d = np.linalg.norm((idx + 0.5) * RES - centre, axis=1).reshape(occ.shape)
    status = np.where(occ, OCCUPIED, FREE).astype(np.uint8)
    status[d > radius] = UNKNOWN
    return status


def run(occ, replans, known, rng, strategy_name):
    """Times `replans` replans; returns per-stage and total latencies [ms] and the outcomes."""
    inflated = ndimage.binary_dilation(occ, structure=np.ones((3, 3, 3), dtype=bool))
    starts = np.argwhere(~inflated & (np.indices(occ.shape)[2] <= int(2.5 / RES)))
    strategy = from_config(strategy_name, rng)
    rows, outcomes = [], {'goal': 0, 'no goal': 0, 'no path': 0}
    for n in range(replans + 5):
        here = tuple(int(v) for v in starts[rng.integers(len(starts))])
        status = observed(occ, (np.array(here) + 0.5) * RES, known)
        passable = (status == FREE) & ~inflated  # the grid hands this over, already inflated
        t0 = time.perf_counter()
        front = frontier_mask(status)
        t1 = time.perf_counter()
        view = make_view(status, front, passable, here, np.zeros(3), RES)
        goal = strategy.choose(view)
        t2 = time.perf_counter()
        result = astar.astar(passable, here, goal, RES) if goal is not None else None
        t3 = time.perf_counter()
        if n < 5:
            continue  # warm-up
        rows.append((t1 - t0, t2 - t1, t3 - t2, t3 - t0))
        outcomes['no goal' if goal is None else 'goal' if result.ok else 'no path'] += 1
        if result is not None and result.ok:
            assert abs(result.cost - view.costs[goal]) < 1e-6
    return np.array(rows) * 1e3, outcomes


def report(label, where, rows, outcomes, target=False, reference=None):
    """Prints the figure's line and a detail line; returns the median [ms]."""
    med, p95 = np.median(rows[:, 3]), np.percentile(rows[:, 3], 95)
    line = 'replan (frontier + NBV + A*) on %s: median %.1f ms, p95 %.1f ms' % (label, med, p95)
    if target:
        line += ' (target <= 20 ms median, <= 100 ms p95) %s' % ('met' if med <= 20 and p95 <= 100 else 'MISSED')
    if reference:
        line += ', %.1fx the 4000-Region median for 50x the Regions' % (med / reference)
    print(line)
    parts = np.median(rows[:, :3], axis=0)
    print('  %s; stages (median ms): frontiers %.2f, costs_from + choose %.2f, A* %.2f; %d replans: %s'
          % (where, parts[0], parts[1], parts[2], len(rows), ', '.join('%s %d' % kv for kv in outcomes.items())))
    return med


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--replans', type=int, default=200)
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--strategy', default='frontier_random', choices=('frontier_random', 'frontier', 'random_walk'))
    args = ap.parse_args()
    print(describe())
    rng = np.random.default_rng(args.seed)

    seed_world = world(10.0, 5.0, ducks=[(5, 5)])
    rows, out = run(seed_world, args.replans, 5.0, rng, args.strategy)
    small = report('4000-Region grid', '10x10x5 m seed room, known within 5 m, ' + args.strategy, rows, out,
                   target=True)

    ducks = [(x, y) for x in (10, 25, 40) for y in (10, 25, 40)]
    crates = [(17, 17, 1.0), (33, 17, 1.5), (17, 33, 2.0), (33, 33, 1.0), (25, 5, 1.0)]
    big_world = world(50.0, 10.0, ducks, crates)
    for known in (5.0, 20.0):
        rows, out = run(big_world, args.replans, known, rng, args.strategy)
        report('200000-Region grid (50x50x10 m, known within %g m)' % known,
               '9 ducks, 5 crates, ' + args.strategy, rows, out, reference=small)


if __name__ == '__main__':
    main()
