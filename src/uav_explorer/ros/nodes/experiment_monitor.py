"""The `experiment_monitor` node: records a trial and ends it at `duration` of sim time.

An adapter of uav_explorer.components.experiment_monitor.Recorder: the trial's topics in, the save
request to octomap_server at the end, the trial directory out."""
import json
import os
import socket
import sys
import threading
import time
import xmlrpc.client

import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2

from uav_explorer.components import config
from uav_explorer.components.experiment_monitor import (PARAMS, Recorder, cluttered_settings, variant_settings,
                                                        versions)
from uav_explorer.evaluation import trial_dir
from uav_explorer.msg import Collision, Counter, Coverage, Decision
from uav_explorer.ros import conversions
from uav_explorer.ros.common import Acknowledger, call_service, fatal, init_node, load_world_or_exit, read_params
from uav_explorer.ros import door as door_mod
from uav_explorer.ros.door import Door, odometry_numbers
from uav_explorer.srv import SaveMap


class ExperimentMonitor:
    """Writes the trial directory (summary.json, coverage.csv, map.bt, overview.png, reconstruction.ply,
    targets/<name>.ply) and stops the trial.

    It is `required` in experiment.launch: when it exits, roslaunch ends every node. At sim time
    `~duration` (when occupancy_grid's coverage has reached it) it asks octomap_server to save
    map.bt once every cloud up to that time is in, then the Recorder scores that file against the
    world's true surfaces and writes the files atomically, and the node exits. A trial that cannot
    finish (no progress of sim time for ~stall_timeout wall seconds, a failed save, Ctrl-C) writes
    summary.json with status "failed" and the reason — never a half file.

    ROS Parameters: uav_explorer.components.experiment_monitor.PARAMS; the defaults are
        config/experiment_monitor.yaml's (docs/nodes.md).

    Subscribed Topics:
        coverage (uav_explorer/Coverage); collisions (uav_explorer/Collision);
        ground_truth/state (nav_msgs/Odometry); octomap_point_cloud_centers (sensor_msgs/PointCloud2);
        replans (uav_explorer/Counter); decisions (uav_explorer/Decision).

    Services Called:
        octomap_server/save_map (uav_explorer/SaveMap).
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.world = load_world_or_exit(P['world'])
        out = os.path.abspath(os.path.expanduser(P['out']))
        self.duration = P['duration']
        info = {'world': self.world.name, 'world_file': self.world.path, 'strategy': P['strategy'],
                'seed': P['seed'], 'duration': self.duration, 'versions': versions()}
        try:
            brake = config.brake_value(P['brake'])
        except ValueError as e:
            fatal(str(e))
        info.update(cluttered_settings(rospy.get_param, P['strategy'], self.world, brake))
        try:
            info.update(variant_settings(P['nbv_params']))
        except ValueError as e:
            fatal(str(e))
        info['engine'] = 'ros'
        self.stall_timeout = P['stall_timeout']
        self.service_timeout = P['service_timeout']
        self.save_timeout = P['save_timeout']
        self.door = Door()
        self.ending = threading.RLock()  # finish, a failure found by watch(), a shutdown: one at a time
        try:
            self.recorder = Recorder(P, self.world, out, info, say=rospy.loginfo, extra=self.inputs_dropped)
        except (trial_dir.TrialExists, OSError) as e:
            fatal('out: %s' % e)
        self.out = out
        subs = [rospy.Subscriber('coverage', Coverage, self.on_coverage, queue_size=None),
                rospy.Subscriber('collisions', Collision, self.on_collision, queue_size=None),
                rospy.Subscriber('ground_truth/state', Odometry, self.on_state, queue_size=None),
                rospy.Subscriber('octomap_point_cloud_centers', PointCloud2, self.on_centers, queue_size=None),
                rospy.Subscriber('replans', Counter, self.on_replans, queue_size=None),
                rospy.Subscriber('decisions', Decision, self.on_decision, queue_size=None)]
        # Listed in the sim's ~wait_for only so that the sim starts after every subscription here is
        # connected (no early row is lost); unclocked, it never holds the sim back after that.
        Acknowledger(subs, clocked=False)
        rospy.on_shutdown(self.on_shutdown)
        self.seen = set()  # the watched nodes seen alive
        if P['watch_period'] > 0:
            threading.Thread(target=self.watch, args=(P['watch_period'],), daemon=True).start()

    def watched(self):
        """The trial's nodes whose death fails it: the sim, the nodes it waits for, astar_planner."""
        names = rospy.get_param('sim/wait_for', [])
        if isinstance(names, str):
            import yaml
            names = yaml.safe_load(names) or []
        return sorted(({'sim', 'astar_planner'} | {str(n) for n in names}) - {self.door.node})

    def watch(self, period):
        """Asks the master every `period` s of wall time whether each node of the trial still lives: one
        that was seen alive and is killed (still on the master, its process gone) fails the trial, named,
        at the sim time of the trial's last progress — however the trial was started (under plain
        roslaunch nobody else says which node it was). One that left the master is being stopped by
        roslaunch (a shutdown: see on_shutdown). A node that does not answer in time (stopped, or busy)
        is not dead: lock-step waits for it, and ~stall_timeout names one that never comes back."""
        import rosgraph
        master = rosgraph.Master(rospy.get_name())
        ns = rospy.get_namespace()
        seen = self.seen
        while not rospy.is_shutdown() and not self.recorder.finished:
            for name in self.watched():
                state = node_state(master, ns + name, timeout=max(period, 1.0))
                if state == ALIVE:
                    seen.add(name)
                elif state == KILLED and name in seen:  # LEFT: roslaunch stopping it (a shutdown)
                    time.sleep(1.0)  # a trial being shut down (roslaunch stops its nodes one by one)
                    if rospy.is_shutdown() or self.recorder.finished:  # says so in on_shutdown
                        return
                    if node_state(master, ns + name, timeout=max(period, 1.0)) != KILLED:
                        continue
                    self.fail('%s died at t=%.2f s of %.0f s (its process is gone)'
                              % (name, self.recorder.last_progress[0] * 1e-9, self.duration))
                    return
            time.sleep(period)

    def inputs_dropped(self):
        """The summary's ``inputs_dropped`` ({node: {reason: n}}), only when some node dropped a message."""
        counts = door_mod.collected(rospy.get_namespace(), {self.door.node: self.door.gate.dropped})
        return {'inputs_dropped': counts} if counts else {}

    def on_state(self, msg):
        if not self.door.admit(msg, 'ground_truth/state', 'sim', msg.header.stamp, odometry_numbers(msg)):
            return
        self.recorder.on_state(conversions.stamp_ns(msg.header.stamp), conversions.odometry_position(msg))

    def on_collision(self, msg):
        p = msg.position
        if not self.door.admit(msg, 'collisions', 'sim', msg.header.stamp, (p.x, p.y, p.z)):
            return
        self.recorder.on_collision(conversions.stamp_ns(msg.header.stamp), msg.count, msg.other, (p.x, p.y, p.z))

    def on_replans(self, msg):
        if not self.door.admit(msg, 'replans', 'nbv_planner', msg.header.stamp):
            return
        self.recorder.on_replans(conversions.stamp_ns(msg.header.stamp), msg.count)

    def on_decision(self, msg):
        if not self.door.admit(msg, 'decisions', 'nbv_planner', msg.header.stamp, (msg.planning_time,)):
            return
        self.recorder.on_decision(conversions.stamp_ns(msg.header.stamp), msg.planning_time)

    def on_centers(self, msg):
        if not self.door.admit(msg, 'octomap_point_cloud_centers', 'octomap_server', msg.header.stamp):
            return
        try:
            centers, _ = conversions.cloud_arrays(msg)
        except ValueError as e:
            rospy.logwarn_throttle(5.0, 'experiment_monitor: occupied_cells skipped: %s' % e)
            return
        self.recorder.on_centers(conversions.stamp_ns(msg.header.stamp), centers)

    def on_coverage(self, msg):
        if not self.door.admit(msg, 'coverage', 'occupancy_grid', msg.header.stamp,
                               (msg.mesh_coverage, msg.cell_coverage)):
            return
        self.recorder.on_coverage(conversions.stamp_ns(msg.header.stamp), msg.mesh_coverage, msg.cell_coverage)

    def run(self):
        """Waits for the end of the trial (or a stall), then writes the results and exits."""
        while not rospy.is_shutdown():
            # occupancy_grid has covered the whole trial; octomap_server (which may lag) is
            # waited for by save_map itself
            done = self.recorder.covered_to_end()
            with self.recorder.lock:
                stamp, when = self.recorder.last_progress
            if done:
                try:
                    self.finish()
                except Exception as e:  # a bug or a broken install: named, not "interrupted" at exit
                    import traceback
                    rospy.logerr(traceback.format_exc())
                    self.fail('experiment_monitor could not finish the trial: %s: %s' % (type(e).__name__, e))
                return
            if time.monotonic() - when > self.stall_timeout:
                waiting = rospy.get_param('sim/waiting', '')
                self.fail('no progress of sim time for %.0f s (stuck at t=%.2f s)%s'
                          % (self.stall_timeout, stamp * 1e-9, ': the sim waits for ' + waiting if waiting else ''))
                return
            time.sleep(0.1)

    def path_length_at_end(self):
        """[m] the path length over the states stamped up to `duration`. This node is not clocked,
        so the sim's last states may still be on their way when the coverage has reached the end:
        it waits for them (up to ~service_timeout of wall time) rather than take the running sum of
        whatever has arrived, which made the last bits of the summary's path_length_m depend on the
        machine's timing."""
        deadline = time.monotonic() + self.service_timeout
        while not rospy.is_shutdown():
            arrived = self.recorder.states_to_end()
            if arrived or time.monotonic() > deadline:
                if not arrived:
                    rospy.logwarn('experiment_monitor: the state at t=%.2f s did not come; path length '
                                  'up to the last one', self.duration)
                return self.recorder.path_length_at_end()
            time.sleep(0.01)
        return self.recorder.path_length

    def finish(self):
        with self.ending:
            if not self.recorder.finished:
                self._finish()

    def _finish(self):
        wall = self.recorder.wall()
        path = os.path.join(self.out, 'map.bt')
        try:
            rospy.wait_for_service('octomap_server/save_map', self.service_timeout)
            resp = call_service(rospy.ServiceProxy('octomap_server/save_map', SaveMap), self.save_timeout, path,
                                conversions.to_stamp(self.recorder.end_ns))
        except (rospy.ROSException, rospy.ServiceException) as e:
            return self.fail('could not ask octomap_server to save the map: %s' % e)
        if not resp.success:
            full = trial_dir.DISK_FULL if resp.message.startswith(trial_dir.DISK_FULL) else ''
            return self.fail('%soctomap_server could not save the map: %s' % (full, resp.message[len(full):]))
        status, reason = self.recorder.finish(path, wall, self.path_length_at_end())
        self.said(status, reason)
        rospy.signal_shutdown('trial complete')

    def fail(self, reason):
        with self.ending:
            if self.recorder.finished:
                return
            rospy.logerr('experiment_monitor: trial failed: %s', reason)
            self.said(*self.recorder.fail(reason))
        rospy.signal_shutdown('trial failed')

    def said(self, status, reason):
        if status is None:
            return
        rospy.loginfo('experiment_monitor: %s; results in %s', status, self.out)
        print('TRIAL %s %s' % (status.upper(), json.dumps(self.recorder.summary)), flush=True)

    def on_shutdown(self):
        if not self.recorder.finished:
            t = self.recorder.last_progress[0] * 1e-9
            # roslaunch ends a trial whose `required` node died by stopping every other node (the
            # nodes it stops may look dead to the master for a moment, so only its own log can say)
            death = roslaunch_death()
            if death is not None and death[0] != self.door.node:
                self.fail('%s died (exit %d) at t=%.2f s of %.0f s' % (death[0], death[1], t, self.duration))
            else:
                self.fail('interrupted at t=%.2f s of %.0f s' % (t, self.duration))


