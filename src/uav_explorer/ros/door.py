"""A node's door for messages (uav_explorer.core.inputs.Gate on rospy): the checks, the throttled
warning naming topic, sender and reason, and the counts on the parameter server, where
experiment_monitor reads them for summary.json (``inputs_dropped``)."""
import threading
import time

import rospy
import tf2_ros

from uav_explorer.core import inputs
from uav_explorer.ros import conversions

#: [s] of wall time a message ahead of this node's sim clock waits for that clock (still on its way)
#: before it is called "future"
FUTURE_WAIT = 2.0
#: [s] between two warnings of one topic and reason; between two writes of the counts
WARN_EVERY = 5.0
WRITE_EVERY = 0.5
#: the private parameter the counts are written to
PARAM = 'inputs_dropped'


def sealed():
    """The ``sealed`` parameter found up the node's namespace (experiment.launch sets it; False without)."""
    where = rospy.search_param('sealed')
    return bool(rospy.get_param(where, False)) if where else False


def sender_of(msg):
    """The callerid of the connection a message came on ('' if rospy did not give one)."""
    return getattr(msg, '_connection_header', {}).get('callerid', '')


class Door:
    """The door of this node (one per node; thread-safe)."""

    def __init__(self):
        self.node = rospy.get_name().rsplit('/', 1)[-1]
        self.ns = rospy.get_namespace()  # '/' or '/NAME/'
        self.gate = inputs.Gate(sealed())
        self.lock = threading.Lock()
        self.warned = {}
        self.dirty = False
        self.last_write = 0.0
        self.clock_seen = 0

    def expected(self, node):
        """The resolved name of a node of this trial (None stays None: anyone)."""
        return None if node is None else self.ns + node

    def admit(self, msg, topic, sender, stamp=None, finite=(), clocked=True):
        """True to let `msg` in; False (counted, warned) to drop it.

        Args:
            topic (str): the key its stamps are ordered on (its topic, or a tf child frame).
            sender (str or None): the node of this trial that publishes it (None: anyone).
            stamp (rospy.Time or None): its stamp; None for a message without one.
            finite: numbers that must be finite (uav_explorer.core.inputs.all_finite).
            clocked (bool): check the stamp against this node's sim clock.
        """
        who = sender_of(msg)
        ns = None if stamp is None else conversions.stamp_ns(stamp)
        deadline = None
        while True:
            with self.lock:
                clock = conversions.stamp_ns(rospy.get_rostime()) if clocked and ns is not None else None
                if clock is not None:
                    if clock < self.clock_seen:  # time went back (a bag played again): as tf2 does
                        self.gate.newest.clear()
                    self.clock_seen = clock
                reason = self.gate.check(topic, who, self.expected(sender), ns, finite, clock)
            if reason != inputs.FUTURE or rospy.is_shutdown():
                break
            # this node's copy of the clock may lag the sim's: wait for it before calling it the future
            deadline = deadline or time.monotonic() + FUTURE_WAIT
            if time.monotonic() > deadline:
                break
            time.sleep(0.005)
        if reason is None:
            return True
        self.drop(reason, topic, who, ns)
        return False

    def admit_ack(self, msg, now_ns):
        """True to let a lock-step acknowledgement in: signed with its sender's name (in a sealed trial,
        from the trial's namespace), and none of its stamps after the sim's time `now_ns` (the node
        could not have handled an input not yet published)."""
        who = sender_of(msg)
        reason = inputs.Gate.ack_problem(who, msg.node, self.ns if self.gate.sealed else None)
        if reason is None and max(conversions.stamp_ns(msg.stamp), conversions.stamp_ns(msg.produced),
                                  conversions.stamp_ns(msg.consumed)) > now_ns:
            reason = inputs.FUTURE
        if reason is None:
            return True
        self.drop(reason, 'processed', who, conversions.stamp_ns(msg.stamp))
        return False

    def drop(self, reason, topic, who, ns):
        with self.lock:
            n = self.gate.drop(reason)
            key = (topic, reason)
            warn = time.monotonic() - self.warned.get(key, -WARN_EVERY) >= WARN_EVERY
            if warn:
                self.warned[key] = time.monotonic()
        if warn:
            rospy.logwarn('%s: dropped a message on %s from %s%s: %s (%d dropped for this reason so far)',
                          self.node, topic, who or 'an unknown sender',
                          '' if ns is None else ' stamped %.3f s' % (ns * 1e-9), inputs.EXPLAIN[reason], n)
        self.write_soon()

    def write_soon(self):
        """The counts onto ~inputs_dropped, at most every WRITE_EVERY seconds (a flood of bad messages
        must not become a flood of parameter-server calls)."""
        with self.lock:
            if self.dirty:
                return
            self.dirty = True
            wait = max(0.0, self.last_write + WRITE_EVERY - time.monotonic())
        timer = threading.Timer(wait, self.write)
        timer.daemon = True
        timer.start()

    def write(self):
        with self.lock:
            counts = dict(self.gate.dropped)
            self.dirty = False
            self.last_write = time.monotonic()
        try:
            rospy.set_param('~' + PARAM, counts)
        except Exception:  # the master gone at shutdown: the counts are also in the log
            pass

    def transforms(self, msg, static=False):
        """The transforms of a TFMessage that may go into tf2's buffer: the whole message is dropped
        when one of them must be (a static transform has no stamp order: it is valid for all time)."""
        for t in msg.transforms:
            tr, q = t.transform.translation, t.transform.rotation
            numbers = (tr.x, tr.y, tr.z, q.x, q.y, q.z, q.w)
            if static:
                ok = self.admit(msg, '/tf_static', 'sim', None, numbers)
            else:
                ok = self.admit(msg, '/tf ' + t.child_frame_id, 'sim', t.header.stamp, numbers)
            if not ok:
                return False
        return True


