"""The path follower of the paper's §III-E: P-control towards the path with a sigmoid scaling.

numpy only, ROS-free. The law, for a path densified to ``step`` and the quadrotor at p:

    i = nearest path point (searched forward from the last one)
    e = |p_i - p|
    s = 2 / (1 + exp((e - 0.9) / 0.8))          # 1.51 on the path, 1 at e = 0.9 m, -> 0 far off
    v = (p_{i+L} - p) * s * gain, clamped to |v| <= v_max

The paper writes p_{i+1} (L = 1) with ``gain`` 1 on a path densified to 0.05 m: that law is
``lookahead=0.05, gain=1.0`` here and flies at about 0.05 * 1.51 = 0.075 m/s, far too slow for a
9.5 min exploration. The default looks ``lookahead=1.0`` m ahead (L = round(1.0 / 0.05) = 20), which
cruises at about 1.51 m/s and slows down by itself on the last metre.

cmd_vel's linear part is in the yaw-aligned frame (hector's base_stabilized): rotate the world-frame
velocity with :func:`world_to_yaw_frame` before publishing.
"""
import logging
import math

import numpy as np

LOG = logging.getLogger(__name__)


def densify(points, step=0.05):
    """Subdivides a polyline into straight pieces no longer than step.

    Args:
        points (array-like): (N, 3) path vertices [m].
        step (float): largest spacing [m], > 0.

    Returns:
        np.ndarray: (M, 3) points [m]; every original point is kept (in order), the first and last
        included; consecutive points are at most ``step`` apart.
    """
    if step <= 0:
        raise ValueError('densify step must be > 0, got %r' % step)
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(p) < 2:
        return p.copy()
    seg = np.diff(p, axis=0)
    n = np.maximum(np.ceil(np.linalg.norm(seg, axis=1) / step), 1).astype(np.int64)
    owner = np.repeat(np.arange(len(seg)), n)                  # segment of each output point
    first = np.concatenate(([0], np.cumsum(n)[:-1]))
    t = (np.arange(owner.size) - first[owner]) / n[owner]       # 0, 1/n, ..., (n-1)/n
    out = p[owner] + t[:, None] * seg[owner]
    return np.vstack([out, p[-1:]])


def sigmoid_scale(e):
    """The paper's speed scaling s(e) = 2 / (1 + exp((e - 0.9) / 0.8)).

    Args:
        e (float or np.ndarray): distance from the path [m].

    Returns:
        float or np.ndarray: s, in (0, 2); 2 / (1 + exp(-1.125)) = 1.51 at e = 0, 1 at e = 0.9 m.
    """
    return 2.0 / (1.0 + np.exp((np.asarray(e, dtype=np.float64) - 0.9) / 0.8))


