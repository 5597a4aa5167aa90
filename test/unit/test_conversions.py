"""The message <-> numpy boundary (uav_explorer.ros.conversions), without a master."""
import math

import numpy as np
import pytest
import rospy
from sensor_msgs.msg import PointCloud2, PointField

from uav_explorer.ros import conversions

from uav_explorer.core import geometry
from uav_explorer.msg import RegionGrid


def test_stamps_round_trip_exactly_in_nanoseconds():
    for ns in (0, 25000000, 569975000000, 1200000000001):
        assert conversions.stamp_ns(conversions.to_stamp(ns)) == ns


def test_cloud_round_trip_keeps_points_and_returns():
    rng = np.random.default_rng(0)
    pts = rng.uniform(-10, 10, (1081, 3))
    ret = rng.random(1081) > 0.1
    msg = conversions.cloud(25000000, 'world', pts, ret)
    assert msg.width == 1081 and msg.point_step == 16 and msg.header.frame_id == 'world'
    back, back_ret = conversions.cloud_arrays(msg)
    np.testing.assert_allclose(back, pts, atol=1e-5)   # float32 on the wire
    assert np.array_equal(back_ret, ret)


def test_a_foreign_cloud_layout_is_read_by_its_fields():
    # x y z as float64 with padding, big-endian, no `ret` field: all points are hits
    dt = np.dtype([('pad', '>u4'), ('z', '>f8'), ('x', '>f8'), ('y', '>f8')])
    rows = np.zeros(3, dtype=dt)
    rows['x'], rows['y'], rows['z'] = [1, 2, 3], [4, 5, 6], [7, 8, 9]
    msg = PointCloud2(height=1, width=3, is_bigendian=True, point_step=dt.itemsize, row_step=3 * dt.itemsize,
                      data=rows.tobytes(), fields=[PointField('z', 4, PointField.FLOAT64, 1),
                                                   PointField('x', 12, PointField.FLOAT64, 1),
                                                   PointField('y', 20, PointField.FLOAT64, 1)])
    pts, ret = conversions.cloud_arrays(msg)
    np.testing.assert_array_equal(pts, [[1, 4, 7], [2, 5, 8], [3, 6, 9]])
    assert ret.all()


def test_a_truncated_or_fieldless_cloud_is_refused_with_the_reason():
    msg = conversions.cloud(0, 'world', np.zeros((10, 3)), np.ones(10, bool))
    msg.data = msg.data[:-16]
    with pytest.raises(ValueError, match='promises'):
        conversions.cloud_arrays(msg)
    msg = PointCloud2(height=1, width=0, fields=[PointField('i', 0, PointField.FLOAT32, 1)], point_step=4)
    with pytest.raises(ValueError, match='no x, y, z'):
        conversions.cloud_arrays(msg)


def test_a_cloud_field_of_an_unknown_datatype_is_refused_naming_it():
    msg = conversions.cloud(0, 'world', np.zeros((10, 3)), np.ones(10, bool))
    msg.fields = list(msg.fields)
    msg.fields[1] = PointField('y', 4, 99, 1)
    with pytest.raises(ValueError, match='field y has datatype 99'):
        conversions.cloud_arrays(msg)


def test_a_scan_whose_ranges_do_not_match_its_angles_is_named():
    ranges = np.ones(1081, dtype=np.float32)
    good = conversions.laser_scan(0, 'laser0_frame', ranges, -2.3562, 0.004363, 0.2, 30.0, 0.025)
    assert conversions.scan_problem(good) is None
    short = conversions.laser_scan(0, 'laser0_frame', ranges, -2.3562, 0.004363, 0.2, 30.0, 0.025)
    short.ranges = short.ranges[:1000]
    assert conversions.scan_problem(short).startswith('1000 ranges for 1081 angles')
    for field, value, expect in (('angle_increment', float('nan'), 'malformed angles'),
                                 ('range_max', 0.0, 'range_max'), ('ranges', [], 'empty')):
        bad = conversions.laser_scan(0, 'laser0_frame', ranges, -2.3562, 0.004363, 0.2, 30.0, 0.025)
        setattr(bad, field, value)
        assert expect in conversions.scan_problem(bad)


