"""The `nbv_planner` node: take off, then choose next-best views by a strategy and ask A* for paths."""
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Path

from uav_explorer import astar, conversions, nbv
from uav_explorer.msg import Counter, RegionGrid
from uav_explorer.nodes.common import (Acknowledger, call_service, fatal, init_node, load_world_or_exit, lookup_transform,
                                      read_params, tf_inputs)
from uav_explorer.params import Param, Spec, at_least, non_negative, one_of, positive, probability
from uav_explorer.srv import PlanPath


PARAMS = Spec('nbv_planner', [
    Param('strategy', str, 'the next-best-view strategy', one_of(*nbv.STRATEGIES)),
    Param('seed', int, 'seeds every random choice', non_negative),
    Param('world', str, 'a world name or path (targets for the predefined circle, takeoff height)'),
    Param('min_distance', float, '[m] frontier distance preference, by A* path cost (frontier, frontier_random)',
          non_negative),
    Param('sigma', float, '[m] Gaussian noise on the frontier scores (frontier_random)', non_negative),
    Param('mode', str, "frontier_random's 'gaussian' (the paper's text) or 'seed_code' (random steps)",
          one_of('gaussian', 'seed_code')),
    Param('p_random', float, "probability of a random-walk step (frontier_random's seed_code mode)",
          probability),
    Param('predefined/pattern', str, "'circle' or 'seed_code' (the seed code's 28 waypoints)",
          one_of('circle', 'seed_code')),
    Param('predefined/radius', float, '[m] of the circle (unset: chosen from the world)', positive, optional=True),
    Param('predefined/altitudes', list, '[m] heights of the circle (unset: chosen from the world)', optional=True),
    Param('predefined/n_points', int, 'waypoints per circle (unset: chosen from the world)', at_least(3),
          optional=True),
    Param('allow_unknown', bool, 'paths may cross Unknown Regions'),
    Param('arrival_tolerance', float, '[m] a goal this near is reached: replan', positive),
    Param('stall_timeout', float, '[s] sim time without 0.25 m of progress: replan', positive),
    Param('goal_timeout', float, '[s] sim time on one goal: replan', positive),
    Param('takeoff_tolerance', float, '[m] takeoff is done this near the takeoff height', positive),
    Param('base_frame', str, "the quadrotor's body frame"),
    Param('frame_id', str, 'the map frame'),
    Param('tf_timeout', float, "[s] wall time to wait for the quadrotor's pose at a grid's stamp", non_negative),
    Param('service_timeout', float, '[s] wall time to wait for the plan_path service at start, and for each answer', positive),
    Param('lockstep', bool, 'acknowledge on `processed`'),
])


