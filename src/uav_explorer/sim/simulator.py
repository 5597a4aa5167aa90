"""The quadrotor simulator without ROS: physics steps on an integer clock, the LIDAR, collisions.

Time is counted in physics steps and nanoseconds, so stamps are exact and schedules never drift:
at 200 Hz (config/sim.yaml) the state (100 Hz) is due every 2 steps and a scan (40 Hz) every 5.
"""
import logging
import math

import numpy as np

from uav_explorer.core import geometry, lidar
from uav_explorer.sim.flight import Command, FlightController
from uav_explorer.sim.physics import PhysicsWorld

LOG = logging.getLogger(__name__)

#: hector's Hokuyo mount: 0.097 m below base_link, upside down.
LASER_MOUNT_XYZ = (0.0, 0.0, -0.097)
LASER_MOUNT_RPY = (math.pi, 0.0, 0.0)


class Scan:
    """One LIDAR sweep (all beams at one instant).

    Attributes:
        stamp_ns (int): sim time [ns].
        ranges (np.ndarray): (n,) float32 [m]; inf where a beam met nothing within range_max.
        laser_pose (np.ndarray): (4, 4) world ← laser0_frame at the stamp.
    """

    def __init__(self, stamp_ns, ranges, laser_pose):
        self.stamp_ns, self.ranges, self.laser_pose = stamp_ns, ranges, laser_pose


class CollisionEvent:
    """A new contact of the quadrotor. Attributes: stamp_ns (int), other (str), point (3,), count (int)."""

    def __init__(self, stamp_ns, other, point, count):
        self.stamp_ns, self.other, self.point, self.count = stamp_ns, other, point, count


class Simulator:
    """Quadrotor + LIDAR in a world.

    Args:
        world (uav_explorer.core.world.World): validated world.
        seed (int): seeds the range noise.
        physics_rate (float): [Hz]; state_rate and scan rate must divide it.
        state_rate (float): [Hz] of ground_truth/state and /tf.
        laser (dict): keys of lidar.UTM30LX to override.
        flight (dict): FlightController keyword arguments.
        gui (bool): pybullet's window.
        collision_gap (float): [s] without contact that separates two collision events.
        ray_threads (int): threads for the ray cast (0: all cores); results do not depend on it.
    """

    def __init__(self, world, seed=0, physics_rate=200.0, state_rate=100.0, laser=None, flight=None, gui=False,
                 collision_gap=0.1, ray_threads=0):
        self.world = world
        self.laser = dict(lidar.UTM30LX, **(laser or {}))
        self.physics_rate = float(physics_rate)
        self.step_ns = _divide(1e9, physics_rate, 'physics_rate')
        self.state_every = _divide(physics_rate, state_rate, 'state_rate')
        self.scan_every = _divide(physics_rate, self.laser['rate'], 'laser rate')
        self.physics = PhysicsWorld(world, physics_rate, gui)
        self.flight = FlightController(self.physics.mass, self.physics.inertia, **(flight or {}))
        self.rng = np.random.default_rng(seed)
        self.ray_threads = int(ray_threads)
        self.collision_gap_steps = max(1, int(round(collision_gap * physics_rate)))
        self.steps = 0
        n = int(self.laser['beams'])
        self.angle_increment = (self.laser['angle_max'] - self.laser['angle_min']) / (n - 1)
        self.directions = lidar.beam_directions(self.laser['angle_min'], self.angle_increment, n)
        self.mount = np.eye(4)
        self.mount[:3, :3] = geometry.rpy_to_matrix(LASER_MOUNT_RPY)
        self.mount[:3, 3] = LASER_MOUNT_XYZ
        self.collisions = 0
        self._in_contact_until = -1
        self.airborne = False
        self.start_z = float(self.state()[0][2])

    @property
    def stamp_ns(self):
        """int: sim time [ns]."""
        return self.steps * self.step_ns

    @property
    def time(self):
        """float: sim time [s]."""
        return self.stamp_ns * 1e-9

    def state(self):
        """Returns: (position (3,), quaternion (4,), linear velocity (3,), angular velocity (3,)), world."""
        return self.physics.state()

    def base_pose(self):
        """Returns: np.ndarray (4, 4) world ← base_link."""
        pos, quat, _, _ = self.state()
        return geometry.transform(pos, quat)

    def command(self, linear, yaw_rate):
        """Sets the cmd_vel command (yaw-aligned linear [m/s], yaw rate [rad/s]).

        Returns:
            bool: False if it was refused (NaN/inf); the previous command stays.
        """
        return self.flight.set_command(Command(linear, yaw_rate), self.time)

    def step(self):
        """Advances one physics step.

        Returns:
            list of CollisionEvent: contacts that began in this step.
        """
        pos, quat, vel, omega = self.state()
        force, torque = self.flight.wrench(self.time, 1.0 / self.physics_rate, pos, quat, vel, omega)
        self.physics.apply(force, torque)
        self.physics.step()
        self.steps += 1
        return self._collisions()

    def _collisions(self):
        contacts = self.physics.contacts()
        if not self.airborne:
            # Until it has clearly lifted off, resting on (and bouncing on) the floor at the start
            # is not a collision.
            if self.state()[0][2] > self.start_z + 0.05 and not contacts:
                self.airborne = True
            elif all(name == 'floor' for name, _ in contacts):
                return []
        if not contacts:
            return []
        new = self.steps > self._in_contact_until
        self._in_contact_until = self.steps + self.collision_gap_steps
        if not new:
            return []
        self.collisions += 1
        name, point = contacts[0]
        LOG.info('collision #%d with %s at t=%.3f s', self.collisions, name, self.time)  # the sim node warns
        return [CollisionEvent(self.stamp_ns, name, point, self.collisions)]

    def scan_due(self):
        return self.steps % self.scan_every == 0

    def state_due(self):
        return self.steps % self.state_every == 0

    def laser_pose(self):
        """Returns: np.ndarray (4, 4) world ← laser0_frame now."""
        return self.base_pose() @ self.mount

    def scan(self):
        """Casts all beams at the current instant (one rayTestBatch call).

        Returns:
            Scan: ranges with Gaussian noise (seeded), inf for no return within range_max.
        """
        pose = self.laser_pose()
        dirs = self.directions @ pose[:3, :3].T
        o = pose[:3, 3]
        rmin, rmax = self.laser['range_min'], self.laser['range_max']
        frac = self.physics.cast(o + dirs * rmin, o + dirs * rmax, self.ray_threads)
        ranges = rmin + frac * (rmax - rmin)
        noise = self.rng.normal(0.0, self.laser['noise_stddev'], len(ranges))
        hit = np.isfinite(ranges)
        ranges[hit] = np.clip(ranges[hit] + noise[hit], rmin, rmax)
        return Scan(self.stamp_ns, ranges.astype(np.float32), pose)

    def close(self):
        self.physics.close()


def _divide(a, b, what):
    q = a / b
    if abs(q - round(q)) > 1e-9 or round(q) < 1:
        raise ValueError('%s %g does not divide %g evenly' % (what, b, a))
    return int(round(q))
