"""The astar_planner node's refusals (no master: the check is a plain function of the grid)."""
import numpy as np

from uav_explorer.msg import RegionGrid
from uav_explorer.nodes.astar_planner import AstarPlanner


def grid():
    status = np.full((4, 4, 2), RegionGrid.FREE, np.uint8)
    status[2, 2, 0] = RegionGrid.OCCUPIED
    status[0, 3, 1] = RegionGrid.UNKNOWN
    inflated = np.zeros(status.shape, bool)
    inflated[1, 2, 0] = True
    return status, inflated


def test_goals_outside_the_bounds_or_in_obstacles_are_refused_with_a_reason():
    status, inflated = grid()
    refuse = AstarPlanner.refuse_goal
    assert 'outside the bounds' in refuse((4, 0, 0), status, inflated, None)
    assert 'outside the bounds' in refuse((0, -1, 0), status, inflated, None)
    assert 'inside an obstacle' in refuse((2, 2, 0), status, inflated, None)
    assert 'radius' in refuse((1, 2, 0), status, inflated, None)
    assert 'Unknown' in refuse((0, 3, 1), status, inflated, None)
    assert refuse((0, 3, 1), status, inflated, status == RegionGrid.UNKNOWN) == ''
    assert refuse((3, 3, 1), status, inflated, None) == ''
