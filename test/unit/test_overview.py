"""overview.png: a picture of a trial that shows the map, the trail, the targets and the curves."""
import io

import matplotlib.image
import numpy as np

from uav_explorer.evaluation import overview
from uav_explorer.core.world import load_world


def test_the_overview_shows_map_trail_targets_and_curves():
    world = load_world('single_target')
    rng = np.random.default_rng(0)
    walls = np.column_stack([rng.uniform(0, 10, 3000), np.full(3000, 0.05), rng.uniform(0, 2.5, 3000)])
    trail = np.column_stack([np.linspace(2, 8, 200), np.linspace(2, 3, 200), np.full(200, 2.0)])
    rows = [{'t': t, 'mesh_coverage': t / 600, 'target_completeness': t / 700, 'surface_completeness': None}
            for t in np.arange(0.25, 60, 0.25)]
    png = overview.render(world, walls, trail, rows, 'single_target, frontier_random, seed 0')
    assert png[:8] == b'\x89PNG\r\n\x1a\n'
    img = matplotlib.image.imread(io.BytesIO(png))[:, :, :3]
    assert img.shape[0] > 400 and img.shape[1] > 1200
    colours = np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 50                                        # not blank: a map in many hues
    magenta = (img[:, :, 0] > 0.9) & (img[:, :, 1] < 0.1) & (img[:, :, 2] > 0.9)
    assert magenta.sum() > 50                                       # the duck's outline is drawn


def test_an_empty_map_still_gives_a_picture():
    png = overview.render(load_world('single_target'), np.zeros((0, 3)), np.zeros((0, 3)), [], '')
    assert png[:4] == b'\x89PNG'


def test_outline_of_degenerate_points_is_none():
    assert overview.outline(np.zeros((5, 2))) is None
    ring = overview.outline([[0, 0], [1, 0], [0, 1], [0.2, 0.2]])
    assert len(ring) == 4 and np.array_equal(ring[0], ring[-1])
