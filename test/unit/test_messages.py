"""What a message does to the numbers (uav_explorer.core.messages), held against ROS's own code: tf2's
BufferCore composes transforms with the very bits our arithmetic gives, a LaserScan and a cloud carry
float32, a plan's yaw survives its quaternion."""
import math

import numpy as np
import pytest
import rospy
import tf2_py
from geometry_msgs.msg import TransformStamped

from uav_explorer.core import geometry, messages
from uav_explorer.ros import conversions


def stamped(t, q, parent, child, stamp):
    m = TransformStamped()
    m.header.frame_id, m.child_frame_id, m.header.stamp = parent, child, stamp
    m.transform.translation.x, m.transform.translation.y, m.transform.translation.z = t
    r = m.transform.rotation
    r.x, r.y, r.z, r.w = q
    return m


def fields(tf):
    t, r = tf.transform.translation, tf.transform.rotation
    return (t.x, t.y, t.z), (r.x, r.y, r.z, r.w)


def random_pose(rng, scale):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return tuple(float(v) for v in rng.normal(size=3) * scale), tuple(float(v) for v in q)


def test_the_lookup_of_a_two_link_chain_is_tf2s_to_the_last_bit():
    rng = np.random.default_rng(7)
    for i in range(300):
        base, mount = random_pose(rng, 5.0), random_pose(rng, 0.2)
        buf = tf2_py.BufferCore()
        stamp = rospy.Time(3 + i, 25_000_000)
        buf.set_transform(stamped(*base, 'world', 'base_link', stamp), 'test')
        buf.set_transform_static(stamped(*mount, 'base_link', 'laser0_frame', rospy.Time(0)), 'test')
        assert fields(buf.lookup_transform_core('world', 'laser0_frame', stamp)) == messages.lookup([mount, base])
        assert fields(buf.lookup_transform_core('world', 'base_link', stamp)) == messages.lookup([base])
        assert fields(buf.lookup_transform_core('base_link', 'laser0_frame', rospy.Time(0))) == messages.lookup([mount])


def test_the_sims_mount_and_pose_go_through_transform_messages_unchanged():
    mount = np.eye(4)
    mount[:3, :3] = geometry.rpy_to_matrix((math.pi, 0.0, 0.0))
    mount[:3, 3] = (0.0, 0.0, -0.097)
    msg = conversions.transform_stamped(mount, 0, 'base_link', 'laser0_frame')
    assert fields(msg) == messages.transform_fields(mount)


def test_a_scans_limits_and_ranges_are_float32_as_a_subscriber_reads_them():
    limits = messages.scan_limits(-2.3562, 4.7124 / 1080, 1081, 0.2, 30.0)
    msg = conversions.laser_scan(0, 'laser0_frame', np.full(1081, 1.0, np.float32), -2.3562, 4.7124 / 1080, 0.2,
                                 30.0, 0.025)
    wire = conversions.NumpyLaserScan()
    wire.deserialize(_serialised(msg))
    assert (wire.angle_min, wire.angle_max, wire.angle_increment, wire.range_min, wire.range_max) == limits
    assert limits[0] != -2.3562 and limits[0] == pytest.approx(-2.3562, abs=1e-7)
    ranges = np.array([1.0000001, np.inf, 0.123456789], dtype=np.float64)
    assert messages.f32_array(ranges).tolist() == np.float32(ranges).astype(float).tolist()


def test_a_plans_goal_yaw_and_an_odometry_velocity_come_back_as_a_subscriber_sees_them():
    for yaw in (0.0, 1.0, -2.5, math.pi):
        q = messages.goal_yaw_quaternion(yaw)
        assert q != messages.NO_YAW and messages.plan_yaw(q) == pytest.approx(math.remainder(yaw, 2 * math.pi))
        path = conversions.path(0, 'world', np.zeros((2, 3)), q)
        assert conversions.plan_yaw(path) == messages.plan_yaw(q)
    assert messages.plan_yaw(messages.NO_YAW) is None
    q = (0.1, -0.2, 0.3, 0.927)
    v = np.array([1.0, 2.0, -0.5])
    odo = conversions.odometry(0, np.zeros(3), q, v, np.zeros(3))
    assert conversions.odometry_world_velocity(odo).tolist() == messages.world_velocity(q, messages.body_twist(q, v)).tolist()


def _serialised(msg):
    import io
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.getvalue()
