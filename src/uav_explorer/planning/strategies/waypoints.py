"""Waypoint lists of the predefined strategy (paper §III-C): rings round the targets, the seed code's path.

numpy only, ROS-free. The world's facts (bounds, target boxes) come in as arguments, from its file.
"""
import logging

import numpy as np

LOG = logging.getLogger(__name__)


def circle_waypoints(bounds_lo, bounds_hi, targets=None, centre_xy=None, radius=None, altitudes=(1.0, 2.0),
                     n_points=16, wall_clearance=1.0, target_clearance=0.75, vertical_clearance=0.25,
                     start_angle=0.0):
    """The paper's predefined path: one ring of n_points per altitude around the target(s).

    centre_xy defaults to the centroid of the targets' footprints (the bounds' centre without
    targets). radius defaults to the middle of [r_min, r_max]: r_max keeps ``wall_clearance`` from
    the bounds' x/y edges (the walls); r_min encloses every target that reaches up to a ring
    (top + vertical_clearance > altitude) with ``target_clearance`` to its footprint. If no ring fits
    (r_min > r_max), the radius is r_max and, at the altitudes a target reaches, waypoints closer
    than target_clearance to its footprint are dropped: the ring is flown where it is clear and the
    planner's A* takes the quadrotor around the target between the kept waypoints.

    In the paper's worlds (Regions of 0.5 m snap the altitudes 1.0 / 2.0 m to the Region centres 1.25 / 2.25 m):

    - single_target (duck at (5, 5)): centre (5, 5), r_min = 1.006 + 0.75, r_max = 5 - 1 = 4,
      radius 2.88 m, 2 x 16 waypoints, the ring 1.9 m clear of the duck and >= 1 m of the walls.
    - multiple_targets (ducks at (5, 5), (5, 8), (8, 5)): centre (6, 6), r_min = 3.98 > r_max = 3,
      so radius 3.0 m; the z=1 ring passes through the ducks at (5, 8) and (8, 5) and keeps 9 of its
      16 waypoints (those >= 0.75 m from both); the z=2 ring flies above the ducks (1.54 m + 0.25 m
      < 2 m) and keeps all 16. No centre/radius gives a low ring clear of all three in this room.

    Args:
        centre_xy (array-like or None): (2,) ring centre [m].
        radius (float or None): ring radius [m].
        altitudes (sequence): ring heights [m], flown in this order.
        n_points (int): waypoints per ring.
        bounds_lo, bounds_hi (array-like): (3,) the map volume [m]; its x/y edges are the walls.
        wall_clearance (float): minimum distance of the ring from the walls [m].
        targets (sequence or None): (lo (3,), hi (3,)) axis-aligned boxes [m] of the targets, e.g.
            ``Surface.aabb()`` of a world's targets.
        target_clearance (float): minimum xy distance of a waypoint from a target's footprint [m].
        vertical_clearance (float): a ring at z clears a target of height h if z >= h + this [m].
        start_angle (float): angle of each ring's first waypoint about the centre [rad].

    Returns:
        np.ndarray: (N, 3) waypoints [m], ring after ring.

    Raises:
        ValueError: the centre is closer than wall_clearance to a wall, or no waypoint is left.
    """
    lo, hi = np.asarray(bounds_lo, dtype=np.float64), np.asarray(bounds_hi, dtype=np.float64)
    boxes = np.array([np.concatenate([np.ravel(a), np.ravel(b)])
                      for a, b in ([] if targets is None else targets)]).reshape(-1, 6)
    if centre_xy is None:
        centre_xy = ((boxes[:, :2] + boxes[:, 3:5]) / 2).mean(axis=0) if len(boxes) else (lo[:2] + hi[:2]) / 2
    c = np.asarray(centre_xy, dtype=np.float64)
    r_max = min(np.min(c - lo[:2]), np.min(hi[:2] - c)) - wall_clearance
    if r_max <= 0:
        raise ValueError('circle centre %s is within wall_clearance %.2f m of a wall' % (c.tolist(), wall_clearance))
    reaching = boxes[boxes[:, 5] + vertical_clearance > min(altitudes)] if len(boxes) else boxes
    far = np.maximum(np.abs(reaching[:, :2] - c), np.abs(reaching[:, 3:5] - c))  # farthest corner
    r_min = float(np.max(np.hypot(far[:, 0], far[:, 1]))) + target_clearance if len(reaching) else 0.0
    if radius is None:
        radius = (r_min + r_max) / 2 if r_min <= r_max else r_max
        if r_min > r_max:
            LOG.info('circle: no ring of r <= %.2f m encloses the targets (needs %.2f m); low rings '
                     'drop the waypoints next to a target', r_max, r_min)
    angles = start_angle + 2 * np.pi * np.arange(n_points) / n_points
    ring = c + radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    points = []
    for z in altitudes:
        keep = np.ones(n_points, dtype=bool)
        for b in boxes[boxes[:, 5] + vertical_clearance > z] if len(boxes) else ():
            gap = np.maximum(np.maximum(b[:2] - ring, ring - b[3:5]), 0.0)  # point-to-footprint
            keep &= np.hypot(gap[:, 0], gap[:, 1]) >= target_clearance
        if not keep.all():
            LOG.info('circle: ring at z=%.2f m keeps %d of %d waypoints (clear of targets)', z, keep.sum(), n_points)
        points.extend([x, y, z] for x, y in ring[keep])
    if not points:
        raise ValueError('circle: every waypoint is within target_clearance of a target')
    return np.array(points, dtype=np.float64)


def seed_code_waypoints():
    """The seed code's 28 waypoints for the 10 x 10 m room, as reconstructed (docs/departures.md).

    A reconstruction in the spirit of the seed (whose code we do not have): 14 waypoints on a square
    at z=1 m (corners (1.5, 1.5) .. (8.5, 8.5), 1 m inside the walls; 4, 3, 4, 3 segments per side),
    then 14 on an inner pattern at z=2 m: a 4 m square (3, 3) .. (7, 7), corners and side midpoints,
    and an X over the duck at (5, 5).

    Returns:
        np.ndarray: (28, 3) waypoints [m].
    """
    a, b = 1.5, 8.5
    square = ([(a + (b - a) * t / 4, a) for t in range(4)] + [(b, a + (b - a) * t / 3) for t in range(3)]
              + [(b - (b - a) * t / 4, b) for t in range(4)] + [(a, b - (b - a) * t / 3) for t in range(3)])
    inner = [(3, 3), (5, 3), (7, 3), (7, 5), (7, 7), (5, 7), (3, 7), (3, 5),
             (4, 4), (5, 5), (6, 6), (6, 4), (5, 5), (4, 6)]
    return np.array([(x, y, 1.0) for x, y in square] + [(x, y, 2.0) for x, y in inner], dtype=np.float64)
