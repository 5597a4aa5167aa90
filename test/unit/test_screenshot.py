"""The screenshot analysis on synthetic images: grey is never coloured, a coloured block counts as
its share of the region, rviz's render area is found by its background."""
import colorsys

import cv2
import numpy as np
import pytest

from uav_explorer.mapping import mapviz

from uav_explorer.ros import screenshot
def rviz_like(h=80, w=120, panel=30):
    """A light panel on the left, rviz's dark background elsewhere, a grey grid line."""
    img = np.full((h, w, 3), screenshot.RVIZ_BACKGROUND, np.uint8)
    img[:, :panel] = (239, 239, 239)
    img[40, panel:] = (160, 160, 164)
    return img


def test_greys_are_not_coloured():
    for level in (0, 48, 128, 160, 255):
        assert screenshot.coloured_fraction(np.full((10, 10, 3), level, np.uint8)) == 0.0
    assert screenshot.coloured_fraction(rviz_like()) == 0.0


def test_a_coloured_block_counts_as_its_share():
    img = rviz_like()
    img[10:20, 40:60] = (255, 0, 0)
    assert screenshot.coloured_fraction(img) == pytest.approx(200 / (80 * 120))
    assert screenshot.coloured_fraction(img, (40, 10, 60, 20)) == 1.0
    assert screenshot.coloured_fraction(img, (30, 0, 120, 80)) == pytest.approx(200 / (90 * 80))
    assert screenshot.coloured_fraction(img, (60, 20, 120, 80)) == 0.0


def test_thresholds_separate_dark_and_pale_colours():
    dark_red = np.full((4, 4, 3), (40, 0, 0), np.uint8)       # value 0.16
    pale_blue = np.full((4, 4, 3), (200, 200, 240), np.uint8)  # saturation 0.17
    assert screenshot.coloured_fraction(dark_red) == 0.0
    assert screenshot.coloured_fraction(pale_blue) == 0.0
    assert screenshot.coloured_fraction(dark_red, min_value=0.1) == 1.0


def test_hsv_matches_colorsys():
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, size=(500, 3), dtype=np.uint8)
    h, s, v = screenshot.hsv(rgb)
    expected = np.array([colorsys.rgb_to_hsv(*(c / 255.0)) for c in rgb])
    np.testing.assert_allclose(np.c_[h, s, v], expected, atol=1e-12)


def test_the_height_rainbow_spreads_over_hues_and_one_colour_does_not():
    z = np.linspace(0, 2.5, 100)
    rainbow = (mapviz.height_colors(z, 0, 2.5) * 255).round().astype(np.uint8).reshape(1, -1, 3)
    shares = screenshot.hue_shares(rainbow)
    assert shares.sum() == pytest.approx(screenshot.coloured_fraction(rainbow))
    assert (shares > 0.1).sum() >= 5
    orange = np.full((5, 5, 3), (255, 128, 0), np.uint8)
    assert (screenshot.hue_shares(orange) > 0).sum() == 1


def test_the_render_area_is_where_the_background_is():
    img = rviz_like()
    img[0:8] = (239, 239, 239)  # a menu bar
    img[15:25, 50:70] = (0, 200, 0)
    assert screenshot.background_region(img) == (30, 8, 120, 80)
    assert screenshot.background_region(np.zeros((50, 50, 3), np.uint8)) is None


def test_png_files_are_read_as_rgb(tmp_path):
    img = rviz_like()
    img[0:5, 40:45] = (255, 0, 0)
    path = tmp_path / 'shot.png'
    assert cv2.imwrite(str(path), img[:, :, ::-1])
    np.testing.assert_array_equal(screenshot.load_rgb(path), img)
    assert screenshot.coloured_fraction(str(path)) == pytest.approx(25 / img[..., 0].size)
    with pytest.raises(ValueError):
        screenshot.load_rgb(tmp_path / 'missing.png')
    with pytest.raises(ValueError):
        screenshot.coloured_fraction(img, (100, 0, 200, 10))


def test_changes_between_screenshots_are_counted_in_the_region():
    before = rviz_like()
    after = before.copy()
    after[50:60, 100:110] = (255, 0, 0)
    after[0:10, 0:10] = (235, 235, 235)  # panel noise below tol
    assert screenshot.changed_fraction(before, before) == 0.0
    assert screenshot.changed_fraction(before, after) == pytest.approx(100 / (80 * 120))
    assert screenshot.changed_fraction(before, after, (30, 0, 90, 80)) == 0.0
    with pytest.raises(ValueError):
        screenshot.changed_fraction(before, after[:40])
