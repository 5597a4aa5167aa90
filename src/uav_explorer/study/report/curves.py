"""Coverage curves of a sweep's trials (the paper's Fig. 6): reading coverage.csv, the mean and 95 %
confidence band over seeds, the figures. ROS-free (numpy, scipy, matplotlib with the Agg backend)."""
import csv
import logging
import math
import os

import matplotlib
matplotlib.use('Agg')  # sweeps run headless; must precede the pyplot import
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

from uav_explorer.core.files import write_png  # noqa: E402

LOG = logging.getLogger(__name__)

#: [s] the time step curves are interpolated onto.
CURVE_STEP = 1.0
#: the metrics a curve holds by default (percent).
METRICS = ('mesh_coverage', 'target_completeness', 'surface_completeness')


def load_curve(trial_dir, metrics=METRICS):
    """A trial's coverage.csv as arrays; empty values count as 0.

    Returns:
        tuple or None: (t (T,) sim time [s], {metric: (T,) percent}), sorted by t; None (with a
        warning) when the file is missing, empty or lacks a column.
    """
    path = os.path.join(trial_dir, 'coverage.csv')
    try:
        with open(path, newline='') as f:
            rows = list(csv.DictReader(f))
        cols = {k: np.array([float(r[k] or 0) for r in rows]) for k in ('t',) + tuple(metrics)}
    except (OSError, KeyError, ValueError, TypeError) as e:
        LOG.warning('%s: no usable curve (%s: %s)', path, type(e).__name__, e)
        return None
    if not rows:
        LOG.warning('%s: no rows', path)
        return None
    order = np.argsort(cols['t'], kind='stable')
    return cols.pop('t')[order], {k: 100.0 * v[order] for k, v in cols.items()}


def band(curves, grid, metric):
    """Mean and 95 % CI half-width (None for one curve) over curves interpolated onto grid."""
    y = np.array([np.interp(grid, t, c[metric]) for t, c in curves])
    if len(y) < 2:
        return y[0], None
    return y.mean(axis=0), stats.t.ppf(0.975, len(y) - 1) * y.std(axis=0, ddof=1) / math.sqrt(len(y))


def plot_world(curves, world, out_dir, strategies):
    """Writes curves_<world>.png and completeness_<world>.png (mean line, 95 % CI band over seeds).

    Every curve is interpolated onto a grid every :data:`CURVE_STEP` s up to the end of the world's
    shortest trial, so every mean is over the same seeds at every time.

    Args:
        curves (dict): strategy -> list of :func:`load_curve` results (the world's ok trials).
        world (str): the world's name, for the title and the file names.
        out_dir (str): where the figures go.
        strategies (list of str): the order of strategies, which fixes their colours across figures.

    Returns:
        list of str: the paths written; empty when there is no curve.
    """
    curves = {s: c for s, c in curves.items() if c}
    if not curves:
        LOG.warning('%s: no ok trial with a coverage.csv, no figures', world)
        return []
    end = min(t[-1] for cs in curves.values() for t, _ in cs)
    grid = np.arange(0.0, end + 1e-9, CURVE_STEP)
    counts = sorted({len(c) for c in curves.values()})
    seeds = '%d seed%s' % (counts[0], '' if counts == [1] else 's') if len(counts) == 1 \
        else '%d–%d seeds' % (counts[0], counts[-1])
    paths = []
    for name, metrics in (('curves', ('mesh_coverage',)),
                          ('completeness', ('target_completeness', 'surface_completeness'))):
        fig, axes = plt.subplots(1, len(metrics), figsize=(6.5 * len(metrics), 4.5), squeeze=False)
        try:
            for ax, metric in zip(axes[0], metrics):
                for s, cs in curves.items():
                    draw_band(ax, grid, cs, metric, s, strategies, alpha=0.2)
                ax.set_xlabel('sim time [s]')
                ax.set_ylabel('%s [%%]' % metric.replace('_', ' '))
                ax.set_xlim(0.0, max(grid[-1], CURVE_STEP))
                ax.grid(alpha=0.3)
                ax.legend(loc='lower right')
            what = 'mesh coverage' if name == 'curves' else 'target and surface completeness'
            fig.suptitle('%s: %s vs sim time, mean and 95 %% CI over %s' % (world, what, seeds))
            fig.tight_layout()
            path = os.path.join(out_dir, '%s_%s.png' % (name, world))
            write_png(path, fig)
        finally:
            plt.close(fig)
        paths.append(path)
    return paths


