"""geometry's rotations agree with scipy.spatial.transform.Rotation (kept hand-written: they sit on
paths that feed the map, where scipy differs in the last bits and is 3-9x slower per call,
bench/library_swaps.py)."""
import numpy as np
from scipy.spatial.transform import Rotation

from uav_explorer import geometry


def test_rotations_match_scipy():
    rng = np.random.default_rng(5)
    qs = rng.normal(size=(500, 4))
    np.testing.assert_allclose([geometry.quaternion_to_matrix(q) for q in qs], Rotation.from_quat(qs).as_matrix(),
                               rtol=0, atol=1e-14)
    unit = qs / np.linalg.norm(qs, axis=1, keepdims=True)
    np.testing.assert_allclose([geometry.yaw_of(q) for q in unit], Rotation.from_quat(unit).as_euler('ZYX')[:, 0],
                               rtol=0, atol=1e-12)
    rpy = rng.uniform(-3, 3, size=(500, 3))
    np.testing.assert_allclose([geometry.rpy_to_matrix(r) for r in rpy], Rotation.from_euler('xyz', rpy).as_matrix(),
                               rtol=0, atol=1e-14)
    m = Rotation.from_quat(qs).as_matrix()
    back = np.array([geometry.matrix_to_quaternion(x) for x in m])
    expect = Rotation.from_matrix(m).as_quat()
    expect *= np.sign(expect[:, 3:4])  # ours has w >= 0
    np.testing.assert_allclose(back, expect, rtol=0, atol=1e-12)
