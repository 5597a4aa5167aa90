#!/usr/bin/env python3
"""Benchmark: our hand-written helpers against the pinned libraries that provide them, where they sit.

For each: how often a 570 s trial calls it, the time per call of ours and of the library's, whether
the results are bit-identical, and what that means for the CPU of a trial. A helper on a path that
feeds the map (the flight's quaternion per physics step, a scan's transform) must stay bit-identical
or every trial changes; one on a hot path must not get slower. The library is then the reference
in the unit tests instead. (The height colours of the map markers were measured here too, bit-identical
and as fast; they are matplotlib.colors.hsv_to_rgb now.)

    source env.sh && python bench/library_swaps.py
"""
import os
import sys
import timeit

import numpy as np
from scipy import ndimage
from scipy.spatial.transform import Rotation

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bench.machine import describe  # noqa: E402

from uav_explorer.mapping import frontier  # noqa: E402

from uav_explorer.core import geometry
from uav_explorer.mapping.grid import OccupancyGrid  # noqa: E402
from uav_explorer.core.world import load_world  # noqa: E402


def per_call(fn, number):
    """Median of 5 repeats [s per call]."""
    return float(np.median(timeit.repeat(fn, number=number, repeat=5))) / number


def line(name, where, calls, ours, lib, identical):
    extra = (lib - ours) * calls
    print('%-26s %-44s %7d calls/trial: ours %8.1f us, library %8.1f us (%.2fx), %s; %+.1f CPU-s per trial'
          % (name, where, calls, ours * 1e6, lib * 1e6, lib / ours, 'bit-identical' if identical else
             'NOT bit-identical', extra))


def main():
    print(describe())
    rng = np.random.default_rng(0)
    qs = rng.normal(size=(2000, 4))
    ours = np.array([geometry.quaternion_to_matrix(q) for q in qs])
    same = np.array_equal(ours, Rotation.from_quat(qs).as_matrix())
    q = qs[0]
    line('quaternion -> matrix', 'sim flight, every physics step (200 Hz)', 114000,
         per_call(lambda: geometry.quaternion_to_matrix(q), 5000),
         per_call(lambda: Rotation.from_quat(q).as_matrix(), 5000), same)
    yaws = np.array([geometry.yaw_of(x / np.linalg.norm(x)) for x in qs])
    same = np.array_equal(yaws, Rotation.from_quat(qs).as_euler('ZYX')[:, 0])
    line('quaternion -> yaw', 'controller and monitor, every state (100 Hz)', 57000,
         per_call(lambda: geometry.yaw_of(q), 5000), per_call(lambda: Rotation.from_quat(q).as_euler('ZYX')[0], 5000),
         same)
    rpy = rng.uniform(-3, 3, size=(2000, 3))
    same = np.array_equal(np.array([geometry.rpy_to_matrix(r) for r in rpy]), Rotation.from_euler('xyz', rpy).as_matrix())
    line('rpy -> matrix', 'world meshes and laser mount, at start', 20,
         per_call(lambda: geometry.rpy_to_matrix(rpy[0]), 5000),
         per_call(lambda: Rotation.from_euler('xyz', rpy[0]).as_matrix(), 5000), same)

    s = rng.integers(0, 3, size=(20, 20, 10)).astype(np.uint8)  # the seed room's Region grid
    unknown = s == frontier.UNKNOWN
    cross = ndimage.generate_binary_structure(3, 1)
    same = np.array_equal(frontier._dilate(unknown, (0, 1, 2), diagonal=False),
                          ndimage.binary_dilation(unknown, structure=cross))
    line('frontier dilation (6-nb)', 'occupancy_grid, every Region grid (4 Hz)', 2280,
         per_call(lambda: frontier._dilate(unknown, (0, 1, 2), diagonal=False), 500),
         per_call(lambda: ndimage.binary_dilation(unknown, structure=cross), 500), same)

    world = load_world('single_target')
    g = OccupancyGrid(world.bounds_min, world.bounds_max)
    state = np.zeros(g.cells.shape, dtype=np.uint8)
    for surf in world.surfaces():  # the room's true surfaces as occupied Cells, the rest free
        lo, hi = surf.aabb()
        a = np.clip(np.floor((lo - g.cells.lo) / g.cells.res).astype(int), 0, np.array(g.cells.shape) - 1)
        b = np.clip(np.ceil((hi - g.cells.lo) / g.cells.res).astype(int), a + 1, np.array(g.cells.shape))
        state[a[0]:b[0], a[1]:b[1], a[2]:b[2]] = 2
    state[state == 0] = 1
    g.set_cell_state(state)

    def envelope():
        g._passable_key = None
        return g._near_occupied(0.25, 0.15)

    centres = tuple((np.arange(n) * g.ratio + g.ratio // 2) for n in g.regions.shape)
    edt = lambda: ndimage.distance_transform_edt(state != 2)[np.ix_(*centres)] * g.cells.res <= 0.4  # noqa: E731
    line('inflation distance', 'occupancy_grid, every Region grid (4 Hz)', 2280, per_call(envelope, 10),
         per_call(edt, 10), False)
    print('(inflation distance: distance_transform_edt measures to Cell centres, ours to Cell boxes, as '
          'the inflation must; the figures compare the cost only)')


if __name__ == '__main__':
    main()