class PathFollower:
    """Follows a densified path with the §III-E law (see the module docstring).

    The nearest point is searched only in ``[last, last + search_ahead]`` (arc length), so on a path
    that loops or passes near itself the follower never jumps back to an earlier (or far later)
    part. A new path (different array contents) restarts the search at its first point.

    Args:
        v_max (float): speed limit [m/s] (norm of the 3-D velocity).
        lookahead (float): how far ahead of the nearest point to aim [m] of arc length; on a path
            densified to ``step`` this is L = round(lookahead / step) points.
        gain (float): proportional gain [1/s].
        goal_tolerance (float): done when the last point is this close [m].
        search_ahead (float): arc length [m] searched forward for the nearest point.
    """

    def __init__(self, v_max=2.0, lookahead=1.0, gain=1.0, goal_tolerance=0.15, search_ahead=2.0):
        if v_max <= 0 or lookahead < 0 or gain <= 0 or goal_tolerance <= 0 or search_ahead <= 0:
            raise ValueError('PathFollower needs v_max, gain, goal_tolerance, search_ahead > 0 and '
                             'lookahead >= 0')
        self.v_max = float(v_max)
        self.lookahead = float(lookahead)
        self.gain = float(gain)
        self.goal_tolerance = float(goal_tolerance)
        self.search_ahead = float(search_ahead)
        self.reset()

    def reset(self):
        """Forgets the current path: the next command starts at its first point."""
        self._path = None
        self._arc = None
        self.index = 0
        self.error = 0.0

    def _set_path(self, path):
        if self._path is not None and (path is self._path or (path.shape == self._path.shape and
                                                               np.array_equal(path, self._path))):
            return
        self._path = path.copy()
        self._arc = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))))
        self.index = 0

    def command(self, path_dense, position):
        """One control step.

        Args:
            path_dense (array-like): (M, 3) densified path [m], world frame (see :func:`densify`).
            position (array-like): (3,) the quadrotor's position [m], world frame.

        Returns:
            tuple: (velocity (3,) world frame [m/s], done bool). done (with zero velocity) when the
            last point is within goal_tolerance and the follower has reached the path's end part
            (so a closed loop is not done at its start); an empty path is done at once.
        """
        path = np.asarray(path_dense, dtype=np.float64).reshape(-1, 3)
        p = np.asarray(position, dtype=np.float64)
        if len(path) == 0:
            return np.zeros(3), True
        self._set_path(path)
        arc = self._arc
        hi = int(np.searchsorted(arc, arc[self.index] + self.search_ahead, side='right'))
        window = path[self.index:max(hi, self.index + 1)]
        d = np.linalg.norm(window - p, axis=1)
        self.index += int(np.argmin(d))
        i = self.index
        self.error = e = float(d.min())

        near_end = arc[-1] - arc[i] <= self.lookahead + self.goal_tolerance
        if near_end and np.linalg.norm(path[-1] - p) <= self.goal_tolerance:
            return np.zeros(3), True

        # L: the point whose arc length is nearest to arc[i] + lookahead, at least one ahead.
        target = arc[i] + self.lookahead
        j = int(np.searchsorted(arc, target))
        if j >= len(arc):
            j = len(arc) - 1
        elif j > 0 and target - arc[j - 1] < arc[j] - target:
            j -= 1
        j = min(max(j, i + 1), len(arc) - 1)
        v = (path[j] - p) * float(sigmoid_scale(e)) * self.gain
        speed = float(np.linalg.norm(v))
        if speed > self.v_max:
            v *= self.v_max / speed
        return v, False


