"""The report's tables as data: one row per cell with every metric's mean and interval, values over time,
and times to a level. ROS-free."""
import csv
import io
from collections import namedtuple

import math

from uav_explorer.study.report import curves
from uav_explorer.study.report.claims import times_to, with_column
from uav_explorer.study.report.stats import mean_ci
from uav_explorer.study.report.trials import cell_values, layout, ok_trials, paper_cell
from uav_explorer.evaluation.trial_dir import interrupted


#: The metrics of the per-metric tables of table.md (and of the figures).
TABLE_METRICS = ('mesh_coverage', 'target_completeness', 'surface_completeness')


#: The metrics of table.csv, in order.
CSV_METRICS = TABLE_METRICS + ('cell_coverage', 'surface_accuracy', 'collisions', 'path_length_m',
                               'replans', 'rtf')


#: A cell's statistic: n values, their mean and the 95 % CI half-width (both in report units).
Stat = namedtuple('Stat', 'n mean ci95')


def table(trials, paper):
    """One row per world x strategy that has trials.

    Args:
        trials (list of dict): from :func:`load_trials`.
        paper (dict or None): from :func:`load_paper`.

    Returns:
        list of dict: ``world``, ``strategy``, ``n_ok``, ``n_failed``; for every metric of
        :data:`CSV_METRICS` a :data:`Stat` (mesh_coverage, ... in percent); ``collisions_sum`` and
        ``collisions_max`` over the ok trials; ``rtf`` mean; ``paper``: {metric: percent or None}.
    """
    rows = []
    worlds, strategies = layout(trials, paper)
    for world in worlds:
        for strategy in strategies:
            cell = [t for t in trials if t['world'] == world and t['strategy'] == strategy]
            if not cell:
                continue
            ok = ok_trials(trials, world, strategy)
            stopped = sum(1 for t in cell if interrupted(t))
            row = {'world': world, 'strategy': strategy, 'n_ok': len(ok), 'n_failed': len(cell) - len(ok) - stopped,
                   'n_interrupted': stopped}
            for metric in CSV_METRICS:
                x = cell_values(trials, world, strategy, metric)
                row[metric] = Stat(x.size, *mean_ci(x))
            collisions = cell_values(trials, world, strategy, 'collisions')
            row['collisions_sum'] = int(collisions.sum()) if collisions.size else None
            row['collisions_max'] = int(collisions.max()) if collisions.size else None
            row['paper'] = {m: paper_cell(paper, m, world, strategy) for m in CSV_METRICS}
            rows.append(row)
    return rows


def csv_text(rows):
    """table.csv text: world,strategy,metric,n,mean,ci95,paper; units as in the module docstring."""
    out = io.StringIO()
    w = csv.writer(out, lineterminator='\n')
    w.writerow(('world', 'strategy', 'metric', 'n', 'mean', 'ci95', 'paper'))
    for r in rows:
        for metric in CSV_METRICS:
            s, paper = r[metric], r['paper'][metric]
            w.writerow((r['world'], r['strategy'], metric, s.n,
                        *('' if v is None or math.isnan(v) else '%.6g' % v for v in (s.mean, s.ci95, paper))))
    return out.getvalue()


def cell_curves(trials, world, strategy, metrics=TABLE_METRICS):
    """The usable coverage curves of a cell's ok trials."""
    return [c for c in (curves.load_curve(t['dir'], metrics) for t in ok_trials(trials, world, strategy)) if c is not None]


#: sim times [s] of the over-time table (the last column is each trial's end).
TIMES = (60.0, 120.0, 300.0)


def over_time(trials, metric, times=TIMES, paper=None):
    """Mean and 95 % CI of a metric at given sim times, per world x strategy, from coverage.csv.

    Returns:
        list of dict: ``world``, ``strategy``, ``n``, ``cells`` ([(time, mean, half_width or None)]
        in percent, only times every curve reaches).
    """
    out = []
    worlds, strategies = layout(trials, paper)  # the paper's world order, as the other tables
    for w in worlds:
        for s in strategies:
            cs = cell_curves(trials, w, s, (metric,))
            if cs:
                out.append({'world': w, 'strategy': s, 'n': len(cs), 'cells': curves.at_times(cs, metric, times)})
    return out


#: The metric and level [%] of the time-to table: when a strategy has most of the targets' surfaces.
TIME_TO = ('target_recall_10cm', 90.0)


#: Metrics of the over-time table, each shown when the trials' coverage.csv have its column.
OVER_TIME_METRICS = ('mesh_coverage', 'target_completeness', 'target_recall_5cm', 'target_recall_10cm',
                     'target_fscore_5cm')


def time_to(trials, metric=TIME_TO[0], level=TIME_TO[1], paper=None):
    """When each cell's trials first reach a level of a metric (coverage.csv), censored at the end.

    A trial that never reaches it counts with its end time, as a lower bound (right-censored). The
    median is over all of a cell's ok trials, so it is a lower bound too when it falls on a censored
    trial ("≥" in the markdown); with no censored trial at or under it, it is exact.

    Returns:
        list of dict: ``world``, ``strategy``, ``n``, ``reached`` (how many), ``median`` [s],
        ``median_censored`` (bool), ``times`` ([(seed, time, reached)] by seed).
    """
    out = []
    trials = with_column(trials, metric)
    worlds, strategies = layout(trials, paper) if trials else ([], [])
    for w in worlds:
        for s in strategies:
            rows = times_to(ok_trials(trials, w, s), metric, level)
            if not rows:
                continue
            rows.sort(key=lambda r: (isinstance(r[0], str), r[0]))
            ordered = sorted(rows, key=lambda r: (r[1], not r[2]))
            k = (len(ordered) - 1) // 2                       # the lower median: no averaging of a bound
            out.append({'world': w, 'strategy': s, 'n': len(rows), 'reached': sum(r[2] for r in rows),
                        'median': ordered[k][1], 'median_censored': any(not r[2] for r in ordered[:k + 1]),
                        'times': rows})
    return out
