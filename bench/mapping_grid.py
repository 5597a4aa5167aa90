"""Benchmark: the two-level occupancy grid and its parts (docs/benchmarks.md, "grid update per scan").

A synthetic but realistic scan sequence: the seed room (10 x 10 m, walls 0.15 m thick centred on the
bounds' edges and 2.5 m high, open above; a duck-sized box at (5, 5)), a quadrotor at ~2 m flying a
circle of radius 3 m with its yaw sweeping and a few degrees of roll and pitch, one 1081-beam Hokuyo
scan over +-2.3562 rad per 5 cm of path (40 Hz at 2 m/s). Ranges are exact intersections with the
room; beams that leave over the walls return nothing and clear to the mapping range.

    python bench/mapping_grid.py [--scans 400] [--seed 0]

Prints the machine, then one line per figure (median and p95 wall time over all scans).
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from bench.machine import describe  # noqa: E402
from uav_explorer.mapping import frontier, raycast  # noqa: E402
from uav_explorer.mapping.grid import OccupancyGrid  # noqa: E402

BOUNDS = (np.zeros(3), np.array([10.0, 10.0, 5.0]))
INNER = (np.array([0.075, 0.075, 0.0]), np.array([9.925, 9.925, 2.5]))   # wall faces, wall top
BOX = (np.array([5 - 0.825, 5 - 0.575, 0.0]), np.array([5 + 0.825, 5 + 0.575, 1.54]))
BEAMS, HALF_FOV, MAX_RANGE = 1081, 2.3562, 30.0
CLEAR_RANGE = 12.0   # no-return beams clear this far (the map is 14.1 m across its diagonal)


def rotation(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _box_entry(o, d, lo, hi):
    """(N,) distance along unit rays d from o (outside the box) to the box, inf if missed."""
    with np.errstate(divide='ignore', invalid='ignore'):
        ta, tb = (lo - o) / d, (hi - o) / d
    t0 = np.nanmax(np.minimum(ta, tb), axis=1)
    t1 = np.nanmin(np.maximum(ta, tb), axis=1)
    return np.where((t1 >= t0) & (t0 > 0), t0, np.inf)


def scan(o, rot):
    """One scan from o with laser orientation rot: (hits (N, 3), clear_ends (M, 3)) [m]."""
    theta = np.linspace(-HALF_FOV, HALF_FOV, BEAMS)
    d = np.stack([np.cos(theta), np.sin(theta), np.zeros(BEAMS)], axis=1) @ rot.T
    lo, hi = INNER
    with np.errstate(divide='ignore', invalid='ignore'):
        # Inside the room: leave through a wall face, the floor, or over the walls (no return).
        t_exit = np.where(d > 0, (hi - o) / d, np.where(d < 0, (lo - o) / d, np.inf))
    t_wall = np.minimum(t_exit[:, 0], t_exit[:, 1])
    z_wall = o[2] + t_wall * d[:, 2]
    t = np.where((z_wall >= 0) & (z_wall <= hi[2]), t_wall, np.inf)
    t = np.where(d[:, 2] < 0, np.minimum(t, t_exit[:, 2]), t)   # the floor
    t = np.minimum(t, _box_entry(o, d, *BOX))
    ok = t <= MAX_RANGE
    return o + d[ok] * t[ok, None], o + d[~ok] * CLEAR_RANGE


def trajectory(n):
    """n poses (origin (3,), rotation (3, 3)) around a 3 m circle at ~2 m, 5 cm apart."""
    for i in range(n):
        phi = 0.05 * i / 3.0
        o = np.array([5 + 3 * np.cos(phi), 5 + 3 * np.sin(phi), 2.0 + 0.1 * np.sin(0.3 * i)])
        yaw = phi + np.pi / 2 + 0.8 * np.sin(0.02 * i)
        yield o, rotation(0.05 * np.sin(0.11 * i), 0.05 * np.cos(0.07 * i), yaw)


def stats(ms):
    return 'median %.2f ms, p95 %.2f ms' % (np.median(ms), np.percentile(ms, 95))


def timed(fn, *args, **kw):
    t = time.perf_counter()
    out = fn(*args, **kw)
    return out, 1e3 * (time.perf_counter() - t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scans', type=int, default=400)
    args = ap.parse_args()
    print(describe())
    scans = [(o,) + scan(o, rot) for o, rot in trajectory(args.scans)]
    ranges = np.concatenate([np.linalg.norm(h - o, axis=1) for o, h, _ in scans])
    n_clear = np.mean([len(c) for _, _, c in scans])

    grid = OccupancyGrid(*BOUNDS, cell_res=0.1, region_res=0.5)
    fine = raycast.GridSpec.from_bounds(*BOUNDS, res=0.05)
    t = {k: [] for k in ('update', 'scan01', 'scan005', 'trav005', 'status', 'recount', 'passable',
                         'canny', 'nb6', 'nb26')}
    cpu = []
    for o, hits, clear in scans:
        c0 = time.thread_time()
        _, ms = timed(grid.integrate, o, hits, clear)
        cpu.append(1e3 * (time.thread_time() - c0))
        t['update'].append(ms)
        t['scan01'].append(timed(raycast.scan_cells, o, hits, clear, grid.cells)[1])
        t['scan005'].append(timed(raycast.scan_cells, o, hits, clear, fine)[1])
        t['trav005'].append(timed(raycast.traverse, o, np.concatenate([hits, clear]), fine)[1])
        status, ms = timed(grid.region_status)
        t['status'].append(ms)
        t['recount'].append(timed(grid.recount)[1])
        t['passable'].append(timed(grid.passable)[1])
        t['canny'].append(timed(frontier.frontiers, status, 'canny')[1])
        t['nb6'].append(timed(frontier.frontiers, status, 'neighbour', 6)[1])
        t['nb26'].append(timed(frontier.frontiers, status, 'neighbour', 26)[1])

    # The cluttered worlds' planning mask (known_below 0.2 m) against the plain one, on every 10th map.
    below = OccupancyGrid(*BOUNDS, cell_res=0.1, region_res=0.5, known_below=0.2)
    plain, guarded, dropped = [], [], []
    replay = OccupancyGrid(*BOUNDS, cell_res=0.1, region_res=0.5)
    for i, (o, hits, clear) in enumerate(scans):
        replay.integrate(o, hits, clear)
        if i % 10 == 9:
            below.set_cell_state(replay.cell_state())
            replay.set_cell_state(replay.cell_state())   # both masks start from an empty cache alike
            mask, ms = timed(replay.passable)
            plain.append(ms)
            kept, ms = timed(below.passable)
            guarded.append(ms)
            dropped.append(1.0 - kept.sum() / max(mask.sum(), 1))

    # Dedupe by scratch slots against np.unique, on the raw entries of every 10th scan at 0.1 m.
    dd, un, k = [], [], []
    for o, hits, clear in scans[::10]:
        uo, du, s, e, _, shared, _, _ = raycast._prepare(o, np.concatenate([hits, clear]), grid.cells)
        lin = raycast._ray_cells(uo, du, s, e, shared, grid.cells, ())[0].copy()
        k.append(len(lin))
        dd.append(timed(raycast.unique_cells, lin, grid.cells.size)[1])
        un.append(timed(np.unique, lin)[1])

    c, r = grid.cells.shape, grid.regions.shape
    cells = '%dx%dx%d cells' % c
    regions = '%dx%dx%d Regions' % r
    print('scene: %d scans, hit ranges %.1f-%.1f m (median %.1f), %.0f no-return beams per scan; '
          'final cell_coverage %.3f, mesh_coverage %.3f'
          % (len(scans), ranges.min(), ranges.max(), np.median(ranges), n_clear,
             grid.cell_coverage(), grid.mesh_coverage()))
    print('grid update per 1081-beam scan: %s (target <= 2 ms) [cell 0.1 m, %s, logodds; '
          'CPU time median %.2f ms, load average %.2f]'
          % (stats(t['update']), cells, np.median(cpu), os.getloadavg()[0]))
    print('  of which scan_cells (ray traversal + dedupe): %s (goal ~1.5 ms) [cell 0.1 m]' % stats(t['scan01']))
    print('  dedupe of %.0f raw entries per scan: scratch slots %s, np.unique %s (%.1fx) [cell 0.1 m]'
          % (np.median(k), stats(dd), stats(un), np.median(un) / np.median(dd)))
    print('scan_cells at 0.05 m: %s [%dx%dx%d cells]' % ((stats(t['scan005']),) + fine.shape))
    print('traverse at 0.05 m (all 1081 beams, end cells excluded): %s [%dx%dx%d cells]'
          % ((stats(t['trav005']),) + fine.shape))
    print('region_status after a scan (from incremental tallies): %s; recount by reshape-sum %s '
          '(%.0fx slower) [%s]' % (stats(t['status']), stats(t['recount']),
                                   np.median(t['recount']) / max(np.median(t['status']), 1e-9), regions))
    print('passable (radius 0.25 m + margin 0.1 m, exact box distance): %s (target well under 10 ms) [%s]'
          % (stats(t['passable']), regions))
    print('passable with known_below 0.2 m (cluttered worlds): %s against %s without it (%.2fx), every 10th map; '
          'it leaves out %.0f %% of the passable Regions (median) [%s]'
          % (stats(guarded), stats(plain), np.median(guarded) / np.median(plain), 100 * np.median(dropped), regions))
    print('frontiers canny (3x upsampled, per z-slice + z-neighbours): %s [%s]' % (stats(t['canny']), regions))
    print('frontiers neighbour 6: %s; neighbour 26: %s; canny / neighbour-6 %.0fx [%s]'
          % (stats(t['nb6']), stats(t['nb26']), np.median(t['canny']) / np.median(t['nb6']), regions))


if __name__ == '__main__':
    main()
