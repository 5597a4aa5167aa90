"""2-D LIDAR geometry: beam angles, polar to Cartesian, sorting ranges into hits and no-returns.

ROS-free. Angles follow the sensor_msgs/LaserScan convention θ_i = angle_min + i·angle_increment,
counter-clockwise about the laser frame's z axis from its x axis. (The paper's θ = π − (…) flips x
and the seed code used 180 for π and read every beam as ranges[0]: docs/departures.md.)
"""
import dataclasses

import numpy as np

#: hector_quadrotor's Hokuyo UTM-30LX.
UTM30LX = dict(rate=40.0, beams=1081, angle_min=-2.3562, angle_max=2.3562, range_min=0.2, range_max=30.0,
               noise_stddev=0.004)


def beam_angles(angle_min, angle_increment, n):
    """Returns: np.ndarray (n,) the beam angles [rad]."""
    return angle_min + angle_increment * np.arange(n, dtype=np.float64)


def beam_directions(angle_min, angle_increment, n):
    """Returns: np.ndarray (n, 3) unit beam directions in the laser frame (z = 0)."""
    a = beam_angles(angle_min, angle_increment, n)
    return np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=1)


def classify(ranges, range_min, range_max):
    """Sorts ranges the way mapping uses them (REP 117).

    Args:
        ranges (np.ndarray): (n,) [m].
        range_min, range_max (float): [m].

    Returns:
        (hit (n,) bool, no_return (n,) bool, invalid (n,) bool): a finite range in
        [range_min, range_max] is a hit; +inf or a finite range above range_max is a beam that
        met nothing (it clears free space); NaN, -inf, negative or below range_min is invalid
        and skipped.
    """
    r = np.asarray(ranges, dtype=np.float64)
    with np.errstate(invalid='ignore'):
        hit = np.isfinite(r) & (r >= range_min) & (r <= range_max)
        no_return = (r == np.inf) | (np.isfinite(r) & (r > range_max))
    return hit, no_return, ~(hit | no_return)


def polar_to_cartesian(ranges, angle_min, angle_increment):
    """Laser-frame points of the beams.

    Args:
        ranges (np.ndarray): (n,) [m]; must be finite where the result is used.
        angle_min, angle_increment (float): [rad].

    Returns:
        np.ndarray: (n, 3) [m] in the laser frame, z = 0.
    """
    r = np.asarray(ranges, dtype=np.float64)
    return beam_directions(angle_min, angle_increment, len(r)) * r[:, None]


def split_cloud(points, returned, origin, reach):
    """Splits a laser_to_cloud cloud into what a map integrates.

    Args:
        points (np.ndarray): (N, 3) [m]. returned (np.ndarray): (N,) bool, the `ret` field.
        origin (np.ndarray): (3,) sensor origin [m].
        reach (float): [m] how far a beam without return clears.

    Returns:
        (hits (H, 3), clear_ends (M, 3), nonfinite (int)): the hits; the no-return beams' ends moved
        to `reach` from the origin along their beams; how many non-finite points were dropped.
    """
    finite = np.all(np.isfinite(points), axis=1)
    hits = points[finite & returned]
    ends = points[finite & ~returned]
    if len(ends):
        d = ends - origin
        ends = origin + d * (reach / np.maximum(np.linalg.norm(d, axis=1), 1e-9))[:, None]
    return hits, ends, int((~finite).sum())


@dataclasses.dataclass(frozen=True)
class Sensor:
    """What a planner knows of the LIDAR, to cast its rays from a candidate pose.

    Attributes:
        angle_min, angle_max (float): [rad] the first and last beam in the laser frame (LaserScan).
        beams (int): beams per scan.
        range_min, range_max (float): [m].
        mount (np.ndarray): (4, 4) the laser frame in the body frame (base_link <- laser).
    """
    angle_min: float
    angle_max: float
    beams: int
    range_min: float
    range_max: float
    mount: np.ndarray

    @property
    def blind_sector(self):
        """(start, end) [rad] in the laser frame, counter-clockwise: the angles no beam covers."""
        return self.angle_max, self.angle_min + 2 * np.pi

    def directions(self):
        """np.ndarray: (beams, 3) unit beam directions in the laser frame."""
        return beam_directions(self.angle_min, (self.angle_max - self.angle_min) / (self.beams - 1), self.beams)
