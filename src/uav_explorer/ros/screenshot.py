"""What a screenshot of rviz shows, without ROS: where the render area is and how much of it is coloured.

numpy only (OpenCV just reads the file). rviz draws its background and grid in grey; the map's
height colours, frontiers and the trail are saturated, so "coloured" means far from grey in HSV.
Images are (H, W, 3) uint8 RGB arrays or paths to image files; a region is a pixel box
(x0, y0, x1, y1) with exclusive ends.
"""
import matplotlib.colors
import numpy as np

#: rviz's default "Background Color" (48; 48; 48), as in every config of rviz/.
RVIZ_BACKGROUND = (48, 48, 48)


def load_rgb(image):
    """An image as an (H, W, 3) uint8 RGB array.

    Args:
        image (str or np.ndarray): a path to a PNG (or any file OpenCV reads), or an (H, W, 3) RGB
            array, or an (H, W, 4) RGBA one (alpha dropped).

    Returns:
        np.ndarray: (H, W, 3) uint8.

    Raises:
        ValueError: the file cannot be read or the array is not an RGB(A) image.
    """
    if isinstance(image, (str, bytes)) or hasattr(image, '__fspath__'):
        import cv2  # only for reading files: the analysis itself is numpy
        bgr = cv2.imread(str(image), cv2.IMREAD_COLOR)
        if bgr is None:
            raise ValueError('cannot read an image from %s' % image)
        return np.ascontiguousarray(bgr[:, :, ::-1])
    rgb = np.asarray(image)
    if rgb.ndim != 3 or rgb.shape[2] not in (3, 4):
        raise ValueError('expected an (H, W, 3) RGB image, got shape %s' % (rgb.shape,))
    return rgb[:, :, :3].astype(np.uint8, copy=False)


def crop(rgb, region=None):
    """The pixels of a region, (h, w, 3); the whole image for region None."""
    if region is None:
        return rgb
    x0, y0, x1, y1 = (int(v) for v in region)
    if not (0 <= x0 < x1 <= rgb.shape[1] and 0 <= y0 < y1 <= rgb.shape[0]):
        raise ValueError('region %s is empty or outside the %dx%d image' % (region, rgb.shape[1], rgb.shape[0]))
    return rgb[y0:y1, x0:x1]


def hsv(rgb):
    """Hue, saturation and value of every pixel.

    Args:
        rgb (np.ndarray): (..., 3) uint8 RGB.

    Returns:
        tuple of np.ndarray: hue in [0, 1) (red 0, green 1/3, blue 2/3; 0 for greys), saturation
        and value in [0, 1], each of shape (...).
    """
    hsv_ = matplotlib.colors.rgb_to_hsv(np.asarray(rgb, dtype=np.float64) / 255.0)
    h, s, v = hsv_[..., 0], hsv_[..., 1], hsv_[..., 2]
    return h, s, v


def coloured_mask(image, region=None, min_saturation=0.35, min_value=0.2):
    """Which pixels are coloured: HSV saturation > min_saturation and value > min_value.

    Args:
        image (str or np.ndarray): see :func:`load_rgb`.
        region (tuple or None): (x0, y0, x1, y1) pixel box; None = the whole image.

    Returns:
        np.ndarray: (h, w) bool over the region.
    """
    _, s, v = hsv(crop(load_rgb(image), region))
    return (s > min_saturation) & (v > min_value)


def coloured_fraction(image, region=None, min_saturation=0.35, min_value=0.2):
    """The fraction of a region's pixels that are coloured (see :func:`coloured_mask`).

    Args:
        image (str or np.ndarray): see :func:`load_rgb`.
        region (tuple or None): (x0, y0, x1, y1) pixel box; None = the whole image.

    Returns:
        float: in [0, 1].
    """
    return float(coloured_mask(image, region, min_saturation, min_value).mean())


def hue_shares(image, region=None, bins=6, min_saturation=0.35, min_value=0.2):
    """How the region's coloured pixels spread over the hue circle.

    Bins are centred on the pure hues (for 6: red, yellow, green, cyan, blue, magenta), so a
    height-coloured map (octomap_server's rainbow) fills several and a single-colour display one.

    Returns:
        np.ndarray: (bins,) fraction of all the region's pixels that are coloured and in each bin
        (sums to :func:`coloured_fraction`).
    """
    rgb = crop(load_rgb(image), region)
    h, s, v = hsv(rgb)
    sel = (s > min_saturation) & (v > min_value)
    idx = np.floor(h[sel] * bins + 0.5).astype(int) % bins
    return np.bincount(idx, minlength=bins) / float(h.size)


def background_region(image, background=RVIZ_BACKGROUND, tol=6, min_share=0.2):
    """The box of rows and columns where rviz's background colour dominates: its render area.

    rviz's panels, menus and tool bars are light; its render area is the only place with the
    dark background, so the box spans the rows and columns in which at least ``min_share`` of the
    pixels are within ``tol`` (per channel) of ``background``.

    Args:
        image (str or np.ndarray): see :func:`load_rgb`.
        background (tuple): RGB of the background (rviz's "Background Color").

    Returns:
        tuple or None: (x0, y0, x1, y1) with exclusive ends, or None if no row and column qualify
        (rviz has not drawn yet: Xvfb's screen is black).
    """
    rgb = load_rgb(image).astype(np.int16)
    near = (np.abs(rgb - np.asarray(background, dtype=np.int16)) <= tol).all(axis=-1)
    rows = np.flatnonzero(near.mean(axis=1) >= min_share)
    cols = np.flatnonzero(near.mean(axis=0) >= min_share)
    if len(rows) == 0 or len(cols) == 0:
        return None
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


def changed_fraction(before, after, region=None, tol=8):
    """The fraction of a region's pixels that differ between two screenshots by more than tol in a channel.

    rviz redraws a static scene identically, so ~0 means it has caught up with its messages.

    Args:
        before, after (str or np.ndarray): see :func:`load_rgb`; the same size.
        region (tuple or None): (x0, y0, x1, y1) pixel box; None = the whole image.

    Returns:
        float: in [0, 1].
    """
    a = crop(load_rgb(before), region).astype(np.int16)
    b = crop(load_rgb(after), region).astype(np.int16)
    if a.shape != b.shape:
        raise ValueError('screenshots of different sizes: %s and %s' % (a.shape, b.shape))
    return float((np.abs(a - b) > tol).any(axis=-1).mean())