class GuardedListener(tf2_ros.TransformListener):
    """tf2_ros.TransformListener whose /tf and /tf_static pass the node's door first."""

    def __init__(self, buffer, door):
        self.door = door
        super().__init__(buffer)

    def callback(self, data):
        if self.door.transforms(data):
            super().callback(data)

    def static_callback(self, data):
        if self.door.transforms(data, static=True):
            super().static_callback(data)


def collected(ns, own=None):
    """{node: {reason: n}} of every node of the trial under namespace `ns` that dropped messages, read
    from their ~inputs_dropped parameters, and `own` (this node's counts, as {node: counts})."""
    counts = dict(own or {})
    tail = '/' + PARAM + '/'
    for name in rospy.get_param_names():
        if name.startswith(ns) and tail in name:
            node_path, reason = name.rsplit(tail, 1)
            node = node_path[len(ns):]
            if '/' in node or reason not in inputs.REASONS:
                continue
            try:
                counts.setdefault(node, {})[reason] = int(rospy.get_param(name))
            except (KeyError, ValueError, TypeError):
                continue
    return inputs.merge(counts)


def scan_numbers(msg):
    """The numbers of a LaserScan that must be finite (not its ranges: REP 117's NaN and inf)."""
    return (msg.angle_min, msg.angle_max, msg.angle_increment, msg.time_increment, msg.scan_time, msg.range_min,
            msg.range_max)


def odometry_numbers(msg):
    """The numbers of a nav_msgs/Odometry that must be finite: its pose and twist."""
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    v, w = msg.twist.twist.linear, msg.twist.twist.angular
    return (p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z)


def grid_numbers(msg):
    """The numbers of a uav_explorer/RegionGrid that must be finite: its origin and resolution."""
    o = msg.origin
    return (o.x, o.y, o.z, msg.resolution)


def path_numbers(msg):
    """The numbers of a nav_msgs/Path that must be finite: every pose."""
    out = []
    for ps in msg.poses:
        p, q = ps.pose.position, ps.pose.orientation
        out.extend((p.x, p.y, p.z, q.x, q.y, q.z, q.w))
    return out
