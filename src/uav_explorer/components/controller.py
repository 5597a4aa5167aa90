"""The `controller` component: the paper's P-controller (§III-E) following the newest plan, one command
per control tick of sim time, ROS-free.

The command for tick t is computed from the state at t and the newest plan; a plan that comes while
the sim waits at t (the planner publishes on the grid of t) recomputes the command of t, so the sim
always applies the same command whatever the message order. A plan stamped t that comes before the
state of t waits for it: the follower keeps progress along its path, so the tick of t must see the
old plan first, as it does when the messages come in their usual order.

A plan whose goal carries a yaw turns the quadrotor to it at ``yaw_gain``, limited to ``max_yaw_rate``,
and holds it afterwards; a plan without keeps ``yaw_mode``.

A plan that turns the quadrotor round while it is fast and near an obstacle starts with a hover
(uav_explorer.control.controller.ReversalBrake): the near test asks the Region grid of the plan's own
stamp, the map the plan was made on, so it waits for that grid as it waits for the state.
``brake_speed`` 0 is the paper's law, without it.
"""
import logging

import numpy as np

from uav_explorer.control import controller
from uav_explorer.core.params import Param, Spec, non_negative, one_of, positive

LOG = logging.getLogger(__name__)

#: grids kept for the plans still to come (a plan is stamped with its grid, a few ticks later at most)
GRIDS_KEPT = 64

PARAMS = Spec('controller', [
    Param('world', str, 'a world name or path (whether it is cluttered: see ~brake)'),
    Param('brake', str, "the cluttered-world settings: 'auto' (the world's file says), 'true' or 'false'"),
    Param('rate', float, '[Hz] control ticks on sim time (a divisor of the sync rate)', positive),
    Param('v_max', float, '[m/s] speed limit', positive),
    Param('lookahead', float, '[m] how far along the path the P-controller aims', non_negative),
    Param('gain', float, '[1/s] P gain on the distance to the lookahead point', positive),
    Param('step', float, '[m] path densification', positive),
    Param('goal_tolerance', float, '[m] the goal counts as reached within this', positive),
    Param('yaw_mode', str, "'hold' (the yaw at the start) or 'travel' (turn toward the direction of travel)",
          one_of('hold', 'travel')),
    Param('yaw_gain', float, '[1/s] P gain on the yaw error', positive),
    Param('max_yaw_rate', float, '[rad/s] yaw-rate limit', positive),
    Param('brake_speed', float, '[m/s] a new plan that turns the quadrotor round above this speed starts '
          'with a hover (controller.ReversalBrake); 0: never', non_negative),
    Param('brake_release', float, '[m/s] the hover ends below this speed', positive),
    Param('brake_near', float, '[m] ... and only when an Occupied Region (region_grid of the plan\'s stamp) '
          'is this close to the way the quadrotor stops (controller.obstacle_ahead)', non_negative),
    Param('brake_sideways', float, '[m] ... or that turns it sharply enough to carry it more than this '
          'across the new way while it turns (|v_perp|^2 / (2 brake_decel)); 0: reversals only', non_negative),
    Param('brake_decel', float, '[m/s^2] the deceleration that way is worked out with: |v|^2 / (2 decel) long',
          positive),
    Param('lockstep', bool, "acknowledge on `processed` (false: the node runs free, as in replay)"),
])


