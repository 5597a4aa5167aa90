"""The node plumbing's service calls: a wall-time limit rospy does not have, and failures passed on."""
import threading

import pytest
import rospy

from uav_explorer.nodes import common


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
