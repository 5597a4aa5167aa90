"""The door of a node: which incoming messages it lets in. ROS-free (uav_explorer.ros.door adapts it).

ROS 1 has no authentication: anyone who reaches the master can publish on a trial's topics. A message
that should not get in is dropped before the node looks at it, and counted by reason:

- ``sender``: in a sealed trial (experiment.launch), a message from a node other than the one that
  publishes that topic in the trial (ROS gives each connection the publisher's ``callerid``); and,
  always, a lock-step acknowledgement signed with a name that is not its sender's;
- ``not_finite``: NaN or inf where the message type needs a finite number (a pose, a twist, a
  transform, a scan's angles and limits, a grid's origin). Not a LaserScan's ranges nor a cloud's
  points: there NaN and inf are the ROS convention for "no return" / "no point" (REP 117, organised
  clouds), which the cores skip and count;
- ``zero_stamp``: a stamp of 0 on a topic that already had a message (the sim's first state and
  transform are legitimately at t = 0);
- ``future``: a stamp more than FUTURE_NS ahead of the sim clock (a wall-clock stamp, say);
- ``old``: a stamp older than the newest this node has let in on that topic (the same stamp again is
  allowed: several collisions can share one).

Because lock-step fixes the order of everything that is let in, a trial into which such messages are
injected ends as the same trial undisturbed.
"""
import math

import numpy as np

SENDER, NOT_FINITE, ZERO_STAMP, FUTURE, OLD = 'sender', 'not_finite', 'zero_stamp', 'future', 'old'
REASONS = (SENDER, NOT_FINITE, ZERO_STAMP, FUTURE, OLD)

#: [ns] how far ahead of the receiver's sim clock a stamp may be. The sim publishes its clock at every
#: scan instant and a state between two of them, so a message of the trial is at most one scan period
#: ahead of the clock the sim has published; the receiver's own copy of that clock may still be on its
#: way (the ROS adapter waits a little for it before it calls a stamp "future").
FUTURE_NS = 1000000000

EXPLAIN = {SENDER: 'not from the node that publishes it in this trial', NOT_FINITE: 'NaN or inf in it',
           ZERO_STAMP: 'stamp 0 after the start', FUTURE: 'stamp in the future of the sim clock',
           OLD: 'stamp older than the newest let in'}


def all_finite(values):
    """True when every number of `values` (floats, ints or numpy arrays, any nesting of tuples) is finite."""
    for v in values:
        if isinstance(v, np.ndarray):
            if v.size and not np.isfinite(v).all():
                return False
        elif isinstance(v, (tuple, list)):
            if not all_finite(v):
                return False
        elif not math.isfinite(v):
            return False
    return True


class Gate:
    """One node's door.

    Args:
        sealed (bool): only a topic's own publisher gets in (a trial of experiment.launch); False in the
            modular launches, where a user's own nodes, rosbag or a teleop may publish.
    """

    def __init__(self, sealed):
        self.sealed = bool(sealed)
        #: key (a topic) -> newest stamp [ns] let in
        self.newest = {}
        #: reason -> messages dropped
        self.dropped = {}

    def check(self, key, sender, expected, stamp_ns=None, finite=(), clock_ns=None):
        """Why a message must be dropped (one of REASONS), or None to let it in (and then it counts as
        the newest on `key`). The reason is not counted here: see drop().

        Args:
            key (str): what its stamps are ordered on (its topic).
            sender (str): its publisher's resolved node name (callerid).
            expected (str or None): the resolved name of the node that publishes it in the trial; None:
                anyone may.
            stamp_ns (int or None): its stamp; None for a message without one (a Twist).
            finite: numbers that must be finite (see all_finite).
            clock_ns (int or None): the receiver's sim clock [ns] (None: no future check).
        """
        if self.sealed and expected is not None and sender != expected:
            return SENDER
        if not all_finite(finite):
            return NOT_FINITE
        if stamp_ns is not None:
            newest = self.newest.get(key)
            if stamp_ns == 0 and newest is not None:
                return ZERO_STAMP
            if clock_ns is not None and stamp_ns > clock_ns + FUTURE_NS:
                return FUTURE
            if newest is not None and stamp_ns < newest:
                return OLD
            self.newest[key] = stamp_ns
        return None

    def drop(self, reason):
        """Counts a dropped message; returns the count of that reason so far."""
        self.dropped[reason] = self.dropped.get(reason, 0) + 1
        return self.dropped[reason]

    @staticmethod
    def ack_problem(sender, node, sealed_ns=None):
        """Why a lock-step acknowledgement must be dropped (SENDER) or None: it must be signed with its
        sender's own name — ``node`` the base name of ``sender`` — and, in a sealed trial, come from the
        trial's namespace ``sealed_ns`` (ending in '/')."""
        if sender.rsplit('/', 1)[-1] != node:
            return SENDER
        if sealed_ns is not None and sender != sealed_ns + node:
            return SENDER
        return None


def merge(counts):
    """{node: {reason: n}} without the nodes that dropped nothing (the summary's ``inputs_dropped``)."""
    out = {}
    for node in sorted(counts):
        c = {r: int(counts[node][r]) for r in REASONS if counts[node].get(r)}
        if c:
            out[node] = c
    return out