class Follower:
    """Follows plans on states; hands each command to ``publish(linear (3,), yaw_rate)``.

    Args:
        P (dict): PARAMS' values.
        publish (callable): (linear in the yaw-aligned frame (3,) [m/s], yaw rate [rad/s]).
        acked (callable or None): (stamp_ns or None, consumed_ns or None) after a tick or a plan is
            handled (the node acknowledges it; ``commands`` says how many commands so far).

    Raises (from the constructor):
        ValueError: a brake release not below the brake speed (the one check PARAMS leave).
    """

    def __init__(self, P, publish, acked=None):
        self.period = int(round(1e9 / P['rate']))
        self.step = P['step']
        self.follower = controller.PathFollower(v_max=P['v_max'], lookahead=P['lookahead'], gain=P['gain'],
                                                goal_tolerance=P['goal_tolerance'])
        try:
            self.brake = controller.ReversalBrake(P['brake_speed'], P['brake_release'], P['brake_sideways'],
                                                  P['brake_decel'])
        except ValueError:
            raise ValueError('~brake_release: must be below ~brake_speed (%g m/s), got %g'
                             % (P['brake_speed'], P['brake_release']))
        self.brake_near = P['brake_near']
        self.brake_decel = P['brake_decel']
        self.lockstep = P['lockstep']
        self.publish, self.acked = publish, acked or (lambda stamp, consumed: None)
        self.grids = {}        # stamp ns -> (occupied (nx, ny, nz) bool, origin, res), for the brake
        self.grid = None       # the one of the plan being followed
        self.yaw_mode = P['yaw_mode']
        self.yaw_gain = P['yaw_gain']
        self.max_yaw_rate = P['max_yaw_rate']
        self.path = None
        self.points = None     # the plan's poses, for the path after a brake
        self.plan_stamp = 0
        self.tick = None       # (stamp, position, yaw, world-frame velocity) of the newest control tick
        self.state_ns = -1     # stamp of the newest state handled
        self.deferred = None   # a plan stamped after state_ns, held until its state has been handled
        self.hold_yaw = None
        self.goal_yaw = None   # the newest plan's goal yaw: turn to it, and hold it from then on
        self.commands = 0
        self.logged_brakes = 0

    @property
    def uses_grid(self):
        """Whether the brake needs the Region grids (of the plans' stamps)."""
        return self.brake.speed > 0

    def take_grid(self, ns, grid):
        """A Region grid: (occupied (nx, ny, nz) bool, origin (3,), res), or () when it was unreadable."""
        self.grids[ns] = grid
        keep = 1 if not self.lockstep else GRIDS_KEPT
        for t in sorted(self.grids)[:-keep]:
            del self.grids[t]
        self.take_deferred()

    def grid_for(self, ns):
        """The Occupied Regions of the grid stamped ns, the one the plan of ns was made on; None while it
        has not come (lock-step); () when the brake is off or no grid came. Without lock-step (replay)
        the newest grid stands in."""
        if self.brake.speed == 0:
            return ()
        if ns in self.grids:
            return self.grids[ns]
        if self.lockstep:
            return None
        return self.grids[max(self.grids)] if self.grids else ()

    def take_plan(self, ns, points, yaw):
        """A plan of stamp ns: points (N, 3) [m], the goal's yaw [rad] or None (keep the yaw)."""
        grid = self.grid_for(ns)
        if ns > self.state_ns or grid is None:
            self.deferred = (ns, points, yaw)
            return
        self.grid = grid
        if yaw is not None:
            self.goal_yaw = yaw
        self.points = points
        self.path = controller.densify(points, self.step) if len(points) else None
        self.follower.reset()
        self.brake.new_path()
        self.plan_stamp = ns
        if self.tick is not None:
            self.command()
        self.acked(None, self.plan_stamp)

    def take_state(self, ns, position, yaw, velocity):
        """A state of stamp ns: position (3,) [m], yaw [rad], world-frame velocity (3,) [m/s]."""
        if ns % self.period == 0:
            self.tick = (ns, position, yaw, velocity)
            if self.hold_yaw is None:
                self.hold_yaw = self.tick[2]
            self.command()
            self.acked(ns, None)
        self.state_ns = ns
        self.take_deferred()

    def take_deferred(self):
        """Takes the held plan once the state of its stamp has been handled (take_plan holds it again
        while its grid has not come)."""
        if self.deferred is not None and self.deferred[0] <= self.state_ns:
            plan, self.deferred = self.deferred, None
            self.take_plan(*plan)

    def command(self):
        _, pos, yaw, vel = self.tick
        if self.path is None:
            return
        v, _ = self.follower.command(self.path, pos)
        was_braking = self.brake.braking
        v, braking = self.brake.filter(v, vel, near=lambda: bool(self.grid) and controller.obstacle_ahead(
            *self.grid, pos, vel, self.brake_decel, self.brake_near))
        if was_braking and not braking:  # stopped: back along the way it came to the plan's start, then on
            self.path = controller.after_brake(self.points, pos, self.step)
            self.follower.reset()
            v, _ = self.follower.command(self.path, pos)
        if braking:  # the nearest-point search starts again from the path's first point when it ends
            self.follower.reset()
            if self.brake.brakes != self.logged_brakes:
                self.logged_brakes = self.brake.brakes
                LOG.info('braking before a plan that turns back (#%d, %.2f m/s at %.2f %.2f %.2f)',
                         self.brake.brakes, float(np.linalg.norm(vel)), *pos)
        if self.goal_yaw is None:
            wz = controller.yaw_rate(yaw, v, mode=self.yaw_mode, hold_yaw=self.hold_yaw, k=self.yaw_gain,
                                     max_rate=self.max_yaw_rate)
        else:  # a goal pose's yaw, rate-limited
            wz = controller.yaw_rate(yaw, v, mode='hold', hold_yaw=self.goal_yaw, k=self.yaw_gain,
                                     max_rate=self.max_yaw_rate)
        lin = controller.world_to_yaw_frame(v, yaw)
        self.commands += 1
        self.publish(lin, float(wz))
