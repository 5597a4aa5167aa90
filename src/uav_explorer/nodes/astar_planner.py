"""The `astar_planner` node: A* on the inflated Region grid, as a service."""
import threading
import time

import rospy

from uav_explorer import astar, conversions
from uav_explorer.msg import RegionGrid
from uav_explorer.srv import PlanPath, PlanPathResponse
from uav_explorer.nodes.common import init_node, read_params
from uav_explorer.params import Param, Spec, positive


PARAMS = Spec('astar_planner', [
    Param('allow_unknown', bool, 'always let paths cross Unknown Regions'),
    Param('grid_timeout', float, '[s] wall time to wait for the Region grid a request names', positive),
    Param('frame_id', str, "the paths' frame"),
])


class AstarPlanner:
    """Answers path requests on the newest (or a given) Region grid.

    A* is 26-connected with the Euclidean step length as cost and the Euclidean distance as
    heuristic (the seed code used search depth), through Free, non-inflated Regions (Unknown too
    when the request or ~allow_unknown says so). The start snaps to the nearest passable Region
    (the quadrotor may hover in an inflated one near a wall); the goal does not.

    ROS Parameters: PARAMS above; the defaults are config/astar_planner.yaml's (README, "Parameters").

    Subscribed Topics:
        region_grid (uav_explorer/RegionGrid).

    Services:
        plan_path (uav_explorer/PlanPath): start, goal → nav_msgs/Path of Region centres; "no
            path" (goal outside the bounds, in an obstacle, walled off) is success false + message.
    """

    def __init__(self):
        P = read_params(PARAMS)
        self.allow_unknown = P['allow_unknown']
        self.timeout = P['grid_timeout']
        self.frame_id = P['frame_id']
        self.grids = {}
        self.newest = None
        self.cond = threading.Condition()
        rospy.Subscriber('region_grid', RegionGrid, self.on_grid, queue_size=None)
        rospy.Service('plan_path', PlanPath, self.on_plan)

    def on_grid(self, msg):
        ns = conversions.stamp_ns(msg.header.stamp)
        with self.cond:
            self.grids[ns] = msg
            self.newest = ns
            for old in sorted(self.grids)[:-8]:
                del self.grids[old]
            self.cond.notify_all()

    def grid_for(self, ns):
        deadline = time.monotonic() + self.timeout
        with self.cond:
            while True:
                if ns == 0 and self.newest is not None:
                    return self.grids[self.newest]
                if ns in self.grids:
                    return self.grids[ns]
                if time.monotonic() > deadline:
                    return None
                self.cond.wait(0.05)

    def on_plan(self, req):
        ns = conversions.stamp_ns(req.grid_stamp)
        msg = self.grid_for(ns)
        if msg is None:
            return PlanPathResponse(success=False, message='no Region grid of stamp %.3f s' % (ns * 1e-9))
        status, _, inflated, origin, res = conversions.region_grid_arrays(msg)
        passable = (status == RegionGrid.FREE) & ~inflated
        allow = (status == RegionGrid.UNKNOWN) if (req.allow_unknown or self.allow_unknown) else None
        start = astar.point_to_region((req.start.x, req.start.y, req.start.z), origin, res)
        goal = astar.point_to_region((req.goal.x, req.goal.y, req.goal.z), origin, res)
        reason = self.refuse_goal(goal, status, inflated, allow)
        if reason:
            return PlanPathResponse(success=False, message=reason)
        snapped = astar.nearest_passable(astar.traversable(passable, allow), start)
        if snapped is None:
            return PlanPathResponse(success=False, message='start %s: no passable Region nearby' % (start,))
        result = astar.astar(passable, snapped, goal, res, allow=allow)
        if not result.ok:
            return PlanPathResponse(success=False, message=result.reason)
        points = astar.path_to_points(result.path, origin, res)
        return PlanPathResponse(success=True, message='%d Regions' % len(points), cost=result.cost,
                                path=conversions.path(conversions.stamp_ns(msg.header.stamp), self.frame_id, points))

    @staticmethod
    def refuse_goal(goal, status, inflated, allow):
        if not all(0 <= g < n for g, n in zip(goal, status.shape)):
            return 'goal Region %s is outside the bounds (grid %s)' % (goal, status.shape)
        if status[goal] == RegionGrid.OCCUPIED:
            return 'goal Region %s is inside an obstacle' % (goal,)
        if inflated[goal]:
            return 'goal Region %s is within the quadrotor radius of an obstacle' % (goal,)
        if status[goal] == RegionGrid.UNKNOWN and allow is None:
            return 'goal Region %s is Unknown and unknown space is not allowed' % (goal,)
        return ''


def main():
    init_node('astar_planner')
    AstarPlanner()
    rospy.spin()
