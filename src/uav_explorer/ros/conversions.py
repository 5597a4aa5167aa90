"""The one boundary between ROS messages and numpy. Needs no master.

PointCloud2 ↔ (N, 3) arrays go through np.frombuffer / tobytes, never per-point loops.
Stamps travel as integer nanoseconds so the lock-step comparisons are exact.
"""

import numpy as np
import rospy
from rospy.numpy_msg import numpy_msg
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion, Transform, TransformStamped, Vector3
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import LaserScan, PointCloud2, PointField
from std_msgs.msg import Header

from uav_explorer.core import geometry, messages

#: The cloud laser_to_cloud publishes: x, y, z in the map frame, and `ret` = 1 for a beam that
#: returned (a hit) or 0 for one that did not (the point is then the beam's far end at range_max,
#: a direction along which mapping clears free space).
CLOUD_FIELDS = [PointField('x', 0, PointField.FLOAT32, 1), PointField('y', 4, PointField.FLOAT32, 1),
                PointField('z', 8, PointField.FLOAT32, 1), PointField('ret', 12, PointField.FLOAT32, 1)]
_DTYPES = {PointField.INT8: 'i1', PointField.UINT8: 'u1', PointField.INT16: 'i2', PointField.UINT16: 'u2',
           PointField.INT32: 'i4', PointField.UINT32: 'u4', PointField.FLOAT32: 'f4', PointField.FLOAT64: 'f8'}

#: the orientation of a plan's poses when its goal has no yaw (keep the yaw): exactly the identity
NO_YAW = messages.NO_YAW


def stamp_ns(stamp):
    """int: a rospy.Time as nanoseconds."""
    return stamp.secs * 1000000000 + stamp.nsecs


