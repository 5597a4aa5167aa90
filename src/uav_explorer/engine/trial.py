"""One trial run in this process: the components of the graph's nodes, built by the same factories from
the same parameters, stepped in the lock-step order (uav_explorer.engine.schedule), every value passed
on as the message between the two nodes would carry it (uav_explorer.core.messages).

ROS-free at run time: no messages, no master, no rospy (the launch file is read with roslaunch's
loader, uav_explorer.engine.launch). It writes the same trial directory as experiment.launch, with
``"engine": "inproc"`` and each component's CPU time in its summary.json.
"""
import logging
import os
import time

import numpy as np

from uav_explorer.components import config
from uav_explorer.components import astar_planner, controller, experiment_monitor, laser_to_cloud
from uav_explorer.components import nbv_planner, occupancy_grid, octomap_server, sim as sim_component
from uav_explorer.core import geometry, lidar, messages
from uav_explorer.core.files import DISK_FULL
from uav_explorer.core.status import FRONTIER, INFLATED, OCCUPIED, STATUS_MASK
from uav_explorer.core.world import load_world
from uav_explorer.planning.view import CellMap
from uav_explorer.sim import schedule

LOG = logging.getLogger(__name__)

#: the nodes of experiment.launch, in the order the engine builds them (as roslaunch starts them)
NODES = ('sim', 'laser_to_cloud', 'octomap_server', 'occupancy_grid', 'astar_planner', 'nbv_planner', 'controller',
         'experiment_monitor')
SPECS = {'sim': sim_component.PARAMS, 'laser_to_cloud': laser_to_cloud.PARAMS, 'octomap_server': octomap_server.PARAMS,
         'occupancy_grid': occupancy_grid.PARAMS, 'astar_planner': astar_planner.PARAMS,
         'nbv_planner': nbv_planner.PARAMS, 'controller': controller.PARAMS,
         'experiment_monitor': experiment_monitor.PARAMS}
#: the component CPU is booked to while the engine itself steps (its own bookkeeping: the transport
#: that is left in one process)
ENGINE = 'engine'


class ComponentError(RuntimeError):
    """A component raised: the trial fails naming it and the error."""

    def __init__(self, component, error):
        super().__init__('%s raised %s: %s' % (component, type(error).__name__, error))
        self.component = component


class Stopped(Exception):
    """The trial was asked to stop (Ctrl-C, SIGTERM)."""


class Meter:
    """CPU seconds per component (time.process_time: the whole process, so nothing is missed)."""

    def __init__(self):
        self.cpu = dict.fromkeys(NODES + (ENGINE,), 0.0)
        self._who = ENGINE
        self._since = time.process_time()

    def switch(self, who):
        """Books the CPU since the last switch to the component running until now; returns it."""
        now = time.process_time()
        self.cpu[self._who] += now - self._since
        self._since, previous, self._who = now, self._who, who
        return previous


