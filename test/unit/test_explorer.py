"""The explorer core's states and replan triggers, without a master (uav_explorer.planning.explorer)."""
import logging

import numpy as np
import pytest

from uav_explorer.planning import explorer
from uav_explorer.planning.explorer import EXPLORE, TAKEOFF, Explorer, Goal
from uav_explorer.core.status import FREE, OCCUPIED

S = 1_000_000_000  # one second [ns]
ORIGIN, RES = np.zeros(3), 1.0


class Scripted:
    """A strategy that returns the goals it is given, one per choose, and records what it saw."""

    def __init__(self, *goals):
        self.goals, self.views = list(goals), []

    def choose(self, view):
        self.views.append(view)
        return self.goals.pop(0) if self.goals else None


class Planner:
    """A straight-line path planner; fails when told to."""

    def __init__(self):
        self.calls, self.fail = [], ''

    def __call__(self, start, goal, allow_unknown, ns):
        self.calls.append((np.array(start), np.array(goal), allow_unknown, ns))
        if self.fail:
            return None, self.fail
        return np.array([goal]), ''


def grid(shape=(6, 6, 4)):
    status = np.full(shape, FREE, dtype=np.uint8)
    return status, np.zeros(shape, bool), np.zeros(shape, bool)


def flying(strategy, fallback=None, **kw):
    """An explorer past its takeoff (at 2 m above the floor, Region (1, 1, 2))."""
    planner = Planner()
    e = Explorer(strategy, fallback, planner, takeoff_z=2.5, **kw)
    status, front, infl = grid()
    pos = np.array([1.5, 1.5, 0.2])
    first = e.step(0, pos, status, front, infl, ORIGIN, RES)
    assert e.state == TAKEOFF and first.why == 'takeoff'
    np.testing.assert_allclose(first.plan, [[1.5, 1.5, 0.2], [1.5, 1.5, 2.5]])
    assert not first.replanned
    return e, planner


def test_takeoff_waits_for_the_height_then_explores_on_the_same_grid():
    e, planner = flying(Scripted((4, 4, 2)))
    status, front, infl = grid()
    assert e.step(S, np.array([1.5, 1.5, 1.0]), status, front, infl, ORIGIN, RES) == explorer.NOTHING
    assert e.state == TAKEOFF
    step = e.step(2 * S, np.array([1.5, 1.5, 2.4]), status, front, infl, ORIGIN, RES)
    assert e.state == EXPLORE and step.replanned and step.why == 'no goal'
    np.testing.assert_allclose(step.plan, [[1.5, 1.5, 2.4], [4.5, 4.5, 2.5]])  # to the Region's centre
    assert step.yaw is None  # a Region goal keeps the yaw
    assert e.replans == 1 and planner.calls[0][3] == 2 * S


def explore(strategy, fallback=None, **kw):
    e, planner = flying(strategy, fallback, **kw)
    status, front, infl = grid()
    step = e.step(S, np.array([1.5, 1.5, 2.5]), status, front, infl, ORIGIN, RES)
    return e, planner, step


def test_no_trigger_while_flying_toward_the_goal():
    e, planner, step = explore(Scripted((4, 1, 2), (1, 4, 2)))
    status, front, infl = grid()
    assert e.step(2 * S, np.array([2.5, 1.5, 2.5]), status, front, infl, ORIGIN, RES) == explorer.NOTHING
    assert len(planner.calls) == 1


def test_arrival_replans():
    e, planner, _ = explore(Scripted((4, 1, 2), (1, 4, 2)))
    status, front, infl = grid()
    step = e.step(3 * S, np.array([4.4, 1.5, 2.5]), status, front, infl, ORIGIN, RES)
    assert step.why == 'arrived' and step.replanned
    np.testing.assert_allclose(step.plan[-1], [1.5, 4.5, 2.5])


def test_a_path_region_that_becomes_occupied_replans():
    e, planner, _ = explore(Scripted((4, 1, 2), (1, 4, 2)))
    status, front, infl = grid()
    status[4, 1, 2] = OCCUPIED  # on the path
    step = e.step(2 * S, np.array([2.5, 1.5, 2.5]), status, front, infl, ORIGIN, RES)
    assert step.why == 'path blocked'
    infl2 = grid()[2]
    infl2[4, 1, 2] = True  # inflated counts as blocked too
    e2, _, _ = explore(Scripted((4, 1, 2), (1, 4, 2)))
    assert e2.step(2 * S, np.array([2.5, 1.5, 2.5]), grid()[0], grid()[1], infl2, ORIGIN, RES).why == 'path blocked'


