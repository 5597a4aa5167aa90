"""The node plumbing: service calls and tf2 look-ups with a wall-time limit rospy does not have, and
failures passed on."""
import threading

import pytest
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

from uav_explorer.ros import common


class Proxy:
    resolved_name = '/plan_path'

    def __init__(self, answer=None, error=None, hang=None):
        self.answer, self.error, self.hang = answer, error, hang

    def __call__(self, **kwargs):
        if self.hang is not None:
            self.hang.wait()
        if self.error is not None:
            raise self.error
        return dict(self.answer, **kwargs)


def test_an_answer_comes_back():
    assert common.call_service(Proxy({'success': True}), 5.0, goal=3) == {'success': True, 'goal': 3}


def test_a_server_that_hangs_is_a_timeout_naming_the_service():
    release = threading.Event()
    try:
        with pytest.raises(rospy.ROSException, match='/plan_path: no answer within 0.2 s'):
            common.call_service(Proxy({}, hang=release), 0.2)
    finally:
        release.set()


def test_a_failed_call_is_raised_to_the_caller():
    with pytest.raises(rospy.ServiceException, match='connection lost'):
        common.call_service(Proxy(error=rospy.ServiceException('connection lost')), 5.0)


def transform(stamp, x):
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = rospy.Time(stamp), 'world', 'base_link'
    t.transform.translation.x, t.transform.rotation.w = x, 1.0
    return t


@pytest.fixture
def buffer():
    return tf2_ros.Buffer(debug=False)  # debug=False: no master needed


def test_a_transform_that_arrives_during_the_wait_is_returned(buffer):
    """A scan often comes a moment before the transform of its stamp (two connections, two
    threads): the look-up waits for it, on wall time, rather than skip the scan."""
    buffer.set_transform(transform(1.0, 0.0), '/sim')
    later = threading.Timer(0.05, buffer.set_transform, [transform(2.0, 4.0), '/sim'])
    later.start()
    try:
        tf = common.lookup_transform(buffer, 'world', 'base_link', rospy.Time(2.0), 5.0)
    finally:
        later.cancel()
    assert tf.transform.translation.x == 4.0 and tf.header.stamp == rospy.Time(2.0)


def test_a_transform_already_in_is_interpolated_at_once(buffer):
    buffer.set_transform(transform(1.0, 0.0), '/sim')
    buffer.set_transform(transform(2.0, 2.0), '/sim')
    tf = common.lookup_transform(buffer, 'world', 'base_link', rospy.Time(1.5), 0.0)
    assert tf.transform.translation.x == 1.0


def test_a_transform_that_never_comes_is_an_error_after_the_timeout(buffer):
    buffer.set_transform(transform(1.0, 0.0), '/sim')
    with pytest.raises(tf2_ros.ExtrapolationException):
        common.lookup_transform(buffer, 'world', 'base_link', rospy.Time(2.0), 0.2)
    with pytest.raises(tf2_ros.LookupException):
        common.lookup_transform(buffer, 'world', 'camera', rospy.Time(1.0), 0.2)