class NbvPlanner:
    """Decides where to fly; every decision is made on a Region grid message, so it is lock-stepped.

    It takes off to the world's takeoff_height first, then replans on arrival, when a Region of the
    path stops being passable (newly occupied or inflated), on a stall (no progress for
    ~stall_timeout) and when a goal takes longer than ~goal_timeout. It never stops while time
    remains: a frontier strategy with no reachable frontier falls back to a random-walk goal and
    says so in the log. Randomness comes from ~seed only.

    ROS Parameters: PARAMS above; the defaults are config/nbv_planner.yaml's (README, "Parameters").

    Subscribed Topics:
        region_grid (uav_explorer/RegionGrid).

    Published Topics:
        plan (nav_msgs/Path); goal (geometry_msgs/PoseStamped); replans (uav_explorer/Counter, latched);
        processed (uav_explorer/Processed).

    Services Called:
        plan_path (uav_explorer/PlanPath).
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.world = load_world_or_exit(P['world'])
        self.name = P['strategy']
        self.rng = np.random.default_rng(P['seed'])
        params = {}
        if self.name in ('frontier', 'frontier_random'):
            params['min_distance'] = P['min_distance']
        if self.name == 'frontier_random':
            params.update(sigma=P['sigma'], mode=P['mode'], p_random=P['p_random'])
        if self.name == 'predefined':
            params = self.predefined_params({k: P['predefined/' + k] for k in ('pattern', 'radius', 'altitudes', 'n_points')
                                             if P['predefined/' + k] is not None})
        try:
            self.strategy = nbv.make_strategy(self.name, self.rng, **params)
        except ValueError as e:
            fatal('~strategy: %s' % e)
        self.fallback = nbv.RandomWalk(self.rng)
        self.allow_unknown = P['allow_unknown']
        self.arrival = P['arrival_tolerance']
        self.stall_ns = int(P['stall_timeout'] * 1e9)
        self.goal_ns = int(P['goal_timeout'] * 1e9)
        self.takeoff_tol = P['takeoff_tolerance']
        self.base_frame = P['base_frame']
        self.frame_id = P['frame_id']
        self.tf_timeout = P['tf_timeout']
        self.service_timeout = P['service_timeout']
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.plan_pub = rospy.Publisher('plan', Path, queue_size=None, latch=True, tcp_nodelay=True)
        self.goal_pub = rospy.Publisher('goal', PoseStamped, queue_size=None, latch=True)
        self.replans_pub = rospy.Publisher('replans', Counter, queue_size=None, latch=True)
        try:
            rospy.wait_for_service('plan_path', self.service_timeout)
        except rospy.ROSException:
            fatal("plan_path: no such service after %g s (~service_timeout): is astar_planner running?"
                  % self.service_timeout)
        self.plan_path = rospy.ServiceProxy('plan_path', PlanPath, persistent=True)
        self.phase = 'takeoff'
        self.goal = None
        self.path_regions = []
        self.goal_since = 0
        self.progress = (None, 0)
        self.replans = 0
        self.fell_back = False
        self.sub = rospy.Subscriber('region_grid', RegionGrid, self.on_grid, queue_size=None,
                                    tcp_nodelay=True)
        self.ack = Acknowledger([self.sub] + tf_inputs(self.listener), upstream='occupancy_grid', clocked=False,
                                enabled=P['lockstep'])

    def predefined_params(self, cfg):
        if cfg.get('pattern') == 'seed_code':
            return {'pattern': 'seed_code'}
        targets = [s.aabb() for s in self.world.surfaces() if s.target]
        out = {'targets': targets, 'bounds_lo': self.world.bounds_min, 'bounds_hi': self.world.bounds_max}
        for key in ('radius', 'altitudes', 'n_points'):
            if key in cfg:
                out[key] = cfg[key]
        return out

    def on_grid(self, msg):
        ns = conversions.stamp_ns(msg.header.stamp)
        produced = None
        try:
            produced = self.decide(msg, ns)
        except tf2_ros.TransformException as e:
            rospy.logwarn_throttle(5.0, 'nbv_planner: no pose at %.3f s: %s' % (ns * 1e-9, e))
        finally:
            self.ack.ack(0, produced_ns=produced, consumed_ns=ns)

    def position(self, stamp):
        tf = lookup_transform(self.buffer, self.frame_id, self.base_frame, stamp, self.tf_timeout)
        t = tf.transform.translation
        return np.array([t.x, t.y, t.z])

    def decide(self, msg, ns):
        """Returns the stamp of a plan published for this grid, or None."""
        pos = self.position(msg.header.stamp)
        if self.phase == 'takeoff':
            target = np.array([pos[0], pos[1], self.world.bounds_min[2] + self.world.takeoff_height])
            if self.goal is None:
                self.goal = target
                return self.publish(ns, [pos, target])
            if abs(pos[2] - target[2]) > self.takeoff_tol:
                return None
            rospy.loginfo('nbv_planner: took off to %.2f m at t=%.2f s; exploring with %s',
                          pos[2], ns * 1e-9, self.name)
            self.phase = 'explore'
            self.goal = None
        status, front, inflated, _, _ = conversions.region_grid_arrays(msg)
        passable = (status == RegionGrid.FREE) & ~inflated
        why = self.replan_reason(pos, ns, passable, msg)
        if not why:
            return None
        return self.replan(msg, ns, pos, status, front, passable, why)

    def replan_reason(self, pos, ns, passable, msg):
        if self.goal is None:
            return 'no goal'
        if np.linalg.norm(pos - self.goal) < self.arrival:
            return 'arrived'
        origin = np.array([msg.origin.x, msg.origin.y, msg.origin.z])
        here = astar.point_to_region(pos, origin, msg.resolution)
        if any(not passable[r] for r in self.path_regions if r != here):
            return 'path blocked'
        last, since = self.progress
        if last is None or np.linalg.norm(pos - last) > 0.25:
            self.progress = (pos, ns)
        elif ns - since > self.stall_ns:
            return 'stalled'
        if ns - self.goal_since > self.goal_ns:
            return 'goal timeout'
        return ''

    def replan(self, msg, ns, pos, status, front, passable, why):
        origin = np.array([msg.origin.x, msg.origin.y, msg.origin.z])
        res = msg.resolution
        allow = (status == RegionGrid.UNKNOWN) if self.allow_unknown else None
        here = astar.nearest_passable(astar.traversable(passable, allow), astar.point_to_region(pos, origin, res))
        self.replans += 1
        self.replans_pub.publish(Counter(header=conversions.header(ns, self.frame_id), count=self.replans))
        self.goal, self.path_regions = None, []
        if here is None:
            rospy.logwarn_throttle(5.0, 'nbv_planner: no passable Region near %s; hovering' % np.round(pos, 2))
            return None
        view = nbv.make_view(status, front, passable, here, origin, res, allow=allow)
        goal = self.strategy.choose(view)
        if goal is None and self.name != 'random_walk':
            if not self.fell_back:
                rospy.loginfo('nbv_planner: t=%.1f s: no reachable %s goal left; falling back to random walk',
                              ns * 1e-9, self.name)
            self.fell_back = True
            goal = self.fallback.choose(view)
        elif goal is not None and self.fell_back:
            self.fell_back = False
        if goal is None:
            rospy.logwarn_throttle(5.0, 'nbv_planner: no reachable Region at all; hovering')
            return None
        centre = origin + (np.array(goal) + 0.5) * res
        try:
            resp = call_service(self.plan_path, self.service_timeout, start=Point(*pos), goal=Point(*centre),
                                allow_unknown=self.allow_unknown, grid_stamp=msg.header.stamp)
        except (rospy.ServiceException, rospy.ROSException) as e:
            # astar_planner died, restarts or hangs: no plan for this grid, try again on the next one
            rospy.logerr_throttle(5.0, 'nbv_planner: plan_path failed: %s' % e)
            self.plan_path = rospy.ServiceProxy('plan_path', PlanPath, persistent=True)
            return None
        if not resp.success:
            rospy.logwarn('nbv_planner: no path to %s: %s', np.round(centre, 2).tolist(), resp.message)
            return None
        points = conversions.path_points(resp.path)
        rospy.logdebug('nbv_planner: t=%.2f s %s -> goal %s, %.1f m', ns * 1e-9, why, np.round(centre, 2), resp.cost)
        self.goal = centre
        self.goal_since = ns
        self.progress = (pos, ns)
        self.path_regions = [astar.point_to_region(q, origin, res) for q in points]
        return self.publish(ns, np.vstack([pos, points]))

    def publish(self, ns, points):
        self.plan_pub.publish(conversions.path(ns, self.frame_id, points))
        self.goal_pub.publish(PoseStamped(header=conversions.header(ns, self.frame_id),
                                          pose=conversions.pose_msg(points[-1])))
        return ns


def main():
    init_node('nbv_planner')
    NbvPlanner()
    rospy.spin()