def draw_band(ax, grid, cs, metric, strategy, strategies, alpha):
    """One strategy's mean curve of metric over its seeds on ax, with its 95 % band (clipped to
    0-100 %: a fraction's band ends there); its colour is fixed by its place in strategies."""
    colour = 'C%d' % (strategies.index(strategy) % 10)
    mean, half = band(cs, grid, metric)
    ax.plot(grid, mean, color=colour, label='%s (n=%d)' % (strategy, len(cs)))
    if half is not None:
        ax.fill_between(grid, np.clip(mean - half, 0, 100), np.clip(mean + half, 0, 100), color=colour,
                        alpha=alpha, linewidth=0)


def plot_recall(curves, world, out_dir, strategies, metric, level):
    """Writes recall_<world>.png: each strategy's target recall (metric, e.g. target_recall_10cm) vs sim
    time, mean and 95 % CI band over its seeds, with a dotted line at level [%]: the report passes the
    time-to table's metric and level (``tables.TIME_TO``), so that the line is that table's. Curves from
    :func:`load_curve` with ``metrics=(metric,)`` (trials recorded before the column existed have none
    and are left out).

    Returns:
        list of str: the path written, or empty when no trial of the world has the column.
    """
    curves = {s: c for s, c in curves.items() if c}
    if not curves:
        return []
    end = min(t[-1] for cs in curves.values() for t, _ in cs)
    grid = np.arange(0.0, end + 1e-9, CURVE_STEP)
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    try:
        for s in strategies:
            cs = curves.get(s)
            if not cs:
                continue
            draw_band(ax, grid, cs, metric, s, strategies, alpha=0.18)
        ax.axhline(level, color='0.4', linestyle=':', linewidth=1)
        ax.set_xlabel('sim time [s]')
        ax.set_ylabel('target recall at %s [%%]' % metric.rsplit('_', 1)[-1].replace('cm', ' cm'))
        ax.set_xlim(0.0, max(grid[-1], CURVE_STEP))
        ax.set_ylim(0.0, 100.0)
        ax.grid(alpha=0.3)
        ax.legend(loc='lower right', fontsize='small')
        ax.set_title('%s: target recall vs sim time, mean and 95 %% CI over seeds' % world)
        fig.tight_layout()
        path = os.path.join(out_dir, 'recall_%s.png' % world)
        write_png(path, fig)
    finally:
        plt.close(fig)
    return [path]


def at_times(curves, metric, times):
    """Mean and 95 % CI half-width of metric at the given sim times and at the shortest curve's end.

    Returns:
        list of (time, mean, half_width or None): percent; only times every curve reaches.
    """
    end = min(t[-1] for t, _ in curves)
    grid = np.array([x for x in times if x < end] + [end])
    mean, half = band(curves, grid, metric)
    return list(zip(grid, mean, [None] * len(grid) if half is None else half))


def columns(trial_dir):
    """The column names of a trial's coverage.csv (empty when it is missing or empty)."""
    try:
        with open(os.path.join(trial_dir, 'coverage.csv'), newline='') as f:
            return next(csv.reader(f), [])
    except OSError:
        return []


def time_to(curve, metric, level):
    """When a curve first reaches a level: the sim time of the first coverage.csv row at or above it.

    Args:
        curve (tuple): a :func:`load_curve` result.
        metric (str): a metric of the curve.
        level (float): [%] the level.

    Returns:
        tuple: (time [s], reached bool); a curve that never reaches the level gives its end and
        False (right-censored: the time is a lower bound).
    """
    t, values = curve
    above = np.flatnonzero(values[metric] >= level)
    if len(above):
        return float(t[above[0]]), True
    return float(t[-1]), False
