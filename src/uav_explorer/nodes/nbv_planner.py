"""The `nbv_planner` node: take off, then choose next-best views by a strategy and ask A* for paths."""
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Path

from uav_explorer import astar, conversions, nbv
from uav_explorer.msg import Counter, RegionGrid
from uav_explorer.nodes.common import Acknowledger, fatal, init_node, load_world_or_exit, lookup_transform, tf_inputs
from uav_explorer.srv import PlanPath


class NbvPlanner:
    """Decides where to fly; every decision is made on a Region grid message, so it is lock-stepped.

    It takes off to the world's takeoff_height first, then replans on arrival, when a Region of the
    path stops being passable (newly occupied or inflated), on a stall (no progress for
    ~stall_timeout) and when a goal takes longer than ~goal_timeout. It never stops while time
    remains: a frontier strategy with no reachable frontier falls back to a random-walk goal and
    says so in the log. Randomness comes from ~seed only.

    ROS Parameters:
        ~strategy (str): predefined, random_walk, frontier or frontier_random ('frontier_random').
        ~seed (int): seeds every random choice (0).
        ~world (str): world name or path (targets for the predefined circle, takeoff height).
        ~min_distance (float): [m] frontier distance preference, by A* path cost (1.5).
        ~sigma (float): [m] Gaussian noise on frontier scores of frontier_random (1.0).
        ~mode (str): frontier_random's 'gaussian' (the paper's text) or 'seed_code' (30 % random steps).
        ~p_random (float): seed_code mode's random-step probability (0.3).
        ~predefined/pattern (str): 'circle' or 'seed_code' (the seed code's 28 waypoints);
            ~predefined/{radius, altitudes, n_points}: the circle (unset: chosen from the world).
        ~allow_unknown (bool): paths may cross Unknown Regions (false).
        ~arrival_tolerance (float): [m] (0.3). ~stall_timeout (float): [s] sim (8).
        ~goal_timeout (float): [s] sim (40). ~takeoff_tolerance (float): [m] (0.2).
        ~base_frame (str): 'base_link'. ~frame_id (str): 'world'. ~tf_timeout (float): [s] 0.5.
        ~lockstep (bool): acknowledge on `processed` (true).

    Subscribed Topics:
        region_grid (uav_explorer/RegionGrid).

    Published Topics:
        plan (nav_msgs/Path); goal (geometry_msgs/PoseStamped); replans (uav_explorer/Counter, latched);
        processed (uav_explorer/Processed).

    Services Called:
        plan_path (uav_explorer/PlanPath).
    """

    def __init__(self):
        p = lambda name, default: rospy.get_param('~' + name, default)  # noqa: E731
        self.world = load_world_or_exit()
        self.name = p('strategy', 'frontier_random')
        self.rng = np.random.default_rng(int(p('seed', 0)))
        params = {}
        if self.name in ('frontier', 'frontier_random'):
            params['min_distance'] = float(p('min_distance', 1.5))
        if self.name == 'frontier_random':
            params.update(sigma=float(p('sigma', 1.0)), mode=p('mode', 'gaussian'), p_random=float(p('p_random', 0.3)))
        if self.name == 'predefined':
            params = self.predefined_params(p('predefined', {}) or {})
        try:
            self.strategy = nbv.make_strategy(self.name, self.rng, **params)
        except ValueError as e:
            fatal('strategy: %s' % e)
        self.fallback = nbv.RandomWalk(self.rng)
        self.allow_unknown = bool(p('allow_unknown', False))
        self.arrival = float(p('arrival_tolerance', 0.3))
        self.stall_ns = int(float(p('stall_timeout', 8.0)) * 1e9)
        self.goal_ns = int(float(p('goal_timeout', 40.0)) * 1e9)
        self.takeoff_tol = float(p('takeoff_tolerance', 0.2))
        self.base_frame = p('base_frame', 'base_link')
        self.frame_id = p('frame_id', 'world')
        self.tf_timeout = float(p('tf_timeout', 0.5))
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.plan_pub = rospy.Publisher('plan', Path, queue_size=None, latch=True, tcp_nodelay=True)
        self.goal_pub = rospy.Publisher('goal', PoseStamped, queue_size=None, latch=True)
        self.replans_pub = rospy.Publisher('replans', Counter, queue_size=None, latch=True)
        rospy.wait_for_service('plan_path')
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
                                enabled=bool(p('lockstep', True)))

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
        view = nbv.make_view(status, front, passable, here, origin, res, allow=allow, time=ns * 1e-9)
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
        resp = self.plan_path(start=Point(*pos), goal=Point(*centre), allow_unknown=self.allow_unknown,
                              grid_stamp=msg.header.stamp)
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