def test_transform_matrix_round_trip_including_the_roll_pi_mount():
    for rpy in ([math.pi, 0, 0], [0.1, -0.4, 2.0], [0, 0, 0]):
        t = np.eye(4)
        t[:3, :3] = geometry.rpy_to_matrix(rpy)
        t[:3, 3] = [1.0, -2.0, 0.097]
        back = conversions.transform_to_matrix(conversions.transform_stamped(t, 5, 'a', 'b'))
        np.testing.assert_allclose(back, t, atol=1e-12)


def test_odometry_twist_is_in_the_child_frame():
    q = [0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4)]   # yaw +90 degrees
    msg = conversions.odometry(10, [1, 2, 3], q, np.array([0.0, 1.0, 0.0]), np.zeros(3))
    np.testing.assert_allclose([msg.twist.twist.linear.x, msg.twist.twist.linear.y], [1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(conversions.odometry_position(msg), [1, 2, 3])
    assert conversions.odometry_yaw(msg) == pytest.approx(math.pi / 2)


def test_path_round_trip():
    pts = np.array([[0, 0, 2.0], [0.5, 0.5, 2.0], [1.0, 0.5, 2.5]])
    msg = conversions.path(rospy.Time(3).to_nsec(), 'world', pts)
    np.testing.assert_array_equal(conversions.path_points(msg), pts)
    assert conversions.path_points(conversions.path(0, 'world', np.zeros((0, 3)))).shape == (0, 3)


def test_region_grid_arrays():
    data = np.zeros((2, 3, 4), np.uint8)
    data[1, 2, 3] = RegionGrid.FREE | RegionGrid.FRONTIER
    data[0, 1, 0] = RegionGrid.FREE | RegionGrid.INFLATED
    data[0, 0, 1] = RegionGrid.OCCUPIED
    msg = RegionGrid(nx=2, ny=3, nz=4, resolution=0.5, data=data.tobytes())
    msg.origin.x = 1.0
    status, front, inflated, origin, res = conversions.region_grid_arrays(msg)
    assert status[1, 2, 3] == RegionGrid.FREE and front[1, 2, 3] and front.sum() == 1
    assert inflated[0, 1, 0] and inflated.sum() == 1 and status[0, 0, 1] == RegionGrid.OCCUPIED
    np.testing.assert_array_equal(origin, [1, 0, 0])
    assert res == 0.5
    msg.nz = 5
    with pytest.raises(ValueError, match='entries'):
        conversions.region_grid_arrays(msg)


def test_scans_read_as_numpy_hold_what_was_published():
    """laser_to_cloud reads scans as numpy arrays: the ranges it gets are the published float32 ones."""
    import io
    ranges = np.array([0.5, np.inf, 29.9, 1e-3], dtype=np.float32)
    msg = conversions.laser_scan(1500000000, 'laser0_frame', ranges, -2.3562, 0.1, 0.2, 30.0, 0.025)
    buff = io.BytesIO()
    msg.serialize(buff)
    back = conversions.NumpyLaserScan()
    back.deserialize_numpy(buff.getvalue(), np)
    assert back.ranges.dtype == np.float32 and np.array_equal(back.ranges, ranges)
    assert np.array_equal(conversions.scan_ranges(back), ranges.astype(np.float64))
    assert back.header.stamp == msg.header.stamp and back.angle_increment == np.float32(msg.angle_increment)


def test_a_plan_carries_a_goal_yaw_apart_from_keep_the_yaw():
    pts = np.array([[0.0, 0.0, 1.0], [1.0, 2.0, 1.0]])
    held = conversions.path(5, 'world', pts)
    assert conversions.plan_yaw(held) is None
    for yaw in (0.0, 1.2, -2.5, np.pi, -np.pi / 2):
        q = conversions.goal_yaw_quaternion(yaw)
        assert q != conversions.NO_YAW and q[3] <= 0 and np.isclose(np.linalg.norm(q), 1.0)
        got = conversions.plan_yaw(conversions.path(5, 'world', pts, q))
        assert np.isclose(np.cos(got), np.cos(yaw)) and np.isclose(np.sin(got), np.sin(yaw))
    assert conversions.plan_yaw(conversions.path(5, 'world', np.zeros((0, 3)))) is None
