"""The exploration decision loop, ROS-free (FUEL splits FastExplorationFSM the same way).

Two states. TAKEOFF: fly straight up to the world's takeoff height, then EXPLORE. EXPLORE: on every
Region grid, check the replan triggers — no goal, arrived (within ``arrival_tolerance``), the path
blocked (a Region of it no longer passable), stalled (no 0.25 m of progress for ``stall_ns``), goal
timeout (``goal_ns`` on one goal) — and on one, ask the strategy for a goal (its fallback when it has
none), ask the planner for a path, and hand the path on. It never stops while time remains.

A strategy's goal is a Region index (a tuple of 3 ints: fly to its centre, keep the yaw) or a
:class:`uav_explorer.planning.view.Goal` pose (x, y, z [m], yaw [rad]).

The node (uav_explorer.ros.nodes.nbv_planner) feeds it a pose and a Region grid and publishes what
:meth:`Explorer.step` returns; the path planner comes in as a function, so every transition is
tested without a master (test/unit/test_explorer.py).
"""
import collections
import logging
import time

import numpy as np

from uav_explorer.planning import astar, view as view_mod
from uav_explorer.planning.view import Goal
from uav_explorer.core.status import FREE, UNKNOWN

LOG = logging.getLogger(__name__)

TAKEOFF, EXPLORE = 'takeoff', 'explore'
WARN_EVERY_NS = 5_000_000_000

#: What one step decided: ``plan`` ((N, 3) points [m] from the quadrotor's position, or None when
#: nothing is to be published), ``yaw`` (the goal's yaw [rad] or None: keep the yaw), ``replanned``
#: (a replan was triggered, for the `replans` counter), ``why`` (the trigger, '' without one) and
#: ``planning_s`` (the CPU time [s] of this thread the decision took: the View's path costs, the
#: strategy and its fallback; None without a decision).
Step = collections.namedtuple('Step', 'plan yaw replanned why planning_s', defaults=(None,))
NOTHING = Step(None, None, False, '')


