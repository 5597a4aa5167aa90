"""What a strategy sees when it chooses, and what it may return. numpy only, ROS-free.

A strategy (uav_explorer.planning.strategies) is a class with ``choose(view) -> goal``; the goal is a
Region index (a tuple of 3 ints: fly to its centre, keep the yaw), a :class:`Goal` pose, or None when
the strategy has nothing left to propose (the explorer's fallback then takes over). ``view.costs`` are
the path costs from the current Region (:func:`uav_explorer.planning.astar.costs_from`), so every goal a
strategy returns is reachable and ranked by the length of the path that gets there, not by
straight-line distance.
"""
import collections
import dataclasses

import numpy as np

from uav_explorer.planning import astar

#: A goal pose: position [m] and yaw [rad] in the map frame.
Goal = collections.namedtuple('Goal', 'x y z yaw')


@dataclasses.dataclass
class View:
    """What a strategy sees when it chooses.

    Attributes:
        status (np.ndarray): (rx, ry, rz) uint8, UNKNOWN=0, FREE=1, OCCUPIED=2.
        frontier (np.ndarray): (rx, ry, rz) bool, Free Regions next to Unknown ones.
        passable (np.ndarray): (rx, ry, rz) bool, Free and not inflated.
        costs (np.ndarray): (rx, ry, rz) float path costs [m] from ``current``, inf where unreachable.
        current (tuple): (3,) int Region of the quadrotor.
        origin (np.ndarray): (3,) min corner of Region (0, 0, 0) [m].
        res (float): Region edge length [m].
        bounds (tuple or None): (lo (3,), hi (3,)) the world's bounds [m], from its file.
        sensor (uav_explorer.core.lidar.Sensor or None): the LIDAR's fan, range and mount (once a scan came).
        cells (CellMap or None): the 0.1 m Cell map, for a strategy whose class says ``needs_cells = True``.
        pose (tuple or None): (position (3,) [m], yaw [rad]) of the quadrotor at this grid.
    """
    status: np.ndarray
    frontier: np.ndarray
    passable: np.ndarray
    costs: np.ndarray
    current: tuple
    origin: np.ndarray
    res: float
    bounds: tuple = None
    sensor: object = None
    cells: object = None
    pose: tuple = None


@dataclasses.dataclass
class CellMap:
    """The Cell-level map of occupancy_grid (its `cell_grid` topic).

    Attributes:
        states (np.ndarray): (nx, ny, nz) uint8 UNKNOWN / FREE / OCCUPIED per Cell.
        origin (np.ndarray): (3,) min corner of Cell (0, 0, 0) [m].
        res (float): Cell edge [m].
    """
    states: np.ndarray
    origin: np.ndarray
    res: float


def make_view(status, frontier, passable, current, origin, res, allow=None, **extra):
    """A :class:`View` whose ``costs`` come from :func:`astar.costs_from` at ``current``.

    Args are the :class:`View` fields; ``allow`` ((rx, ry, rz) bool or None) are extra traversable
    Regions as in A*; ``extra`` holds the optional fields (bounds, sensor, cells, pose). Returns: View.
    """
    current = tuple(int(v) for v in current)
    costs = astar.costs_from(passable, current, res, allow=allow)
    return View(status=status, frontier=frontier, passable=passable, costs=costs, current=current,
                origin=np.asarray(origin, dtype=np.float64), res=float(res), **extra)


def inside(region, shape):
    """Whether a Region index (3 ints) lies in a grid of `shape`."""
    return len(region) == 3 and all(0 <= v < n for v, n in zip(region, shape))


def reachable(view, mask):
    """Flat indices (C order, ascending) of the Regions in mask that are reachable, minus current."""
    mask = mask & np.isfinite(view.costs)
    current = tuple(int(v) for v in view.current)
    if inside(current, mask.shape):
        mask[current] = False
    return np.flatnonzero(mask)


def region(view, flat_index):
    """The Region index (a tuple of 3 ints) of a flat (C-order) index into the view's grid."""
    return tuple(int(v) for v in np.unravel_index(int(flat_index), view.costs.shape))