def to_stamp(ns):
    """rospy.Time from nanoseconds (exact)."""
    return rospy.Time(int(ns) // 1000000000, int(ns) % 1000000000)


def header(ns, frame_id):
    return Header(stamp=to_stamp(ns), frame_id=frame_id)


def matrix_to_transform(t):
    """geometry_msgs/Transform of a (4, 4) array."""
    q = geometry.matrix_to_quaternion(t[:3, :3])
    return Transform(translation=Vector3(*t[:3, 3]), rotation=Quaternion(*q))


def transform_to_matrix(tf):
    """(4, 4) array of a geometry_msgs/Transform or TransformStamped."""
    if isinstance(tf, TransformStamped):
        tf = tf.transform
    r, p = tf.rotation, tf.translation
    return geometry.transform((p.x, p.y, p.z), (r.x, r.y, r.z, r.w))


def transform_stamped(t, ns, parent, child):
    return TransformStamped(header=header(ns, parent), child_frame_id=child, transform=matrix_to_transform(t))


def pose_msg(position, quaternion=(0, 0, 0, 1)):
    return Pose(position=Point(*position), orientation=Quaternion(*quaternion))


def odometry(ns, position, quaternion, linear, angular, frame_id='world', child_frame_id='base_link'):
    """nav_msgs/Odometry; the twist is expressed in child_frame_id as the message defines.

    Args:
        linear, angular (np.ndarray): (3,) world-frame velocities [m/s], [rad/s].
    """
    msg = Odometry(header=header(ns, frame_id), child_frame_id=child_frame_id)
    msg.pose.pose = pose_msg(position, quaternion)
    msg.twist.twist.linear = Vector3(*messages.body_twist(quaternion, linear))
    msg.twist.twist.angular = Vector3(*messages.body_twist(quaternion, angular))
    return msg


def odometry_position(msg):
    """(3,) position [m] of a nav_msgs/Odometry."""
    p = msg.pose.pose.position
    return np.array([p.x, p.y, p.z])


def odometry_world_velocity(msg):
    """(3,) linear velocity [m/s] of a nav_msgs/Odometry in its header's frame (the twist rotated out of
    child_frame_id by the pose's orientation)."""
    q, v = msg.pose.pose.orientation, msg.twist.twist.linear
    return messages.world_velocity((q.x, q.y, q.z, q.w), (v.x, v.y, v.z))


def odometry_yaw(msg):
    q = msg.pose.pose.orientation
    return float(geometry.yaw_of((q.x, q.y, q.z, q.w)))


#: LaserScan whose ranges and intensities deserialise straight into float32 numpy arrays
#: (rospy.numpy_msg), for subscribers: no Python float per beam. (Its serialise calls numpy's removed
#: ``tostring``, so publishers keep the plain class.)
NumpyLaserScan = numpy_msg(LaserScan)


def laser_scan(ns, frame_id, ranges, angle_min, angle_increment, range_min, range_max, scan_time):
    """sensor_msgs/LaserScan of one sweep taken at a single instant (time_increment 0)."""
    return LaserScan(header=header(ns, frame_id), angle_min=angle_min,
                     angle_max=angle_min + angle_increment * (len(ranges) - 1), angle_increment=angle_increment,
                     time_increment=0.0, scan_time=scan_time, range_min=range_min, range_max=range_max,
                     ranges=np.asarray(ranges, dtype=np.float32).tolist(), intensities=[])


def scan_ranges(msg):
    """(n,) float64 ranges of a LaserScan."""
    return np.asarray(msg.ranges, dtype=np.float64)


def scan_problem(msg):
    """Why a LaserScan cannot be used (str), or None: no ranges, a non-finite angle increment or
    limits, range_max <= 0, or a number of ranges that is not the number of its angles (angle_min to
    angle_max in steps of angle_increment)."""
    n = len(msg.ranges)
    if n == 0:
        return 'empty scan'
    if not all(np.isfinite([msg.angle_min, msg.angle_max, msg.angle_increment])) or msg.angle_increment == 0:
        return 'malformed angles (angle_min %g, angle_max %g, angle_increment %g)' % (
            msg.angle_min, msg.angle_max, msg.angle_increment)
    if not msg.range_max > 0:
        return 'range_max %g is not > 0' % msg.range_max
    beams = int(round((msg.angle_max - msg.angle_min) / msg.angle_increment)) + 1
    if beams != n:
        return '%d ranges for %d angles (angle_min %g to angle_max %g by %g)' % (
            n, beams, msg.angle_min, msg.angle_max, msg.angle_increment)
    return None


def cloud(ns, frame_id, points, returned):
    """PointCloud2 with CLOUD_FIELDS.

    Args:
        points (np.ndarray): (N, 3) [m].
        returned (np.ndarray): (N,) bool, True for hits.
    """
    data = np.empty((len(points), 4), dtype='<f4')
    data[:, :3] = points
    data[:, 3] = returned
    return PointCloud2(header=header(ns, frame_id), height=1, width=len(points), fields=CLOUD_FIELDS,
                       is_bigendian=False, point_step=16, row_step=16 * len(points), data=data.tobytes(),
                       is_dense=True)


def cloud_arrays(msg):
    """Points of a PointCloud2 with x, y, z (any layout) and, if present, the `ret` field.

    Returns:
        (points (N, 3) float64, returned (N,) bool): returned is all True without a `ret` field
        (an ordinary cloud of hits, as a real octomap_server would get).

    Raises:
        ValueError: no x/y/z fields, a field of an unknown datatype, or a data size that does not
            match the header.
    """
    n = msg.width * msg.height
    if len(msg.data) < n * msg.point_step:
        raise ValueError('cloud data holds %d bytes, its header promises %d' % (len(msg.data), n * msg.point_step))
    fields = {f.name: f for f in msg.fields}
    if not all(k in fields for k in 'xyz'):
        raise ValueError('cloud has no x, y, z fields (has %s)' % ', '.join(sorted(fields)))
    order = '>' if msg.is_bigendian else '<'
    names = [k for k in ('x', 'y', 'z', 'ret') if k in fields]
    for k in names:
        if fields[k].datatype not in _DTYPES:
            raise ValueError('cloud field %s has datatype %r, not a sensor_msgs/PointField type (1 to 8)'
                             % (k, fields[k].datatype))
    dtype = np.dtype({'names': names, 'formats': [order + _DTYPES[fields[k].datatype] for k in names],
                      'offsets': [fields[k].offset for k in names], 'itemsize': msg.point_step})
    rows = np.frombuffer(msg.data, dtype=dtype, count=n)
    points = np.stack([rows['x'], rows['y'], rows['z']], axis=1).astype(np.float64)
    returned = rows['ret'] > 0.5 if 'ret' in names else np.ones(n, dtype=bool)
    return points, returned


def path(ns, frame_id, points, quaternion=NO_YAW):
    """nav_msgs/Path through (N, 3) points [m], every pose with `quaternion` (see goal_yaw_quaternion)."""
    h = header(ns, frame_id)
    return Path(header=h, poses=[PoseStamped(header=h, pose=pose_msg(p, quaternion)) for p in points])


goal_yaw_quaternion = messages.goal_yaw_quaternion


def plan_yaw(msg):
    """The goal yaw [rad] a nav_msgs/Path plan carries in its last pose, or None (keep the yaw)."""
    if not msg.poses:
        return None
    q = msg.poses[-1].pose.orientation
    return messages.plan_yaw((q.x, q.y, q.z, q.w))


def path_points(msg):
    """(N, 3) points of a nav_msgs/Path."""
    return np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in msg.poses],
                    dtype=np.float64).reshape(-1, 3)


def region_grid_arrays(msg):
    """The arrays of a uav_explorer/RegionGrid.

    Returns:
        (status, frontier, inflated, origin, res): (nx, ny, nz) uint8 status (UNKNOWN 0, FREE 1,
        OCCUPIED 2), bool frontier and inflated flags, origin (3,) [m], Region edge [m].

    Raises:
        ValueError: data does not hold nx * ny * nz entries.
    """
    shape = (msg.nx, msg.ny, msg.nz)
    data = np.frombuffer(bytes(msg.data), dtype=np.uint8)
    if data.size != shape[0] * shape[1] * shape[2]:
        raise ValueError('RegionGrid holds %d entries for a %s grid' % (data.size, shape))
    data = data.reshape(shape)
    origin = np.array([msg.origin.x, msg.origin.y, msg.origin.z])
    return (data & msg.STATUS_MASK, (data & msg.FRONTIER) > 0, (data & msg.INFLATED) > 0, origin,
            float(msg.resolution))
