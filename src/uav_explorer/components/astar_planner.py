"""The `astar_planner` component: a path request answered on one Region grid, ROS-free.

A* is 26-connected with the Euclidean step length as cost and the Euclidean distance as heuristic
(the seed code used search depth), through Free, non-inflated Regions (Unknown too when the request or
~allow_unknown says so). The goal is refused when it is outside the bounds, in an obstacle, inflated or
Unknown without leave; the start snaps to the nearest passable Region (the quadrotor may hover in an
inflated one near a wall); the goal does not.
"""
import collections

from uav_explorer.core.params import Param, Spec, positive
from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN
from uav_explorer.planning import astar

PARAMS = Spec('astar_planner', [
    Param('allow_unknown', bool, 'always let paths cross Unknown Regions'),
    Param('grid_timeout', float, '[s] wall time to wait for the Region grid a request names', positive),
    Param('frame_id', str, "the paths' frame"),
])

#: A path service's answer: success, message (why not, or how many Regions), points (N, 3) [m] of
#: Region centres from start to goal (None without a path), cost [m].
Answer = collections.namedtuple('Answer', 'success message points cost')


def refuse_goal(goal, status, inflated, allow):
    """Why a goal Region cannot be planned to ('' if it can)."""
    if not all(0 <= g < n for g, n in zip(goal, status.shape)):
        return 'goal Region %s is outside the bounds (grid %s)' % (goal, status.shape)
    if status[goal] == OCCUPIED:
        return 'goal Region %s is inside an obstacle' % (goal,)
    if inflated[goal]:
        return 'goal Region %s is within the quadrotor radius of an obstacle' % (goal,)
    if status[goal] == UNKNOWN and allow is None:
        return 'goal Region %s is Unknown and unknown space is not allowed' % (goal,)
    return ''


def plan(start, goal, allow_unknown, status, inflated, origin, res):
    """The path from a start to a goal point [m] on a Region grid (status, inflated, origin, res).

    Returns:
        Answer.
    """
    passable = (status == FREE) & ~inflated
    allow = (status == UNKNOWN) if allow_unknown else None
    s = astar.point_to_region(start, origin, res)
    g = astar.point_to_region(goal, origin, res)
    reason = refuse_goal(g, status, inflated, allow)
    if reason:
        return Answer(False, reason, None, 0.0)
    snapped = astar.nearest_passable(astar.traversable(passable, allow), s)
    if snapped is None:
        return Answer(False, 'start %s: no passable Region nearby' % (s,), None, 0.0)
    result = astar.astar(passable, snapped, g, res, allow=allow)
    if not result.ok:
        return Answer(False, result.reason, None, 0.0)
    points = astar.path_to_points(result.path, origin, res)
    return Answer(True, '%d Regions' % len(points), points, result.cost)