class Engine:
    """A trial, built from its parameters.

    Args:
        tree (uav_explorer.engine.launch.ParamTree): what experiment.launch sets.
        say (callable): a line of progress (print).

    Raises (from the constructor):
        params.ParamError, ValueError, WorldError: a parameter a node would refuse (its name in the
            message); TrialExists, OSError: the trial directory (as experiment_monitor refuses it).
    """

    def __init__(self, tree, say=print):
        self.meter = Meter()
        self.tree = tree
        self.say = say
        P = {node: config.read_node(SPECS[node], tree.getter(node)) for node in NODES}
        self.P = P
        self.world = load_world(P['sim']['world'])
        # sim
        self.meter.switch('sim')
        self.sim, self.sync_every = sim_component.build(P['sim'], self.world)
        self.duration_steps = None if P['sim']['duration'] <= 0 else int(round(P['sim']['duration'] * self.sim.physics_rate))
        las = self.sim.laser
        self.scan_limits = messages.scan_limits(las['angle_min'], self.sim.angle_increment, int(las['beams']),
                                                las['range_min'], las['range_max'])
        # the static transform base_link -> laser0_frame, as the static broadcaster sends it
        self.t_static = messages.transform_fields(self.sim.mount)
        self.base_tf = {}  # stamp ns -> (translation, rotation) of world <- base_link, as /tf carries it
        # laser_to_cloud
        self.meter.switch('laser_to_cloud')
        self.cloud = laser_to_cloud.ScanToCloud()
        # octomap_server
        self.meter.switch('octomap_server')
        oct_world = load_world(P['octomap_server']['world']) if P['octomap_server']['world'] is not None else None
        self.octomap = octomap_server.OctomapMap(P['octomap_server'], oct_world)
        # occupancy_grid
        self.meter.switch('occupancy_grid')
        self.grid = occupancy_grid.GridMap(P['occupancy_grid'], load_world(P['occupancy_grid']['world']))
        # astar_planner: the path service, on the grid of a request's stamp
        self.grids = {}
        # nbv_planner
        self.meter.switch('nbv_planner')
        planner_world = load_world(P['nbv_planner']['world'])
        self.rng = np.random.default_rng(P['nbv_planner']['seed'])
        self.explorer, self.needs_cells = nbv_planner.build(P['nbv_planner'], planner_world, self.plan, self.rng,
                                                            tree.getter('nbv_planner'))
        self.sensor = None
        self.first_scan = None
        self.cells = None
        # controller
        self.meter.switch('controller')
        self.pending = None
        self.follower = controller.Follower(P['controller'], self.command)
        # experiment_monitor
        self.meter.switch('experiment_monitor')
        M = P['experiment_monitor']
        mon_world = load_world(M['world'])
        out = os.path.abspath(os.path.expanduser(M['out']))
        info = {'world': mon_world.name, 'world_file': mon_world.path, 'strategy': M['strategy'], 'seed': M['seed'],
                'duration': M['duration'], 'versions': experiment_monitor.versions()}
        info.update(experiment_monitor.cluttered_settings(tree.relative(), M['strategy'], mon_world,
                                                          config.brake_value(M['brake'])))
        info.update(experiment_monitor.variant_settings(M['nbv_params']))
        info['engine'] = 'inproc'
        self.out = out
        self.recorder = experiment_monitor.Recorder(M, mon_world, out, info, say=say, extra=self.cpu_figures)
        self.end_ns = self.recorder.end_ns
        self.meter.switch(ENGINE)

    # -- the messages between the components -----------------------------------------------------

    def run_as(self, component, fn, *args):
        """fn(*args) with its CPU booked to `component`; an exception becomes a ComponentError naming it."""
        previous = self.meter.switch(component)
        try:
            return fn(*args)
        except (ComponentError, Stopped, KeyboardInterrupt):
            raise
        except Exception as e:
            raise ComponentError(component, e) from e
        finally:
            self.meter.switch(previous)

    def publish_time(self, ns):
        """/clock and /tf world -> base_link at ns (the scan instants)."""
        self.base_tf[ns] = messages.transform_fields(self.sim.base_pose())
        for old in [t for t in self.base_tf if t < ns - 2_000_000_000]:
            del self.base_tf[old]

    def lookup_laser(self, ns):
        """tf2's world <- laser0_frame at ns: (translation, rotation)."""
        return messages.lookup([self.t_static, self.base_tf[ns]])

    def publish_state(self, ns):
        pos, quat, lin, _ = self.sim.state()
        position = np.array([float(v) for v in pos])
        q = tuple(float(v) for v in quat)
        state = (None, None, None)  # only a control tick's state is used
        if ns % self.follower.period == 0:
            state = (position, float(geometry.yaw_of(q)), messages.world_velocity(q, messages.body_twist(q, lin)))
        self.run_as('controller', self.follower.take_state, ns, *state)
        self.run_as('experiment_monitor', self.recorder.on_state, ns, position.copy())

    def publish_collision(self, ev):
        LOG.warning('collision #%d with %s at t=%.3f s, contact at %s', ev.count, ev.other, ev.stamp_ns * 1e-9,
                    np.round(ev.point, 3).tolist())
        self.run_as('experiment_monitor', self.recorder.on_collision, ev.stamp_ns, ev.count, ev.other,
                    tuple(float(v) for v in ev.point))

    def publish_scan(self):
        s = self.sim.scan()
        ranges = messages.f32_array(s.ranges)
        if self.first_scan is None:
            self.first_scan = (ranges.size,) + self.scan_limits
        self.run_as('laser_to_cloud', self.on_scan, s.stamp_ns, ranges)

    def on_scan(self, ns, ranges):
        amin, amax, ainc, rmin, rmax = self.scan_limits
        problem = laser_to_cloud.scan_problem(len(ranges), amin, amax, ainc, rmax)
        if problem:
            LOG.warning('laser_to_cloud: scan at %.3f s skipped (%s)', ns * 1e-9, problem)
            return
        t, q = self.lookup_laser(ns)
        points, returned, _ = self.cloud.convert(ranges, amin, ainc, rmin, rmax, geometry.transform(t, q))
        points = messages.f32_array(points)   # the cloud's float32 x, y, z
        returned = returned.copy()
        self.run_as('octomap_server', self.on_octomap_cloud, ns, points, returned)
        self.run_as('occupancy_grid', self.on_grid_cloud, ns, points, returned)

    def on_octomap_cloud(self, ns, points, returned):
        t, _ = self.lookup_laser(ns)
        self.octomap.insert(np.array(t), points, returned)
        if self.octomap.publish_due(ns):
            centers = self.octomap.occupied()  # the monitor listens to octomap_point_cloud_centers
            self.run_as('experiment_monitor', self.recorder.on_centers, ns, messages.f32_array(centers))

    def on_grid_cloud(self, ns, points, returned):
        t, _ = self.lookup_laser(ns)
        self.grid.integrate(np.array(t), points, returned)
        if not self.grid.due(ns):
            return
        if self.needs_cells:
            data, shape, lo, res = self.grid.cells()
            states = np.frombuffer(data, dtype=np.uint8).reshape(shape) & STATUS_MASK
            self.cells = (ns, CellMap(states, np.array([float(v) for v in lo]), float(res)))
        data, shape, lo, res, flat = self.grid.regions()
        coverage = self.grid.coverage(flat)
        raw = np.frombuffer(data, dtype=np.uint8).reshape(tuple(int(v) for v in shape))
        grid = (raw & STATUS_MASK, (raw & FRONTIER) > 0, (raw & INFLATED) > 0,
                np.array([float(v) for v in lo]), float(res))
        self.grids = {ns: grid}  # the path service plans on the grid of its request's stamp
        if self.follower.uses_grid:
            self.run_as('controller', self.follower.take_grid, ns, (grid[0] == OCCUPIED, grid[3], grid[4]))
        self.run_as('nbv_planner', self.on_region_grid, ns, grid)
        self.run_as('experiment_monitor', self.recorder.on_coverage, ns, coverage['mesh_coverage'],
                    coverage['cell_coverage'])

    def on_region_grid(self, ns, grid):
        status, front, inflated, origin, res = grid
        t, q = self.base_tf[ns]
        pos, yaw = np.array(t), geometry.yaw_of(q)
        fields = {}
        if self.sensor is None and self.first_scan is not None:
            n, amin, amax, _, rmin, rmax = self.first_scan
            mt, mq = messages.lookup([self.t_static])
            self.sensor = lidar.Sensor(amin, amax, n, rmin, rmax, geometry.transform(mt, mq))
        fields['sensor'] = self.sensor
        if self.needs_cells and self.cells is not None and self.cells[0] == ns:
            fields['cells'] = self.cells[1]
        step = self.explorer.step(ns, pos, status, front, inflated, origin, res, yaw=yaw, **fields)
        if step.replanned:
            self.run_as('experiment_monitor', self.recorder.on_replans, ns, self.explorer.replans)
        if step.planning_s is not None:
            self.run_as('experiment_monitor', self.recorder.on_decision, ns, step.planning_s)
        if step.plan is None:
            return
        q = messages.NO_YAW if step.yaw is None else messages.goal_yaw_quaternion(step.yaw)
        points = np.array([[float(v) for v in p] for p in step.plan], dtype=np.float64).reshape(-1, 3)
        self.run_as('controller', self.follower.take_plan, ns, points, messages.plan_yaw(q))

    def plan(self, start, goal, allow_unknown, ns):
        """The explorer's path planner: the path service on the grid of stamp ns."""
        return self.run_as('astar_planner', self._plan, start, goal, allow_unknown, ns)

    def _plan(self, start, goal, allow_unknown, ns):
        if ns not in self.grids:
            return None, 'no Region grid of stamp %.3f s' % (ns * 1e-9)
        status, _, inflated, origin, res = self.grids[ns]
        answer = astar_planner.plan(tuple(float(v) for v in start), tuple(float(v) for v in goal),
                                    allow_unknown or self.P['astar_planner']['allow_unknown'], status, inflated,
                                    origin, res)
        if not answer.success:
            return None, answer.message
        return np.array(answer.points, dtype=np.float64).reshape(-1, 3), ''

    def command(self, linear, yaw_rate):
        """cmd_vel: applied from the next physics step on (the sim takes the newest)."""
        self.pending = (tuple(float(v) for v in linear), float(yaw_rate))

    # -- the schedule ----------------------------------------------------------------------------

    def run(self, stop=lambda: False):
        """Steps the trial to its end (uav_explorer.sim.schedule's order) and writes its directory.

        Args:
            stop (callable): True when the trial must stop (asked at every sync point).

        Returns:
            (status, reason): as the summary says.
        """
        sim = self.sim
        every = (sim.scan_every, sim.state_every, self.sync_every)
        try:
            self.meter.switch('sim')
            self.publish_time(0)
            self.publish_state(0)
            end = self.duration_steps
            while end is None or sim.steps < end:
                self.meter.switch('sim')
                if self.pending is not None:
                    pending, self.pending = self.pending, None
                    if not sim.command(*pending):
                        LOG.warning('cmd_vel with NaN/inf ignored')
                collisions = sim.step()
                ns = sim.stamp_ns
                for event in schedule.events(sim.steps, *every):
                    if event == schedule.COLLISIONS:
                        for ev in collisions:
                            self.publish_collision(ev)
                    elif event == schedule.CLOCK:
                        self.publish_time(ns)
                    elif event == schedule.STATE:
                        self.publish_state(ns)
                    elif event == schedule.SCAN:
                        self.publish_scan()
                    elif event == schedule.SYNC and stop():
                        raise Stopped()
                self.meter.switch(ENGINE)
            return self.finish()
        except Stopped:
            return self.fail('interrupted at t=%.2f s of %.0f s' % (self.recorder.last_progress[0] * 1e-9,
                                                                    self.recorder.duration))
        except ComponentError as e:
            return self.fail('%s at t=%.2f s' % (e, sim.time))
        finally:
            self.meter.switch(ENGINE)
            sim.close()

    def finish(self):
        """At the end: the map saved (every cloud up to the end is in), then the record written."""
        if not self.recorder.covered_to_end():
            return self.fail('the grid did not reach t=%.2f s' % (self.end_ns * 1e-9))
        wall = self.recorder.wall()
        path = os.path.join(self.out, 'map.bt')
        ok, message = self.run_as('octomap_server', self.octomap.save, path)
        if not ok:
            full = DISK_FULL if message.startswith(DISK_FULL) else ''
            return self.fail('%soctomap_server could not save the map: %s' % (full, message[len(full):]))
        return self.run_as('experiment_monitor', self.recorder.finish, path, wall, self.recorder.path_length_at_end())

    def fail(self, reason):
        LOG.error('trial failed: %s', reason)
        return self.recorder.fail(reason)

    def cpu_figures(self):
        """The summary's CPU seconds per component (machine fields, like wall_s), up to now."""
        self.meter.switch(self.meter._who)
        return {'components_cpu_s': {k: round(v, 3) for k, v in self.meter.cpu.items()}}
