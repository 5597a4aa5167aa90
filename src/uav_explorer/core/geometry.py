"""Rigid transforms (4x4 arrays), rotations and simple triangle meshes. numpy only, ROS-free.

Quaternions are (x, y, z, w) as in geometry_msgs and pybullet.
"""
import math

import numpy as np


def step_length(a, b):
    """|b - a| [m] of two 3-vectors, in plain IEEE double arithmetic: sqrt(dx² + dy² + dz²), summed
    left to right.

    numpy's ``norm`` of a 3-vector is a BLAS dot product, and which kernel OpenBLAS runs depends on the
    CPU (AVX-512 kernels differ from AVX2 ones by an ulp in about 1 case in 10), so a trial's path
    length summed from 57 000 of them could end in another last digit on another CPU. Python floats
    have one rounding per operation on every machine. On an AVX2 machine it equals numpy's value.
    """
    dx, dy, dz = float(b[0]) - float(a[0]), float(b[1]) - float(a[1]), float(b[2]) - float(a[2])
    return math.sqrt(dx * dx + dy * dy + dz * dz)


def rpy_to_matrix(rpy):
    """Rotation matrix of fixed-axis roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)), as URDF/tf.

    Args:
        rpy (array-like): (3,) [rad].

    Returns:
        np.ndarray: (3, 3).
    """
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def quaternion_to_matrix(q):
    """Args: q (array-like): (4,) x, y, z, w (need not be unit). Returns: np.ndarray (3, 3)."""
    x, y, z, w = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_to_quaternion(m):
    """Args: m (array-like): (3, 3) rotation. Returns: np.ndarray (4,) x, y, z, w with w >= 0."""
    m = np.asarray(m, dtype=np.float64)
    t = np.trace(m)
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        q = [0.0, 0.0, 0.0, (m[k, j] - m[j, k]) / s]
        q[i] = 0.25 * s
        q[j] = (m[j, i] + m[i, j]) / s
        q[k] = (m[k, i] + m[i, k]) / s
    q = np.array(q)
    return q if q[3] >= 0 else -q


def transform(translation, quaternion=(0, 0, 0, 1)):
    """A 4x4 homogeneous transform from a translation (3,) [m] and a quaternion (x, y, z, w)."""
    t = np.eye(4)
    t[:3, :3] = quaternion_to_matrix(quaternion)
    t[:3, 3] = translation
    return t


def apply(t, points):
    """Applies a 4x4 transform to points.

    Args:
        t (np.ndarray): (4, 4).
        points (np.ndarray): (N, 3) [m].

    Returns:
        np.ndarray: (N, 3) float64.
    """
    points = np.asarray(points, dtype=np.float64)
    return points @ t[:3, :3].T + t[:3, 3]


def yaw_of(q):
    """Yaw [rad] of a quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def read_obj(path):
    """Reads the vertices and faces of a Wavefront OBJ file (polygons fanned into triangles).

    Returns:
        (np.ndarray (N, 3) float64, np.ndarray (M, 3) int32).

    Raises:
        ValueError: no vertices or faces, or a face refers to a missing vertex.
    """
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            if line.startswith('v '):
                vertices.append([float(x) for x in line.split()[1:4]])
            elif line.startswith('f '):
                idx = [int(tok.split('/')[0]) for tok in line.split()[1:]]
                idx = [i - 1 if i > 0 else len(vertices) + i for i in idx]
                faces.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
    v, f = np.array(vertices, dtype=np.float64), np.array(faces, dtype=np.int32)
    if v.ndim != 2 or len(v) == 0 or len(f) == 0:
        raise ValueError('no vertices or faces')
    if f.min() < 0 or f.max() >= len(v):
        raise ValueError('a face refers to a vertex that does not exist')
    return v, f


def box_mesh(size):
    """A box centred on the origin. Args: size (3,) [m]. Returns: (vertices (8, 3), faces (12, 3))."""
    h = np.asarray(size, dtype=np.float64) / 2
    v = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    f = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    return v, np.array(f, dtype=np.int32)


def cylinder_mesh(radius, height, segments=48):
    """A z-axis cylinder centred on the origin, with caps. Returns: (vertices, faces)."""
    a = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    ring = np.stack([radius * np.cos(a), radius * np.sin(a)], axis=1)
    bottom = np.hstack([ring, np.full((segments, 1), -height / 2)])
    top = np.hstack([ring, np.full((segments, 1), height / 2)])
    v = np.vstack([bottom, top, [[0, 0, -height / 2], [0, 0, height / 2]]])
    i = np.arange(segments)
    j = (i + 1) % segments
    cb, ct = 2 * segments, 2 * segments + 1
    sides = np.vstack([np.stack([i, j, j + segments], 1), np.stack([i, j + segments, i + segments], 1)])
    caps = np.vstack([np.stack([np.full(segments, cb), j, i], 1),
                      np.stack([np.full(segments, ct), i + segments, j + segments], 1)])
    return v, np.vstack([sides, caps]).astype(np.int32)


def sphere_mesh(radius, subdivisions=3):
    """An icosphere centred on the origin. Returns: (vertices, faces)."""
    p = (1 + 5 ** 0.5) / 2
    v = [[-1, p, 0], [1, p, 0], [-1, -p, 0], [1, -p, 0], [0, -1, p], [0, 1, p], [0, -1, -p], [0, 1, -p],
         [p, 0, -1], [p, 0, 1], [-p, 0, -1], [-p, 0, 1]]
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
         [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
         [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    v = [np.array(x, dtype=np.float64) / np.linalg.norm(x) for x in v]
    for _ in range(subdivisions):
        mid = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                m = v[a] + v[b]
                v.append(m / np.linalg.norm(m))
                mid[key] = len(v) - 1
            return mid[key]
        nf = []
        for a, b, c in f:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            nf += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        f = nf
    return np.array(v) * radius, np.array(f, dtype=np.int32)
