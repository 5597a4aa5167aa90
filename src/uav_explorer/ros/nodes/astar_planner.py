"""The `astar_planner` node: A* on the inflated Region grid, as a service."""
import threading
import time

import rospy

from uav_explorer.components import astar_planner as component
from uav_explorer.components.astar_planner import PARAMS
from uav_explorer.msg import RegionGrid
from uav_explorer.ros import conversions
from uav_explorer.ros.common import init_node, read_params
from uav_explorer.ros.door import Door, grid_numbers
from uav_explorer.srv import PlanPath, PlanPathResponse


class AstarPlanner:
    """Answers path requests on the newest (or a given) Region grid.

    The chain that answers a request (refuse the goal, snap the start, A*) is
    uav_explorer.components.astar_planner.plan.

    ROS Parameters: uav_explorer.components.astar_planner.PARAMS; the defaults are
        config/astar_planner.yaml's (docs/nodes.md).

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
        self.door = Door()
        rospy.Subscriber('region_grid', RegionGrid, self.on_grid, queue_size=None)
        rospy.Service('plan_path', PlanPath, self.on_plan)

    def on_grid(self, msg):
        if not self.door.admit(msg, 'region_grid', 'occupancy_grid', msg.header.stamp, grid_numbers(msg)):
            return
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
        answer = component.plan((req.start.x, req.start.y, req.start.z), (req.goal.x, req.goal.y, req.goal.z),
                                req.allow_unknown or self.allow_unknown, status, inflated, origin, res)
        if not answer.success:
            return PlanPathResponse(success=False, message=answer.message)
        return PlanPathResponse(success=True, message=answer.message, cost=answer.cost,
                                path=conversions.path(conversions.stamp_ns(msg.header.stamp), self.frame_id,
                                                      answer.points))


def main():
    init_node('astar_planner')
    AstarPlanner()
    rospy.spin()