class ReversalBrake:
    """Hovers first when a new path would turn the quadrotor round at speed.

    A replan can send the quadrotor back the way it came. The P-law then commands the reverse
    velocity at once, and while the vehicle decelerates (about 2 m/s^2) its momentum carries it on
    along the old direction, now pulled sideways towards the new path's first turn: on
    pillar_hall/random_walk/0 that cut took the frame from the planned 0.45 m to 0.33 m of a pillar,
    and its corner (0.354 m out) touched. Braking first keeps the overshoot on the old path, which
    was planned clear.

    A sharp turn short of a reversal does the same sideways: on pillar_hall/predefined/3 at
    t = 401.0 s, flying north-west at 1.23 m/s, a new plan turned the command 75 degrees, west; the
    momentum across the new way, |v_perp|^2 / (2 decel) = 0.35 m, carried the frame that far north
    before the turn was done, and its corner touched pillar_14. So ``sideways`` > 0 also brakes for a
    new path whose turn would carry the quadrotor more than that across it.

    The rule: at the first command of a new path, if the quadrotor is faster than ``speed``, the
    command points more than 90 degrees away from its motion (or, with ``sideways``, the motion
    across the command would carry it more than ``sideways`` on while it turns) and an obstacle is
    near the way it stops (the caller says; see :func:`obstacle_ahead`), command zero velocity until
    it is slower than ``release``; then the caller follows the path from its start
    (:func:`after_brake`). ``speed`` 0 turns the brake off. Far from obstacles a turn-back costs
    nothing and the brake would only slow the exploration down: random walk turns back about once a
    second.

    Args:
        speed (float): [m/s] brake above this speed; 0 never brakes.
        release (float): [m/s] follow the path again below this speed; < speed.
        sideways (float): [m] brake too when |v_perp|^2 / (2 decel) exceeds this; 0: reversals only.
        decel (float): [m/s^2] > 0, the deceleration a turn reaches.
    """

    def __init__(self, speed=0.8, release=0.2, sideways=0.0, decel=2.0):
        if speed < 0 or release <= 0 or (speed > 0 and release >= speed):
            raise ValueError('ReversalBrake needs speed 0 (off) or speed > release > 0, got speed %r, '
                             'release %r' % (speed, release))
        if sideways < 0 or decel <= 0:
            raise ValueError('ReversalBrake needs sideways >= 0 and decel > 0, got sideways %r, decel %r'
                             % (sideways, decel))
        self.speed = float(speed)
        self.release = float(release)
        self.sideways = float(sideways)
        self.decel = float(decel)
        self.armed = False
        self.braking = False
        self.brakes = 0

    def new_path(self):
        """A new path came: its first command decides whether to brake."""
        self.armed = True
        self.braking = False

    def filter(self, command, velocity, near=True):
        """The command to send this tick.

        Args:
            command (np.ndarray): (3,) the follower's world-frame velocity [m/s].
            velocity (array-like): (3,) the quadrotor's world-frame velocity [m/s].
            near (bool or callable): an obstacle is near (a callable is asked only when the rest of
                the rule holds).

        Returns:
            tuple: (velocity (3,) [m/s], braking bool).
        """
        v = np.asarray(velocity, dtype=np.float64)
        speed = float(np.linalg.norm(v))
        if self.armed:
            self.armed = False
            if (self.speed > 0 and speed > self.speed and self.turns(command, v, speed)
                    and (near() if callable(near) else near)):
                self.braking = True
                self.brakes += 1
        if self.braking and speed < self.release:
            self.braking = False
        if self.braking:
            return np.zeros(3), True
        return command, False

    def turns(self, command, v, speed):
        """Whether the command turns the motion v (of norm `speed`) round, or sharply enough to
        carry the quadrotor more than ``sideways`` across the command while it turns."""
        dot = float(np.dot(command, v))
        if dot < 0.0:
            return True
        if self.sideways <= 0:
            return False
        c = np.asarray(command, dtype=np.float64)
        norm = math.sqrt(float(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]))
        if norm == 0.0:
            return False
        along = dot / norm
        return max(speed * speed - along * along, 0.0) / (2.0 * self.decel) > self.sideways


def obstacle_near(occupied, origin, res, position, distance):
    """Whether an Occupied Region lies within ``distance`` of a point.

    Args:
        occupied (np.ndarray): (nx, ny, nz) bool, the Occupied Regions of a RegionGrid.
        origin (array-like): (3,) [m] min corner of Region (0, 0, 0).
        res (float): [m] Region edge.
        position (array-like): (3,) [m] the point.
        distance (float): [m] >= 0.

    Returns:
        bool: True when the box of some Occupied Region is at most ``distance`` from the point.
    """
    p = (np.asarray(position, dtype=np.float64) - np.asarray(origin, dtype=np.float64)) / res
    d = distance / res
    lo = np.maximum(np.floor(p - d).astype(np.int64), 0)
    hi = np.minimum(np.floor(p + d).astype(np.int64) + 1, occupied.shape)
    if np.any(hi <= lo):
        return False
    idx = np.argwhere(occupied[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]]) + lo
    if not len(idx):
        return False
    gap = np.maximum(np.maximum(idx - p, p - (idx + 1)), 0.0)    # per axis, to each box [Regions]
    return bool(np.min(np.einsum('ij,ij->i', gap, gap)) <= d * d)


