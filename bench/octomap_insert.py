"""Benchmark (docs/benchmarks.md): OctoMap integration per scan, merged inserter vs. the bare library call.

A synthetic but realistic scan sequence: the quadrotor flies a loop at 1 m/s, 2 m above the floor of
the 10 x 10 m room (2.5 m walls, 0.15 m thick), facing along its path, pitched forward ~3 deg with
a slight wobble; the UTM-30LX's 1081 beams over +-2.3562 rad are intersected analytically with the
walls' inner faces and the floor (sigma 4 mm range noise), 40 scans/s.

Run: ``python bench/octomap_insert.py [--scans 600] [--batch 20]``. Prints one line per figure.
"""
import argparse
import os
import sys
import time

import numpy as np
import octomap

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from bench.machine import describe  # noqa: E402
from uav_explorer.mapping.octomap_merge import MergedInserter  # noqa: E402
from uav_explorer.evaluation.scoring import occupied_centers  # noqa: E402

RES = 0.05
ROOM, HALF_T, WALL_H = 10.0, 0.075, 2.5
BOUNDS = (np.zeros(3), np.array([10.0, 10.0, 5.0]))


def rotation(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def trajectory(n, rate=40.0, speed=1.0):
    """Poses along a rounded-corner loop through (2,2) (8,2) (8,8) (2,8): (n,3) positions, (n,3,3) rotations."""
    corners = np.array([[2.0, 2.0], [8.0, 2.0], [8.0, 8.0], [2.0, 8.0]])
    dense = []
    for i in range(4):
        a, b = corners[i], corners[(i + 1) % 4]
        dense.append(a + (b - a) * np.linspace(0, 1, 600, endpoint=False)[:, None])
    dense = np.concatenate(dense)
    kernel = np.ones(61) / 61.0  # round the corners (~0.3 m) so heading turns smoothly
    padded = np.concatenate([dense[-30:], dense, dense[:30]])
    smooth = np.stack([np.convolve(padded[:, k], kernel, 'valid') for k in range(2)], axis=1)
    seg = np.linalg.norm(np.diff(np.vstack([smooth, smooth[:1]]), axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    t = np.arange(n) / rate
    along = (speed * t) % s[-1]
    xy = np.stack([np.interp(along, s, np.append(smooth[:, k], smooth[0, k])) for k in range(2)], axis=1)
    heading = np.unwrap(np.arctan2(*np.gradient(xy, axis=0)[:, ::-1].T))
    z = 2.0 + 0.02 * np.sin(2 * np.pi * 0.3 * t)
    pitch = np.radians(3.0) + np.radians(0.5) * np.sin(2 * np.pi * 1.3 * t)
    roll = np.radians(0.5) * np.sin(2 * np.pi * 0.9 * t)
    rot = np.array([rotation(r, p, y) for r, p, y in zip(roll, pitch, heading)])
    return np.column_stack([xy, z]), rot


def scans(n, beams=1081, seed=0):
    """Yields (origin (3,), hits (K,3)) per scan; beams over the walls (no return) are left out."""
    rng = np.random.default_rng(seed)
    angles = np.linspace(-2.3562, 2.3562, beams)
    local = np.stack([np.cos(angles), np.sin(angles), np.zeros(beams)], axis=1)
    positions, rotations = trajectory(n)
    for p, rot in zip(positions, rotations):
        d = local @ rot.T
        t = np.full(beams, np.inf)
        with np.errstate(divide='ignore', invalid='ignore'):
            for axis, plane in ((0, HALF_T), (0, ROOM - HALF_T), (1, HALF_T), (1, ROOM - HALF_T), (2, 0.0)):
                s = (plane - p[axis]) / d[:, axis]
                t = np.minimum(t, np.where(s > 0, s, np.inf))
        hit = np.isfinite(t) & (p[2] + d[:, 2] * t <= WALL_H) & (t <= 30.0)
        r = t[hit] + rng.normal(0.0, 0.004, hit.sum())
        yield p, p + d[hit] * r[:, None]


def occupied_keys(tree):
    res, thres, out = tree.getResolution(), tree.getOccupancyThresLog(), []
    for it in tree.begin_leafs():
        if it.getValue() >= thres:
            c, n = it.getCoordinate(), int(round(it.getSize() / res))
            lo = np.rint(c / res - n / 2.0).astype(np.int64)
            g = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing='ij'), -1).reshape(-1, 3)
            out.extend(map(tuple, lo + g))
    return set(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scans', type=int, default=600)
    ap.add_argument('--batch', type=int, default=20)
    args = ap.parse_args()
    print(describe())
    seq = list(scans(args.scans))
    print('scan sequence: %d scans x 1081 beams at 40 Hz, 1 m/s at 2 m in the 10x10 m room: %.0f hits/scan'
          % (len(seq), np.mean([len(h) for _, h in seq])))

    bare = octomap.OcTree(RES)
    times = []
    for origin, hits in seq:
        t0 = time.perf_counter()
        bare.insertPointCloud(hits, origin, -1.0, False)
        times.append(time.perf_counter() - t0)
    bare_ms = 1e3 * np.median(times)
    print('octomap insertPointCloud (bare library call): median %.1f ms/scan (mean %.1f)'
          % (bare_ms, 1e3 * np.mean(times)))

    results, inserters = {}, {}
    for lazy in (False, True):
        tree = octomap.OcTree(RES)
        merged = MergedInserter(tree, batch=args.batch, lo=BOUNDS[0], hi=BOUNDS[1], lazy_eval=lazy)
        per_batch, traversal = [], []
        for start in range(0, len(seq) - args.batch + 1, args.batch):
            t0 = time.perf_counter()
            for origin, hits in seq[start:start + args.batch]:
                merged.add_scan(origin, hits)
            per_batch.append((time.perf_counter() - t0) / args.batch)
        merged.flush()
        for origin, hits in seq[:100]:
            t0 = time.perf_counter()
            merged.scan_sets(origin, hits)
            traversal.append(time.perf_counter() - t0)
        ms = 1e3 * np.median(per_batch)
        results[lazy], inserters[lazy] = tree, merged
        print('merged inserter (batch %d%s): median %.1f ms/scan incl. traversal, ratio %.2f x the bare call '
              '(target <= 1.2 x); traversal alone %.1f ms/scan; leaves %d vs bare %d'
              % (args.batch, ', lazy_eval' if lazy else '', ms, ms / bare_ms, 1e3 * np.median(traversal),
                 tree.getNumLeafNodes(), bare.getNumLeafNodes()))
    a, b = occupied_keys(bare), occupied_keys(results[False])
    print('merged vs bare map: %d of %d occupied voxels differ' % (len(a ^ b), len(a | b)))
    walk, mirror = [], []
    for _ in range(5):
        t0 = time.perf_counter()
        occupied_centers(results[False])
        t1 = time.perf_counter()
        inserters[False].occupied_centers()
        mirror.append(time.perf_counter() - t1)
        walk.append(t1 - t0)
    print('occupied voxel centres (%d voxels, %d leaves): inserter mirror median %.1f ms, leaf walk '
          '(scoring.occupied_centers) median %.1f ms' % (len(b), results[False].getNumLeafNodes(),
                                                         1e3 * np.median(mirror), 1e3 * np.median(walk)))


if __name__ == '__main__':
    main()
