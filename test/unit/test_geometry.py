"""geometry's rotations agree with scipy.spatial.transform.Rotation (kept hand-written: they sit on
paths that feed the map, where scipy differs in the last bits and is 3-9x slower per call,
bench/library_swaps.py)."""
import math

import numpy as np
from scipy.spatial.transform import Rotation

from uav_explorer.core import geometry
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


def test_step_length_is_plain_double_arithmetic_not_blas(monkeypatch):
    # the monitor's path length: a BLAS kernel that depends on the CPU must not decide its last digit
    def no_blas(*a, **k):
        raise AssertionError('went through numpy')
    monkeypatch.setattr(np.linalg, 'norm', no_blas)
    monkeypatch.setattr(np, 'dot', no_blas)
    assert geometry.step_length(np.array([1.0, 2.0, 3.0]), np.array([4.0, 6.0, 15.0])) == 13.0
    a, b = np.array([0.1, 0.2, 0.3]), np.array([0.4, -0.5, 0.6000000000000001])
    dx, dy, dz = 0.4 - 0.1, -0.5 - 0.2, 0.6000000000000001 - 0.3
    assert geometry.step_length(a, b) == math.sqrt(dx * dx + dy * dy + dz * dz)   # left to right, one rounding each
