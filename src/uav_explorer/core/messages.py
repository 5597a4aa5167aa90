"""What a ROS message does to the numbers it carries, without ROS: the float32 fields, the frames a
twist is expressed in, the yaw a plan carries, and tf2's arithmetic when it composes transforms.

ROS-free (numpy only). The adapters (uav_explorer.ros.conversions) and the in-process engine
(uav_explorer.engine) both go through these functions, so the cores see the very bits in either: a
LaserScan's ranges and limits are float32, a PointCloud2 of ours holds float32 x, y, z, an Odometry's
twist is in the body frame, a plan's goal yaw travels as a quaternion, and tf2 composes a chain of
transforms with its own quaternion products (LinearMath's operation order, in double precision).
"""
import math

import numpy as np

from uav_explorer.core import geometry

#: the orientation of a plan's poses when its goal has no yaw (keep the yaw): exactly the identity
NO_YAW = (0.0, 0.0, 0.0, 1.0)


def f32(x):
    """A float field of type float32 (LaserScan's angles and ranges): the value as a subscriber reads it."""
    return float(np.float32(x))


def f32_array(values):
    """A float32[] field (LaserScan's ranges) or float32 point fields, widened back to float64."""
    return np.asarray(values, dtype=np.float32).astype(np.float64)


def scan_limits(angle_min, angle_increment, n, range_min, range_max):
    """The LaserScan limits a subscriber reads for a sweep of n beams: (angle_min, angle_max,
    angle_increment, range_min, range_max), each float32 (angle_max as the publisher computes it)."""
    return (f32(angle_min), f32(angle_min + angle_increment * (n - 1)), f32(angle_increment), f32(range_min),
            f32(range_max))


def body_twist(quaternion, linear):
    """An Odometry's twist.linear: a world-frame velocity expressed in the body frame (child_frame_id)."""
    return geometry.quaternion_to_matrix(quaternion).T @ np.asarray(linear)


def world_velocity(quaternion, body_linear):
    """The world-frame velocity a subscriber makes of an Odometry's pose and body-frame twist."""
    return geometry.quaternion_to_matrix(quaternion) @ np.asarray(body_linear, dtype=np.float64)


def goal_yaw_quaternion(yaw):
    """The orientation that carries a goal's yaw in a plan: the yaw's quaternion with w <= 0.

    q and -q are the same rotation, so every tool reads the right yaw; the sign keeps a goal of yaw 0
    (0, 0, 0, -1) apart from NO_YAW, the exact identity, which means "keep the yaw".
    """
    z, w = math.sin(0.5 * yaw), math.cos(0.5 * yaw)
    return (0.0, 0.0, -z, -w) if w > 0 else (0.0, 0.0, z, w)


def plan_yaw(quaternion):
    """The goal yaw [rad] a plan's last orientation carries, or None for NO_YAW (keep the yaw)."""
    if tuple(quaternion) == NO_YAW:
        return None
    return float(geometry.yaw_of(quaternion))


def transform_fields(matrix):
    """The (translation, rotation) of a geometry_msgs/Transform made of a (4, 4) array: the rotation
    goes through a quaternion with w >= 0."""
    return tuple(float(v) for v in matrix[:3, 3]), tuple(float(v) for v in geometry.matrix_to_quaternion(matrix[:3, :3]))


# -- tf2's arithmetic (tf2/LinearMath: Quaternion, quatRotate, TransformAccum), in double precision ----

def _qmul(a, b):
    """tf2::Quaternion a * b (operator*=, its order of operations)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by + ay * bw + az * bx - ax * bz,
            aw * bz + az * bw + ax * by - ay * bx,
            aw * bw - ax * bx - ay * by - az * bz)


def _qmul_vec(q, v):
    """tf2's operator*(Quaternion, Vector3): the quaternion times the pure quaternion (v, 0)."""
    x, y, z, w = q
    vx, vy, vz = v
    return (w * vx + y * vz - z * vy,
            w * vy + z * vx - x * vz,
            w * vz + x * vy - y * vx,
            -x * vx - y * vy - z * vz)


def quat_rotate(q, v):
    """tf2::quatRotate(q, v): (q * v) * q.inverse(), the vector part."""
    r = _qmul(_qmul_vec(q, v), (-q[0], -q[1], -q[2], q[3]))
    return r[0], r[1], r[2]


def lookup(chain):
    """tf2's lookupTransform(root, source) at a stamp where every transform of the chain is stored
    exactly (no interpolation): the chain from the source frame up to the root, each link the
    (translation, rotation) of parent <- child. Returns (translation, rotation) of root <- source."""
    vec, quat = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)
    for t, q in chain:
        r = quat_rotate(q, vec)
        vec = (r[0] + t[0], r[1] + t[1], r[2] + t[2])
        quat = _qmul(q, quat)
    return vec, quat
