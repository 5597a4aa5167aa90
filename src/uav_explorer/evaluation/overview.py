"""A picture of one trial (the paper's Fig. 7, and more): ``overview.png`` in the trial directory.

ROS-free (numpy, scipy, matplotlib's Agg backend). Three panels: the map seen from above and from the
side, its occupied voxels coloured by height, with the flown trail and the true outlines of the
targets; and the trial's coverage curves over sim time.
"""
import io
import logging

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.spatial import ConvexHull, QhullError  # noqa: E402

LOG = logging.getLogger(__name__)

#: coverage.csv columns drawn in the curve panel, with their labels
CURVES = (('mesh_coverage', 'mesh coverage (Regions)'), ('target_completeness', 'target completeness'),
          ('surface_completeness', 'surface completeness'))
#: at most this many voxels are drawn per view (a random, seeded subset beyond it)
MAX_POINTS = 60000
#: [m] voxels this close to the floor are not drawn (as octomap_server's occupancy_min_z), nor, in the
#: side view, those this close to the walls across it
FLOOR, WALL = 0.1, 0.3


def outline(points):
    """(K, 2) closed convex outline of 2-D points, or None if they span no area."""
    points = np.unique(np.asarray(points, dtype=np.float64).reshape(-1, 2), axis=0)
    if len(points) < 3:
        return None
    try:
        hull = ConvexHull(points)
    except QhullError:
        return None
    ring = points[hull.vertices]
    return np.vstack([ring, ring[:1]])


def render(world, occupied, trail, rows, title=''):
    """The overview as PNG bytes.

    Args:
        world (uav_explorer.core.world.World): bounds and the targets' true surfaces.
        occupied (np.ndarray): (N, 3) occupied voxel centres of the final map [m].
        trail (np.ndarray): (M, 3) positions of the quadrotor over the trial [m].
        rows (list of dict): coverage.csv rows (``t`` and the CURVES columns).
        title (str): the figure's title (world, strategy, seed).

    Returns:
        bytes: a PNG image.
    """
    occupied = np.asarray(occupied, dtype=np.float64).reshape(-1, 3)
    trail = np.asarray(trail, dtype=np.float64).reshape(-1, 3)
    lo, hi = np.asarray(world.bounds_min, float), np.asarray(world.bounds_max, float)
    shown = occupied
    if len(shown) > MAX_POINTS:
        shown = shown[np.random.default_rng(0).choice(len(shown), MAX_POINTS, replace=False)]
    fig = plt.figure(figsize=(15, 5.2), dpi=100)
    grid = fig.add_gridspec(1, 3, width_ratios=[1, 1, 1.1])
    colours = matplotlib.colormaps['turbo']
    views = (('top view (x, y), floor hidden', (0, 1), 'y [m]'),
             ('side view (x, z), floor and the walls across the view hidden', (0, 2), 'z [m]'))
    for k, (name, (a, b), ylabel) in enumerate(views):
        ax = fig.add_subplot(grid[0, k])
        keep = shown[:, 2] >= lo[2] + FLOOR
        if b == 2:  # the walls along x would hide everything in the room
            keep &= (shown[:, 1] > lo[1] + WALL) & (shown[:, 1] < hi[1] - WALL)
        view = shown[keep]
        if len(view):
            # draw low voxels first, so the top view shows each column's highest voxel on top
            order = np.argsort(view[:, 2]) if b == 1 else np.argsort(-view[:, 1])
            ax.scatter(view[order, a], view[order, b], c=view[order, 2], cmap=colours, vmin=lo[2],
                       vmax=hi[2], s=1.5, marker='s', linewidths=0)
        if len(trail):
            ax.plot(trail[:, a], trail[:, b], color='k', lw=0.7, alpha=0.8, label='trail')
            ax.plot(trail[:1, a], trail[:1, b], 'o', color='k', ms=4)
        for s in world.surfaces():
            if s.target:
                ring = outline(s.vertices[:, [a, b]])
                if ring is not None:
                    ax.plot(ring[:, 0], ring[:, 1], color='magenta', lw=1.5)
        ax.set_xlim(lo[a], hi[a])
        ax.set_ylim(lo[b], hi[b])
        ax.set_aspect('equal')
        ax.set_title(name, fontsize=9)
        ax.set_xlabel('x [m]')
        ax.set_ylabel(ylabel)
    ax = fig.add_subplot(grid[0, 2])
    t = np.array([r['t'] for r in rows], dtype=np.float64)
    for key, label in CURVES:
        v = np.array([np.nan if r.get(key) is None else r[key] for r in rows], dtype=np.float64)
        if len(t) and np.isfinite(v).any():
            ax.plot(t, 100.0 * v, label=label)
    ax.set_xlabel('sim time [s]')
    ax.set_ylabel('[%]')
    ax.set_ylim(0, 101)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc='lower right', fontsize=9)
    ax.set_title('coverage over time', fontsize=10)
    fig.suptitle(title + ('; ' if title else '') + 'voxels coloured by height, targets magenta, trail black')
    fig.tight_layout()
    buff = io.BytesIO()
    fig.savefig(buff, format='png')
    plt.close(fig)
    return buff.getvalue()