class Explorer:
    """The decision loop of one trial.

    Args:
        strategy: an object with ``choose(view)`` (uav_explorer.planning.registry).
        fallback: a strategy used when ``strategy`` has no goal (None: hover instead).
        plan (callable): (start (3,), goal (3,), allow_unknown, stamp_ns) -> (points (N, 3) or None,
            message): the path planner (A*).
        takeoff_z (float): [m] takeoff height above the map floor, as a z coordinate.
        arrival_tolerance (float): [m]. stall_ns, goal_ns (int): [ns] of sim time.
        takeoff_tolerance (float): [m] takeoff is done this near takeoff_z.
        allow_unknown (bool): paths may cross Unknown Regions.
        name (str): the strategy's name, for the log.
        view_extra (dict): more View fields (see uav_explorer.planning.view.View) given to every choose.
    """

    def __init__(self, strategy, fallback, plan, takeoff_z, arrival_tolerance=0.3, stall_ns=8_000_000_000,
                 goal_ns=40_000_000_000, takeoff_tolerance=0.2, allow_unknown=False, name='', view_extra=None):
        self.strategy, self.fallback, self.plan = strategy, fallback, plan
        self.takeoff_z = float(takeoff_z)
        self.arrival = float(arrival_tolerance)
        self.stall_ns, self.goal_ns = int(stall_ns), int(goal_ns)
        self.takeoff_tol = float(takeoff_tolerance)
        self.allow_unknown = bool(allow_unknown)
        self.name = name
        self.view_extra = dict(view_extra or {})
        self.state = TAKEOFF
        self.goal = None          # (3,) position of the current goal [m]
        self.path_regions = []
        self.goal_since = 0
        self.progress = (None, 0)  # (position, stamp) of the last 0.25 m of progress
        self.replans = 0
        self.fell_back = False
        self._warned = {}  # warning kind -> sim time [ns] it was last logged

    def _warn(self, ns, kind, text, *args):
        """A warning at most every 5 s of sim time per kind (a stuck state would say it every grid)."""
        if ns - self._warned.get(kind, -WARN_EVERY_NS) >= WARN_EVERY_NS:
            self._warned[kind] = ns
            LOG.warning(text, *args)

    def step(self, ns, pos, status, frontier, inflated, origin, res, yaw=None, **view):
        """One Region grid: what to publish.

        Args:
            ns (int): the grid's stamp [ns]. pos (np.ndarray): (3,) the quadrotor's position at it [m].
            status, frontier, inflated (np.ndarray): (rx, ry, rz) the Region grid.
            origin (np.ndarray): (3,) its min corner [m]. res (float): Region edge [m].
            yaw (float or None): the quadrotor's yaw [rad], for the View's pose.
            **view: View fields of this grid (cells, sensor), on top of ``view_extra``.

        Returns:
            Step.
        """
        self._view = dict(self.view_extra, pose=(np.asarray(pos), yaw), **view)
        if self.state == TAKEOFF:
            took_off = self._takeoff(ns, pos)
            if took_off is not None:
                return took_off
            # up: explore from this very grid on
        passable = (status == FREE) & ~inflated
        why = self.trigger(pos, ns, passable, origin, res)
        if not why:
            return NOTHING
        return self._replan(ns, pos, status, frontier, passable, origin, res, why)

    def _takeoff(self, ns, pos):
        """The takeoff's Step, or None once it is done (then this grid is explored)."""
        target = np.array([pos[0], pos[1], self.takeoff_z])
        if self.goal is None:
            self.goal = target
            return Step(np.vstack([pos, target]), None, False, 'takeoff')
        if abs(pos[2] - target[2]) > self.takeoff_tol:
            return NOTHING
        LOG.info('took off to %.2f m at t=%.2f s; exploring with %s', pos[2], ns * 1e-9, self.name)
        self.state = EXPLORE
        self.goal = None
        return None

    def trigger(self, pos, ns, passable, origin, res):
        """The replan trigger at this grid, or '' for none (it also tracks progress)."""
        if self.goal is None:
            return 'no goal'
        if np.linalg.norm(pos - self.goal) < self.arrival:
            return 'arrived'
        here = astar.point_to_region(pos, origin, res)
        if any(not passable[r] for r in self.path_regions if r != here):
            return 'path blocked'
        last, since = self.progress
        if last is None or np.linalg.norm(pos - last) > 0.25:
            self.progress = (pos, ns)
        elif ns - since > self.stall_ns:
            return 'stalled'
        if ns - self.goal_since > self.goal_ns:
            return 'goal timeout'
        return ''

    def _replan(self, ns, pos, status, frontier, passable, origin, res, why):
        allow = (status == UNKNOWN) if self.allow_unknown else None
        here = astar.nearest_passable(astar.traversable(passable, allow), astar.point_to_region(pos, origin, res))
        self.replans += 1
        self.goal, self.path_regions = None, []
        if here is None:
            self._warn(ns, 'stuck', 'no passable Region near %s; hovering', np.round(pos, 2))
            return Step(None, None, True, why)
        started = time.thread_time()
        view = view_mod.make_view(status, frontier, passable, here, origin, res, allow=allow, **self._view)
        goal = self.strategy.choose(view)
        if goal is None and self.fallback is not None:
            if not self.fell_back:
                LOG.info('t=%.1f s: no reachable %s goal left; falling back to %s', ns * 1e-9, self.name,
                         getattr(self.fallback, 'name', type(self.fallback).__name__))
            self.fell_back = True
            goal = self.fallback.choose(view)
        elif goal is not None and self.fell_back:
            self.fell_back = False
        took = time.thread_time() - started
        if goal is None:
            self._warn(ns, 'nothing', 'no reachable Region at all; hovering')
            return Step(None, None, True, why, took)
        if isinstance(goal, Goal):
            centre, yaw = np.array([goal.x, goal.y, goal.z], dtype=np.float64), float(goal.yaw)
        else:
            centre, yaw = origin + (np.array(goal) + 0.5) * res, None
        points, message = self.plan(pos, centre, self.allow_unknown, ns)
        if points is None:
            self._warn(ns, 'path', 'no path to %s: %s', np.round(centre, 2).tolist(), message)
            return Step(None, None, True, why, took)
        LOG.debug('t=%.2f s %s -> goal %s', ns * 1e-9, why, np.round(centre, 2))
        self.goal = centre
        self.goal_since = ns
        self.progress = (pos, ns)
        self.path_regions = [astar.point_to_region(q, origin, res) for q in points]
        return Step(np.vstack([pos, points]), yaw, True, why, took)
