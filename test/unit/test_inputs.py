"""The door of a node (uav_explorer.core.inputs): what it lets in and why it drops the rest."""
import numpy as np

from uav_explorer.core import inputs
from uav_explorer.core.inputs import FUTURE, NOT_FINITE, OLD, SENDER, ZERO_STAMP, Gate

S = 1000000000


def test_a_sealed_door_lets_in_only_the_topics_own_publisher():
    g = Gate(sealed=True)
    assert g.check('ground_truth/state', '/rostopic_123', '/sim', 5 * S) == SENDER
    assert g.check('ground_truth/state', '/sim', '/sim', 5 * S) is None
    # a sender check does not move the topic's newest stamp: the stranger's stamp counted for nothing
    assert g.check('ground_truth/state', '/sim', '/sim', 5 * S) is None
    assert g.check('cmd_vel', '/teleop', '/controller') == SENDER


def test_an_open_door_lets_anyone_in_but_checks_the_numbers_and_stamps():
    g = Gate(sealed=False)
    assert g.check('scan', '/play_1', '/sim', 1 * S, (0.0, 1.0)) is None
    assert g.check('scan', '/play_1', '/sim', 2 * S, (float('nan'),)) == NOT_FINITE
    assert g.check('cmd_vel', '/teleop', '/controller', None, (float('inf'), 0.0)) == NOT_FINITE


def test_numbers_in_arrays_and_tuples_are_checked_too():
    assert inputs.all_finite((1.0, np.zeros(3), (2, 3.5)))
    assert not inputs.all_finite((1.0, np.array([0.0, np.inf])))
    assert not inputs.all_finite(((1.0, float('-inf')),))
    assert inputs.all_finite((np.zeros(0),))


def test_stamp_zero_is_the_start_only():
    g = Gate(sealed=False)
    assert g.check('ground_truth/state', '/sim', None, 0, clock_ns=0) is None  # the sim's first state
    assert g.check('ground_truth/state', '/sim', None, 10000000, clock_ns=0) is None
    assert g.check('ground_truth/state', '/x', None, 0, clock_ns=S) == ZERO_STAMP
    # another topic has its own start
    assert g.check('/tf base_link', '/sim', None, 0, clock_ns=S) is None


def test_a_stamp_beyond_the_clock_is_the_future_but_a_state_between_clock_ticks_is_not():
    g = Gate(sealed=False)
    assert g.check('s', '/sim', None, 25000000, clock_ns=0) is None  # ahead of the clock by a scan period
    assert g.check('s', '/sim', None, 1735000000 * S, clock_ns=30 * S) == FUTURE  # a wall-clock stamp
    assert g.check('s', '/sim', None, 30 * S + inputs.FUTURE_NS + 1, clock_ns=30 * S) == FUTURE
    # the future message did not become the newest: the next real one gets in
    assert g.check('s', '/sim', None, 30 * S, clock_ns=30 * S) is None


def test_an_old_stamp_is_dropped_and_the_same_stamp_again_is_not():
    g = Gate(sealed=False)
    assert g.check('collisions', '/sim', None, 3 * S) is None
    assert g.check('collisions', '/sim', None, 3 * S) is None  # two contacts in one physics step
    assert g.check('collisions', '/sim', None, 1 * S) == OLD
    assert g.check('collisions', '/sim', None, 4 * S) is None


def test_drops_are_counted_by_reason_and_merged_per_node():
    g = Gate(sealed=True)
    for reason in (SENDER, SENDER, OLD):
        g.drop(reason)
    assert g.dropped == {SENDER: 2, OLD: 1}
    merged = inputs.merge({'sim': {}, 'controller': g.dropped, 'monitor': {OLD: 0}})
    assert merged == {'controller': {'sender': 2, 'old': 1}}
    assert inputs.merge({}) == {}


def test_an_ack_must_be_signed_with_its_senders_own_name():
    assert Gate.ack_problem('/controller', 'controller') is None
    assert Gate.ack_problem('/rostopic_9', 'controller') == SENDER
    assert Gate.ack_problem('/uav1/controller', 'controller', sealed_ns='/uav1/') is None
    # a node of another trial (another namespace) cannot acknowledge for this one when sealed
    assert Gate.ack_problem('/uav2/controller', 'controller', sealed_ns='/uav1/') == SENDER
    assert Gate.ack_problem('/uav2/controller', 'controller') is None
