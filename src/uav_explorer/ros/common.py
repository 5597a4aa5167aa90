"""Plumbing the node wrappers share: lock-step acknowledgements, the world parameter, exits, logs."""
import logging
import sys
import threading
import time

import rospy

from uav_explorer.ros import conversions

from uav_explorer.components import config
from uav_explorer.core import params, resources, world as world_mod
from uav_explorer.msg import Processed


class Acknowledger:
    """Publishes this node's lock-step acknowledgements on `processed` (see uav_explorer.sim.lockstep).

    Until the sim's clock starts, it re-announces "ready" (stamp 0) every 0.2 s of wall time once
    every subscriber in `inputs` is connected, because the sim may subscribe after the first one.

    Args:
        inputs (list of rospy.Subscriber): what must be connected before this node is ready.
        upstream (str): the lock-stepped node whose output this node consumes ('' if none).
        clocked (bool): its inputs come every scan or state (see uav_explorer.sim.lockstep).
        enabled (bool): False (the ~lockstep param) publishes nothing — the node then runs free.
        period_ns (int): the node acknowledges only inputs stamped at multiples of this [ns] (0: every
            input); the sim then waits for the last such stamp before each sync point.
    """

    def __init__(self, inputs, upstream='', clocked=True, enabled=True, period_ns=0):
        self.name = rospy.get_name().rsplit('/', 1)[-1]
        self.inputs, self.upstream, self.enabled = inputs, upstream, enabled
        self.pub = rospy.Publisher('processed', Processed, queue_size=None, tcp_nodelay=True)
        self.msg = Processed(node=self.name, upstream=upstream, clocked=clocked,
                             period=rospy.Duration(int(period_ns) // 1000000000, int(period_ns) % 1000000000))
        self._started = False
        self._lock = threading.Lock()
        if enabled:
            threading.Thread(target=self._announce, daemon=True).start()

    def _announce(self):
        while not rospy.is_shutdown() and not self._started:
            if all(s.get_num_connections() > 0 for s in self.inputs):
                with self._lock:
                    if not self._started:
                        self.pub.publish(self.msg)
            if rospy.get_time() > 0:
                self._started = True
            time.sleep(0.2)

    def ack(self, stamp_ns=None, produced_ns=None, consumed_ns=None, commands=None):
        """Acknowledges; fields left None keep their previous value."""
        if not self.enabled:
            return
        with self._lock:
            self._started = True
            m = self.msg
            if stamp_ns is not None:
                m.stamp = conversions.to_stamp(stamp_ns)
            if produced_ns is not None:
                m.produced = conversions.to_stamp(produced_ns)
            if consumed_ns is not None:
                m.consumed = conversions.to_stamp(consumed_ns)
            if commands is not None:
                m.commands = commands
            self.pub.publish(m)


class RosoutHandler(logging.Handler):
    """Hands the package's log records (``logging.getLogger('uav_explorer...')`` in the ROS-free
    modules) to rospy, so they reach the screen and /rosout: Debian's python_logging.conf sends
    plain ``logging`` to the log file only (smach injects rospy's loggers for the same reason)."""

    def emit(self, record):
        try:
            text = '%s: %s' % (record.name.rsplit('.', 1)[-1], record.getMessage())
        except Exception:  # a bad format string must not take the node down
            self.handleError(record)
            return
        if record.levelno >= logging.ERROR:
            rospy.logerr(text)
        elif record.levelno >= logging.WARNING:
            rospy.logwarn(text)
        elif record.levelno >= logging.INFO:
            rospy.loginfo(text)
        else:
            rospy.logdebug(text)


def init_node(name):
    """rospy.init_node, then the package's logger routed to rospy (INFO and up, see RosoutHandler).

    A node of the same name already alive on the master is not shut down (as ROS would do on a second
    registration): this one refuses to start, exit code 2, and says how to run two trials."""
    refuse_a_namesake(name)
    rospy.init_node(name)
    route_package_logging()


def refuse_a_namesake(name):
    """Exits (code 2) when a live node of this node's resolved name is on the master: a second trial
    started on the master of a running one would take the first one's nodes down."""
    import socket
    import xmlrpc.client
    import rosgraph
    import rosgraph.names
    mappings = rosgraph.names.load_mappings(sys.argv)
    full = rosgraph.names.ns_join(rosgraph.names.get_ros_namespace(argv=sys.argv), mappings.get('__name', name))
    master = rosgraph.Master('/uav_explorer_startup')
    try:
        uri = master.lookupNode(full)
    except (rosgraph.MasterError, socket.error, OSError):
        return  # no such node, or no master yet (rospy waits for it)
    try:
        xmlrpc.client.ServerProxy(uri).getPid('/uav_explorer_startup')
    except (socket.error, OSError, xmlrpc.client.Error):
        return  # a registration left by a node that was killed: taking its name is fine
    sys.stderr.write(
        '[FATAL] %s: a node %s is already running on the master %s (another trial?); starting would shut it '
        'down. Run a second trial on a master of its own (rosrun uav_explorer trial ..., which starts one; '
        'or roslaunch -p PORT ...) or under a namespace (ns:=NAME).\n' % (name, full, rosgraph.get_master_uri()))
    sys.exit(2)


def route_package_logging(level=logging.INFO):
    """Sends the ``uav_explorer`` logger's records to rospy instead of the root logger (once)."""
    log = logging.getLogger('uav_explorer')
    if not any(isinstance(h, RosoutHandler) for h in log.handlers):
        log.addHandler(RosoutHandler())
    log.setLevel(level)
    log.propagate = False  # rospy writes the log file itself: no second copy through the root logger
    return log


def tf_prefix():
    """The ``tf_prefix`` parameter found up the node's namespace ('' without one): ROS 1's way of keeping
    two robots' frames apart (experiment.launch ns:=NAME sets it to NAME)."""
    where = rospy.search_param('tf_prefix')
    return str(rospy.get_param(where, '')).strip('/') if where else ''


def robot_frame(name):
    """A frame of the quadrotor (base_link, laser0_frame) under the tf_prefix; the world frame is shared
    and never goes through this."""
    prefix = tf_prefix()
    return '%s/%s' % (prefix, name) if prefix and not name.startswith(prefix + '/') else name


def tf_inputs(listener):
    """The subscriptions of a tf2_ros.TransformListener, for Acknowledger's inputs: a node whose
    listener connected late would miss the first transforms, wait for them, skip and diverge."""
    return [listener.tf_sub, listener.tf_static_sub]


def load_world_or_exit(name):
    """The World of a name or path (a node's ~world); on a bad file, one clear fatal message and exit code 2."""
    try:
        return world_mod.load_world(name)
    except world_mod.WorldError as e:
        fatal('~world: %s' % e)


def read_params(spec):
    """Every parameter of `spec` (uav_explorer.core.params), from the parameter server or else from
    its defaults (uav_explorer.components.config: config/<node>.yaml, and its cluttered-world overlay
    when the node has ``~brake`` and the trial is cluttered), checked; a bad one is one fatal line
    naming it, and exit code 2.

    Private parameters that no entry of `spec` reads (a typo in a user's YAML) are warned about.

    Returns:
        dict: parameter name (without '~') -> value.
    """
    try:
        values = config.read_node(spec, lambda name: rospy.get_param('~' + name, params.MISSING))
    except world_mod.WorldError as e:
        fatal('~world: %s' % e)
    except (params.ParamError, resources.ResourceError) as e:
        fatal(str(e))
    ns = rospy.get_name() + '/'
    names = [n[len(ns):] for n in rospy.get_param_names() if n.startswith(ns)]
    unknown = spec.unknown(names)
    if unknown:
        rospy.logwarn('%s: ignoring parameters it does not read (a typo?): %s', spec.node,
                      ', '.join('~' + n for n in unknown))
    # what it runs with, on the parameter server for `rosparam get` (the defaults stay in config/)
    for name, value in values.items():
        if value is not None and name not in names:
            rospy.set_param('~' + name, value)
    return values


def fatal(message, code=2):
    """Logs one fatal line (rospy writes it to stderr, which roslaunch shows, and to /rosout) and exits."""
    rospy.logfatal(message)
    rospy.signal_shutdown(message)
    sys.exit(code)


def call_service(proxy, timeout, *args, **kwargs):
    """``proxy(*args, **kwargs)`` with a limit of `timeout` seconds of wall time: a rospy service call
    has none, so a server that hangs would hang its caller for ever.

    Raises:
        rospy.ROSException: no answer in time (make a new proxy before the next call: the old one
            may still be waiting). rospy.ServiceException: the call failed.
    """
    result = {}

    def call():
        try:
            result['response'] = proxy(*args, **kwargs)
        except Exception as e:  # handed to the caller below
            result['error'] = e
    caller = threading.Thread(target=call, daemon=True)
    caller.start()
    caller.join(timeout)
    if caller.is_alive():
        raise rospy.ROSException('%s: no answer within %g s' % (proxy.resolved_name, timeout))
    if 'error' in result:
        raise result['error']
    return result['response']


def lookup_transform(buffer, target, source, stamp, timeout):
    """tf2 lookup at `stamp`, waiting up to `timeout` seconds of WALL time.

    tf2_ros.Buffer's own timeout sleeps on ROS time, which stands still while the lock-stepped
    sim waits for this very node: it would never return. This polls the buffer instead. A stamp older
    than the oldest transform the buffer holds fails at once: it would never come.

    Returns:
        geometry_msgs/TransformStamped.

    Raises:
        tf2_ros.TransformException (Lookup/Connectivity/Extrapolation) after the timeout.
    """
    deadline = time.monotonic() + timeout
    while True:
        ok, why = buffer.can_transform_core(target, source, stamp)[:2]
        # a stamp older than everything the buffer holds (a node that joined late, behind its backlog)
        # will never come: the lookup fails now, not after the timeout
        if ok or 'into the past' in str(why) or time.monotonic() >= deadline or rospy.is_shutdown():
            return buffer.lookup_transform_core(target, source, stamp)
        time.sleep(0.0005)
