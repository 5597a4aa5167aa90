"""The path service's chain without a master: refuse the goal, snap the start, A* (astar_planner)."""
import numpy as np

from uav_explorer.components.astar_planner import plan, refuse_goal
from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN


def grid():
    status = np.full((4, 4, 2), FREE, np.uint8)
    status[2, 2, 0] = OCCUPIED
    status[0, 3, 1] = UNKNOWN
    inflated = np.zeros(status.shape, bool)
    inflated[1, 2, 0] = True
    return status, inflated


def test_goals_outside_the_bounds_or_in_obstacles_are_refused_with_a_reason():
    status, inflated = grid()
    assert 'outside the bounds' in refuse_goal((4, 0, 0), status, inflated, None)
    assert 'outside the bounds' in refuse_goal((0, -1, 0), status, inflated, None)
    assert 'inside an obstacle' in refuse_goal((2, 2, 0), status, inflated, None)
    assert 'radius' in refuse_goal((1, 2, 0), status, inflated, None)
    assert 'Unknown' in refuse_goal((0, 3, 1), status, inflated, None)
    assert refuse_goal((0, 3, 1), status, inflated, status == UNKNOWN) == ''
    assert refuse_goal((3, 3, 1), status, inflated, None) == ''


def test_a_plan_starts_from_the_nearest_passable_region_and_ends_at_the_goal_centre():
    status, inflated = grid()
    # the start stands in the inflated Region (1, 2, 0): it snaps to a passable neighbour
    answer = plan((0.75, 1.25, 0.25), (1.75, 1.75, 0.75), False, status, inflated, np.zeros(3), 0.5)
    assert answer.success and answer.message == '%d Regions' % len(answer.points)
    assert not np.array_equal(answer.points[0], [0.75, 1.25, 0.25])      # not the inflated Region
    assert np.allclose(answer.points[-1], [1.75, 1.75, 0.75])            # the goal Region's centre
    steps = np.linalg.norm(np.diff(answer.points, axis=0), axis=1)
    assert np.isclose(answer.cost, steps.sum())


def test_a_refused_goal_and_an_unknown_goal_with_leave():
    status, inflated = grid()
    refused = plan((0.25, 0.25, 0.25), (1.25, 1.25, 0.25), False, status, inflated, np.zeros(3), 0.5)
    assert not refused.success and 'inside an obstacle' in refused.message and refused.points is None
    no_leave = plan((0.25, 0.25, 0.25), (0.25, 1.75, 0.75), False, status, inflated, np.zeros(3), 0.5)
    assert not no_leave.success and 'Unknown' in no_leave.message
    leave = plan((0.25, 0.25, 0.25), (0.25, 1.75, 0.75), True, status, inflated, np.zeros(3), 0.5)
    assert leave.success and np.allclose(leave.points[-1], [0.25, 1.75, 0.75])