def after_brake(points, position, step=0.05):
    """The path to follow once a brake has stopped the quadrotor: back to where the plan starts (the
    way it came: the stopping path), then the plan. Picking the plan up from where it stopped
    instead cut the corner between the two and took the centre 0.35 m from pillar_2 in a model of
    pillar_hall/random_walk/0 at t = 89.5 s (0.43 m with this; test_controller).

    Args:
        points (array-like): (N, 3) the plan's poses [m].
        position (array-like): (3,) where the quadrotor stopped [m].
        step (float): densification [m].

    Returns:
        np.ndarray: (M, 3) the densified path.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return densify(np.vstack([np.asarray(position, dtype=np.float64).reshape(1, 3), pts]), step)


def obstacle_ahead(occupied, origin, res, position, velocity, decel, distance, step=0.05):
    """Whether an Occupied Region lies within ``distance`` of the way the quadrotor goes while it
    brakes: the straight stopping path from ``position`` along ``velocity``, |v|^2 / (2 decel) long.

    The test at the position alone missed pillar_hall/random_walk/0 at t = 89.5 s (with
    surface_reach): the nearest Occupied Region was 0.33 m away, beyond ``brake_near`` 0.3 m, but the
    quadrotor flew at it at 1.42 m/s, and a new plan turned it round; it stopped 0.4 m on and a frame
    corner touched the pillar.

    Args:
        occupied, origin, res: as :func:`obstacle_near`.
        position, velocity (array-like): (3,) [m], [m/s].
        decel (float): [m/s^2] > 0, the deceleration the brake reaches.
        distance (float): [m] >= 0.
        step (float): [m] spacing of the points tested along the path (the test is exact at them).

    Returns:
        bool
    """
    p = np.asarray(position, dtype=np.float64)
    v = np.asarray(velocity, dtype=np.float64)
    speed = math.sqrt(float(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
    length = speed * speed / (2.0 * decel)
    n = int(math.ceil(length / step)) if speed > 0 else 0
    for k in range(n + 1):
        q = p + v * (length * k / n / speed) if n else p
        if obstacle_near(occupied, origin, res, q, distance):
            return True
    return False


def wrap_angle(a):
    """An angle [rad] wrapped to [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def yaw_rate(current_yaw, velocity, mode='hold', hold_yaw=0.0, k=1.0, max_rate=1.0, min_speed=0.1):
    """Yaw-rate command: hold a fixed heading, or turn to face the direction of travel.

    Args:
        current_yaw (float): [rad].
        velocity (array-like): (3,) commanded world-frame velocity [m/s].
        mode (str): 'hold' (aim at hold_yaw) or 'travel' (aim along the horizontal velocity; holds
            the current yaw below min_speed, where the direction is meaningless).
        hold_yaw (float): heading for 'hold' [rad].
        k (float): proportional gain [1/s].
        max_rate (float): limit [rad/s].
        min_speed (float): horizontal speed [m/s] below which 'travel' does not turn.

    Returns:
        float: yaw rate [rad/s], |rate| <= max_rate, along the shorter way round.
    """
    if mode == 'hold':
        target = hold_yaw
    elif mode == 'travel':
        vx, vy = float(velocity[0]), float(velocity[1])
        if math.hypot(vx, vy) < min_speed:
            return 0.0
        target = math.atan2(vy, vx)
    else:
        raise ValueError("yaw mode %r: expected 'hold' or 'travel'" % mode)
    return float(np.clip(k * wrap_angle(target - current_yaw), -max_rate, max_rate))


def world_to_yaw_frame(v, yaw):
    """Rotates a world-frame vector into the yaw-aligned frame (rotation by -yaw about z).

    Args:
        v (array-like): (3,) world-frame vector (e.g. velocity [m/s]).
        yaw (float): the body's yaw [rad].

    Returns:
        np.ndarray: (3,) the same vector in the frame whose x axis points along the heading and
        whose z axis is the world's (hector's base_stabilized).
    """
    v = np.asarray(v, dtype=np.float64)
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]])
