"""The quadrotor's on-board velocity controller (what hector_quadrotor_controller does for cmd_vel).

ROS-free and pybullet-free: state in, world-frame force and torque out. A cascade: velocity error
→ desired acceleration → thrust vector (tilting the airframe, so the scan plane tilts as on a real
quadrotor) → attitude PD → torque; thrust acts along the body z axis only.
"""
import math

import numpy as np

from uav_explorer.core import geometry
G = 9.81


class Command:
    """A velocity command as cmd_vel carries it.

    Attributes:
        linear (np.ndarray): (3,) [m/s] in the yaw-aligned frame (hector's base_stabilized).
        yaw_rate (float): [rad/s].
    """

    def __init__(self, linear=(0.0, 0.0, 0.0), yaw_rate=0.0):
        self.linear = np.asarray(linear, dtype=np.float64)
        self.yaw_rate = float(yaw_rate)

    def is_finite(self):
        return bool(np.all(np.isfinite(self.linear)) and math.isfinite(self.yaw_rate))


class FlightController:
    """Tracks cmd_vel; holds position when commands stop.

    Args:
        mass (float): [kg].
        inertia (np.ndarray): (3,) principal moments [kg m²].
        max_xy, max_z, max_yaw_rate (float): command limits [m/s], [m/s], [rad/s].
        max_accel (float): [m/s²] horizontal acceleration limit.
        max_tilt (float): [rad].
        velocity_gain (float): [1/s].
        position_gain (float): [1/s] for the hover hold.
        attitude_frequency (float): [rad/s] natural frequency of the attitude loop.
        timeout (float): [s] without a command → hover in place.
    """

    def __init__(self, mass, inertia, max_xy=2.0, max_z=1.0, max_yaw_rate=1.5, max_accel=4.0,
                 max_tilt=0.5, velocity_gain=4.0, position_gain=1.5, attitude_frequency=25.0, timeout=0.5):
        self.mass = float(mass)
        self.inertia = np.asarray(inertia, dtype=np.float64)
        self.max_xy, self.max_z, self.max_yaw_rate = max_xy, max_z, max_yaw_rate
        self.max_accel, self.max_tilt = max_accel, max_tilt
        self.kv, self.kp = velocity_gain, position_gain
        self.kr = self.inertia * attitude_frequency ** 2
        self.kw = self.inertia * 2.0 * 0.9 * attitude_frequency
        self.timeout = timeout
        self.command = Command()
        self.command_time = -math.inf
        self.hold = None
        self.yaw_target = None

    def set_command(self, command, t):
        """Takes a new command at sim time t [s]; returns False (and keeps the old one) if it holds
        NaN or inf."""
        if not command.is_finite():
            return False
        lin = command.linear.copy()
        n = np.hypot(lin[0], lin[1])
        if n > self.max_xy:
            lin[:2] *= self.max_xy / n
        lin[2] = np.clip(lin[2], -self.max_z, self.max_z)
        self.command = Command(lin, np.clip(command.yaw_rate, -self.max_yaw_rate, self.max_yaw_rate))
        self.command_time = t
        self.hold = None
        return True

    def hovering(self, t):
        """bool: no command for `timeout` seconds of sim time."""
        return t - self.command_time > self.timeout

    def wrench(self, t, dt, position, quaternion, velocity, omega):
        """The force and torque for the next physics step.

        Args:
            t (float): sim time [s]. dt (float): step [s].
            position (3,), quaternion xyzw (4,), velocity (3,), omega (3,): world frame.

        Returns:
            (force (3,) [N], torque (3,) [N m]), world frame.
        """
        rot = geometry.quaternion_to_matrix(quaternion)
        yaw = math.atan2(rot[1, 0], rot[0, 0])
        if self.yaw_target is None:
            self.yaw_target = yaw
        if self.hovering(t):
            if self.hold is None:
                self.hold = (position.copy(), yaw)
                self.yaw_target = yaw
            v_des = np.clip(self.kp * (self.hold[0] - position), -self.max_xy, self.max_xy)
            yaw_rate = 0.0
        else:
            c, s = math.cos(yaw), math.sin(yaw)
            lin = self.command.linear
            v_des = np.array([c * lin[0] - s * lin[1], s * lin[0] + c * lin[1], lin[2]])
            yaw_rate = self.command.yaw_rate
            self.yaw_target = _wrap(self.yaw_target + yaw_rate * dt)
        accel = self.kv * (v_des - velocity)
        h = np.hypot(accel[0], accel[1])
        if h > self.max_accel:
            accel[:2] *= self.max_accel / h
        thrust = self.mass * (accel + np.array([0.0, 0.0, G]))
        thrust[2] = max(thrust[2], 0.2 * self.mass * G)
        # Limit the tilt: the horizontal part of the thrust may be at most tan(max_tilt) of its vertical part.
        h = np.hypot(thrust[0], thrust[1])
        limit = thrust[2] * math.tan(self.max_tilt)
        if h > limit:
            thrust[:2] *= limit / h
        z_des = thrust / np.linalg.norm(thrust)
        x_c = np.array([math.cos(self.yaw_target), math.sin(self.yaw_target), 0.0])
        y_des = _cross(z_des, x_c)
        y_des /= np.linalg.norm(y_des)
        r_des = np.column_stack([_cross(y_des, z_des), y_des, z_des])
        # Attitude error on SO(3) (Lee et al.), in the body frame.
        e = 0.5 * (r_des.T @ rot - rot.T @ r_des)
        e_r = np.array([e[2, 1], e[0, 2], e[1, 0]])
        omega_b = rot.T @ omega
        omega_des = np.array([0.0, 0.0, yaw_rate])
        torque_b = -self.kr * e_r - self.kw * (omega_b - rot.T @ omega_des) \
            + _cross(omega_b, self.inertia * omega_b)
        force = rot[:, 2] * float(thrust @ rot[:, 2])
        return force, rot @ torque_b


def _cross(a, b):
    # np.cross costs ~30 us on 3-vectors; this runs at the physics rate.
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi
