"""The `laser_to_cloud` component: one LaserScan's ranges to world-frame points, ROS-free.

Each beam is θ_i = angle_min + i·angle_increment in the laser frame (the LaserScan convention, not the
paper's π − θ), placed at its range, then moved to the map frame by the transform map ← scan frame at
the scan's own stamp. Beams that met nothing (+inf, or beyond range_max) are kept as the beam's far end
at range_max with `ret` 0, so a consumer clears free space along them; NaN, -inf, negative and
below-range_min ranges are invalid, skipped and counted.
"""
import numpy as np

from uav_explorer.core import geometry, lidar
from uav_explorer.core.params import Param, Spec, non_negative

PARAMS = Spec('laser_to_cloud', [
    Param('frame_id', str, "the cloud's frame"),
    Param('tf_timeout', float, "[s] wall time to wait for a scan's transform before skipping it (counted)",
          non_negative),
    Param('lockstep', bool, "acknowledge each scan on `processed` (false: runs free, as in replay.launch)"),
])


def scan_problem(n, angle_min, angle_max, angle_increment, range_max):
    """Why a scan of `n` ranges cannot be used (str), or None: no ranges, a non-finite angle increment
    or limits, range_max <= 0, or a number of ranges that is not the number of its angles."""
    if n == 0:
        return 'empty scan'
    if not all(np.isfinite([angle_min, angle_max, angle_increment])) or angle_increment == 0:
        return 'malformed angles (angle_min %g, angle_max %g, angle_increment %g)' % (
            angle_min, angle_max, angle_increment)
    if not range_max > 0:
        return 'range_max %g is not > 0' % range_max
    beams = int(round((angle_max - angle_min) / angle_increment)) + 1
    if beams != n:
        return '%d ranges for %d angles (angle_min %g to angle_max %g by %g)' % (
            n, beams, angle_min, angle_max, angle_increment)
    return None


class ScanToCloud:
    """Converts scans to clouds (vectorised; no per-beam loop). Counts `invalid_beams`."""

    def __init__(self):
        self.invalid_beams = 0
        self._directions = {}

    def directions(self, angle_min, angle_increment, n):
        key = (angle_min, angle_increment, n)
        if key not in self._directions:
            self._directions = {key: lidar.beam_directions(*key)}
        return self._directions[key]

    def convert(self, ranges, angle_min, angle_increment, range_min, range_max, transform):
        """The cloud of one scan.

        Args:
            ranges (np.ndarray): (n,) float64 [m] (a LaserScan's float32 ranges, widened).
            angle_min, angle_increment, range_min, range_max (float): as in the LaserScan.
            transform (np.ndarray): (4, 4) map ← scan frame at the scan's stamp.

        Returns:
            (points (N, 3) float64 [m] in the map frame, returned (N,) bool: a hit, not a clear beam),
            and ``new_invalid`` (int): the invalid beams of this scan.
        """
        hit, no_return, invalid = lidar.classify(ranges, range_min, range_max)
        bad = int(invalid.sum())
        self.invalid_beams += bad
        keep = hit | no_return
        r = np.where(hit, ranges, range_max)[keep]
        local = self.directions(angle_min, angle_increment, len(ranges))[keep] * r[:, None]
        return geometry.apply(transform, local), hit[keep], bad