def test_a_stall_replans_after_stall_timeout():
    e, planner, _ = explore(Scripted((4, 1, 2), (1, 4, 2)), stall_ns=3 * S)
    status, front, infl = grid()
    stuck = np.array([1.6, 1.5, 2.5])  # less than 0.25 m from where the goal was set
    for t in (2, 3, 4):
        assert e.step(t * S, stuck, status, front, infl, ORIGIN, RES) == explorer.NOTHING
    assert e.step(5 * S, stuck, status, front, infl, ORIGIN, RES).why == 'stalled'


def test_a_goal_that_takes_too_long_replans():
    e, planner, _ = explore(Scripted((5, 1, 2), (1, 4, 2)), goal_ns=4 * S, stall_ns=100 * S)
    status, front, infl = grid()
    x = 1.5
    for t in range(2, 6):  # progressing, but slowly
        x += 0.3
        assert e.step(t * S, np.array([x, 1.5, 2.5]), status, front, infl, ORIGIN, RES) == explorer.NOTHING
    assert e.step(6 * S, np.array([x + 0.3, 1.5, 2.5]), status, front, infl, ORIGIN, RES).why == 'goal timeout'


def test_the_fallback_takes_over_and_is_said_once(caplog):
    caplog.set_level(logging.INFO, logger='uav_explorer.planning.explorer')
    e, planner, step = explore(Scripted(), fallback=Scripted((3, 3, 2), (2, 2, 2)), name='frontier')
    np.testing.assert_allclose(step.plan[-1], [3.5, 3.5, 2.5])
    assert e.fell_back
    status, front, infl = grid()
    e.step(2 * S, np.array([3.5, 3.5, 2.5]), status, front, infl, ORIGIN, RES)  # arrived: falls back again
    said = [r.getMessage() for r in caplog.records if 'falling back' in r.getMessage()]
    assert len(said) == 1 and 'frontier' in said[0]


def test_the_strategy_takes_back_over_when_it_has_a_goal_again():
    strategy = Scripted(None, (4, 4, 2))
    e, planner, step = explore(strategy, fallback=Scripted((3, 3, 2)))
    assert e.fell_back
    status, front, infl = grid()
    step = e.step(2 * S, np.array([3.5, 3.5, 2.5]), status, front, infl, ORIGIN, RES)
    assert not e.fell_back
    np.testing.assert_allclose(step.plan[-1], [4.5, 4.5, 2.5])


def test_no_goal_and_no_fallback_hovers_and_tries_again_next_grid():
    e, planner, step = explore(Scripted())
    assert step.replanned and step.plan is None and e.goal is None
    status, front, infl = grid()
    assert e.step(2 * S, np.array([1.5, 1.5, 2.5]), status, front, infl, ORIGIN, RES).why == 'no goal'


def test_no_passable_region_near_hovers():
    e, planner = flying(Scripted((4, 4, 2)))
    status, front, infl = grid()
    infl[:] = True
    step = e.step(S, np.array([1.5, 1.5, 2.5]), status, front, infl, ORIGIN, RES)
    assert e.state == EXPLORE and step.replanned and step.plan is None and not planner.calls


def test_a_refused_path_is_no_plan_and_replans_next_grid():
    e, planner = flying(Scripted((4, 4, 2), (2, 2, 2)))
    planner.fail = 'goal is in an obstacle'
    status, front, infl = grid()
    step = e.step(S, np.array([1.5, 1.5, 2.5]), status, front, infl, ORIGIN, RES)
    assert step.replanned and step.plan is None
    planner.fail = ''
    step = e.step(2 * S, np.array([1.5, 1.5, 2.5]), status, front, infl, ORIGIN, RES)
    assert step.why == 'no goal'
    np.testing.assert_allclose(step.plan[-1], [2.5, 2.5, 2.5])


def test_a_goal_pose_keeps_its_position_and_yaw():
    e, planner, step = explore(Scripted(Goal(4.2, 3.1, 1.7, 1.25)))
    np.testing.assert_allclose(step.plan[-1], [4.2, 3.1, 1.7])
    assert step.yaw == pytest.approx(1.25)
    np.testing.assert_allclose(planner.calls[-1][1], [4.2, 3.1, 1.7])


def test_the_view_carries_what_the_strategy_needs():
    strategy = Scripted((4, 4, 2))
    explore(strategy, allow_unknown=True, view_extra={'bounds': (np.zeros(3), np.full(3, 6.0))})
    view = strategy.views[0]
    assert view.current == (1, 1, 2) and np.isfinite(view.costs[4, 4, 2])
    np.testing.assert_allclose(view.bounds[1], 6.0)
