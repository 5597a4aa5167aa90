"""What octomap_server shows of a map, without ROS: height colours and the 2-D projection.

numpy and matplotlib.colors. Colours follow octomap_server's heightMapColor (hue by height, colour
factor 0.8: full saturation and value, the hue running from 0.8 at the bottom to 0 at the top).
"""
import matplotlib.colors
import numpy as np


def height_colors(z, z_min, z_max, color_factor=0.8):
    """RGB colours by height, as octomap_server's height map.

    Args:
        z (np.ndarray): (N,) heights [m].
        z_min, z_max (float): the colour scale's range [m].

    Returns:
        np.ndarray: (N, 3) float in [0, 1].
    """
    span = max(z_max - z_min, 1e-9)
    hue = (1.0 - np.clip((np.asarray(z, dtype=np.float64) - z_min) / span, 0.0, 1.0)) * color_factor
    ones = np.ones_like(hue)
    return matplotlib.colors.hsv_to_rgb(np.stack([hue, ones, ones], axis=-1)).reshape(-1, 3)


def project(occupied, free, lo, hi, res, z_min=-np.inf, z_max=np.inf):
    """The 2-D projected map of octomap_server: a column is occupied if any occupied voxel in
    [z_min, z_max] lies in it, free if only free voxels do, unknown otherwise.

    Args:
        occupied, free (np.ndarray): (N, 3), (M, 3) voxel centres [m].
        lo, hi (array-like): (2,) x-y extent [m].
        res (float): cell size [m].

    Returns:
        np.ndarray: (ny, nx) int8 in nav_msgs/OccupancyGrid convention (row-major from lo,
        100 occupied, 0 free, -1 unknown).
    """
    lo, hi = np.asarray(lo[:2], dtype=np.float64), np.asarray(hi[:2], dtype=np.float64)
    nx, ny = (np.ceil((hi - lo) / res - 1e-9)).astype(int)
    grid = np.full((ny, nx), -1, dtype=np.int8)
    for pts, value in ((free, 0), (occupied, 100)):
        if len(pts) == 0:
            continue
        pts = pts[(pts[:, 2] >= z_min) & (pts[:, 2] <= z_max)]
        ij = np.floor((pts[:, :2] - lo) / res).astype(int)
        ok = (ij[:, 0] >= 0) & (ij[:, 0] < nx) & (ij[:, 1] >= 0) & (ij[:, 1] < ny)
        grid[ij[ok, 1], ij[ok, 0]] = value
    return grid