def roslaunch_death():
    """(node, exit code) of the first node that died, as the roslaunch that started this node wrote it
    in its log file (beside this node's own log, named after roslaunch's pid), or None: roslaunch ends
    a trial whose `required` node died by stopping every other node, and says which one only there."""
    import glob
    from uav_explorer.core.roslaunch_log import first_death
    log = next((a.split(':=', 1)[1] for a in sys.argv if a.startswith('__log:=')), None)
    if not log:
        return None
    for path in glob.glob(os.path.join(os.path.dirname(log), 'roslaunch-*-%d.log' % os.getppid())):
        try:
            with open(path, errors='replace') as f:
                death = first_death(f.read())
        except OSError:
            continue
        if death is not None:
            return death
    return None


class _Timeout(xmlrpc.client.Transport):
    """An XML-RPC transport that gives up after `timeout` seconds (a stopped process accepts the
    connection and never answers)."""

    def __init__(self, timeout):
        super().__init__()
        self.timeout = timeout

    def make_connection(self, host):
        conn = super().make_connection(host)
        conn.timeout = self.timeout
        return conn


#: what node_state finds: it answers; it is still on the master but its process is gone (killed, crashed:
#: a node that ends cleanly unregisters); it has left the master; (None: no answer in time)
ALIVE, KILLED, LEFT = 'alive', 'killed', 'left'


def node_state(master, name, timeout):
    """ALIVE, KILLED, LEFT, or None: no answer in time (a stopped or busy process), or no master."""
    import rosgraph
    try:
        uri = master.lookupNode(name)
    except rosgraph.MasterError:
        return LEFT
    except (socket.error, OSError):
        return None
    try:
        xmlrpc.client.ServerProxy(uri, transport=_Timeout(timeout)).getPid(rospy.get_name())
        return ALIVE
    except ConnectionRefusedError:
        return KILLED
    except (socket.timeout, OSError, xmlrpc.client.Error):
        return None


def main():
    init_node('experiment_monitor')
    ExperimentMonitor().run()
