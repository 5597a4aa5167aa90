"""Polar → Cartesian and the laser mount, against hand values and plain 4x4 maths."""
import math

import numpy as np

from uav_explorer.core import geometry, lidar
from uav_explorer.sim.simulator import LASER_MOUNT_RPY, LASER_MOUNT_XYZ


def test_polar_to_cartesian_hand_values():
    # angle_min -pi/2, increment pi/2: beams at -90, 0, +90 degrees (LaserScan convention, CCW from x)
    pts = lidar.polar_to_cartesian([1.0, 2.0, 3.0], -math.pi / 2, math.pi / 2)
    np.testing.assert_allclose(pts, [[0, -1, 0], [2, 0, 0], [0, 3, 0]], atol=1e-12)


def test_every_beam_uses_its_own_range_and_angle():
    # the seed code read ranges[0] for every beam and used 180 for pi
    n = 1081
    inc = 2 * 2.3562 / (n - 1)
    r = np.linspace(1, 5, n)
    pts = lidar.polar_to_cartesian(r, -2.3562, inc)
    np.testing.assert_allclose(np.linalg.norm(pts, axis=1), r)
    np.testing.assert_allclose(np.arctan2(pts[:, 1], pts[:, 0]), -2.3562 + inc * np.arange(n), atol=1e-9)


def test_classify_follows_rep117():
    hit, no_ret, bad = lidar.classify([np.nan, -1.0, 0.1, 0.2, 5.0, 30.0, 31.0, np.inf, -np.inf], 0.2, 30.0)
    assert hit.tolist() == [False, False, False, True, True, True, False, False, False]
    assert no_ret.tolist() == [False, False, False, False, False, False, True, True, False]
    assert bad.tolist() == [True, True, True, False, False, False, False, False, True]


def test_roll_pi_mount_against_numpy_4x4():
    mount = np.eye(4)
    mount[:3, :3] = geometry.rpy_to_matrix(LASER_MOUNT_RPY)
    mount[:3, 3] = LASER_MOUNT_XYZ
    # upside down: laser y and z point opposite to base_link's
    np.testing.assert_allclose(mount[:3, :3], np.diag([1, -1, -1]), atol=1e-12)
    base = geometry.transform([2, 3, 1.5], [0, 0, math.sin(0.3), math.cos(0.3)])  # yaw 0.6 rad
    world_laser = base @ mount
    local = lidar.polar_to_cartesian([1.0], math.pi / 2, 0.0)  # a beam along laser +y
    hom = np.array([*local[0], 1.0])
    expected = (base @ mount @ hom)[:3]
    np.testing.assert_allclose(geometry.apply(world_laser, local)[0], expected)
    # laser +y is base -y: the beam points to yaw 0.6 - 90 degrees, 0.097 m below the base
    yaw = 0.6 - math.pi / 2
    np.testing.assert_allclose(expected, [2 + math.cos(yaw), 3 + math.sin(yaw), 1.5 - 0.097], atol=1e-12)


def test_quaternion_matrix_round_trip():
    rng = np.random.default_rng(1)
    for _ in range(50):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        q = q if q[3] >= 0 else -q
        np.testing.assert_allclose(geometry.matrix_to_quaternion(geometry.quaternion_to_matrix(q)), q, atol=1e-9)
    r = geometry.rpy_to_matrix([0.1, -0.2, 0.3])
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)


def test_split_cloud_keeps_hits_moves_no_returns_to_reach_and_drops_nonfinite():
    origin = np.array([1.0, 1.0, 1.0])
    pts = np.array([[2.0, 1.0, 1.0], [1.0, 31.0, 1.0], [np.nan, 0.0, 0.0], [1.0, 1.0, 4.0]])
    ret = np.array([True, False, False, True])
    hits, ends, bad = lidar.split_cloud(pts, ret, origin, 10.0)
    np.testing.assert_array_equal(hits, [[2, 1, 1], [1, 1, 4]])
    np.testing.assert_allclose(ends, [[1, 11, 1]])
    assert bad == 1
