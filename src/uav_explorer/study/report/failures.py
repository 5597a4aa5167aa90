"""The failure cases of a sweep: which trials failed, touched something, or never got most of the targets,
as a table (table.md's "Failure cases") and one figure per world (failures_<world>.png). ROS-free.

A study's verdict says which planner to use where; these are what it must not hide: the seeds on which
a planner broke down, and how (its recall curve beside its other seeds', its collisions where they
happened)."""
import math
import os

import matplotlib
matplotlib.use('Agg')  # sweeps run headless; must precede the pyplot import
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from uav_explorer.core.files import write_png  # noqa: E402
from uav_explorer.evaluation.trial_dir import interrupted  # noqa: E402
from uav_explorer.study.report import curves  # noqa: E402
from uav_explorer.study.report.claims import with_column  # noqa: E402
from uav_explorer.study.report.trials import layout  # noqa: E402

#: panels per row of a failures figure.
COLUMNS = 4


#: [pp] a seed this far under its cell's median end value is a breakdown of that strategy.
BELOW_PP = 10.0


def cases(trials, metric, level, paper=None):
    """Every failure case of the trials, in the report's world and strategy order, then by seed.

    A case is a trial that failed (interrupted ones are not run yet, not failures), an ok trial with a
    collision, and, judged on ``metric``'s curve against the other seeds of its cell: a trial that
    never reaches ``level`` % where most of its cell does, or one whose end value is :data:`BELOW_PP`
    or more under its cell's median (a cell of three or more). Trials without the column are judged
    on failures and collisions alone.

    Returns:
        list of dict: ``world``, ``strategy``, ``seed``, ``what`` ('failed', 'collision', 'short of
        <level> %', 'far below its other seeds') and ``detail`` (the reason; the count, first time and
        body; the value at the end against the cell's).
    """
    out = []
    worlds, strategies = layout(trials, paper) if trials else ([], [])
    for w in worlds:
        for s in strategies:
            cell = cell_of(trials, w, s)
            out += [dict(world=w, strategy=s, seed=t['seed'], what=what, detail=detail)
                    for t, what, detail in cell_cases(cell, judged(cell, metric, level), metric, level)]
    return out


def cell_of(trials, world, strategy):
    """A cell's trials but the interrupted ones (not run yet), by seed."""
    return sorted((t for t in trials if t['world'] == world and t['strategy'] == strategy and not interrupted(t)),
                  key=lambda t: (isinstance(t['seed'], str), t['seed']))


def judged(cell, metric, level):
    """[(trial, curve, reached)] of a cell's ok trials whose coverage.csv has the metric's column:
    their :func:`curves.load_curve` and whether it reaches level."""
    out = []
    for t in cell:
        if t.get('status') == 'ok' and metric in curves.columns(t['dir']):
            c = curves.load_curve(t['dir'], (metric,))
            if c is not None:
                out.append((t, c, curves.time_to(c, metric, level)[1]))
    return out


def cell_cases(cell, drawn, metric, level):
    """[(trial, what, detail)] of one cell's trials (see :func:`cases`), in the cell's order; drawn is
    the cell's :func:`judged`."""
    ends = {id(t): (c[1][metric][-1], c[0][-1], reached) for t, c, reached in drawn}
    reach = sum(r for _, _, r in ends.values())
    median = float(np.median([v for v, _, _ in ends.values()])) if len(ends) >= 3 else None
    found = []
    for t in cell:
        if t.get('status') != 'ok':
            found.append((t, 'failed', str(t.get('reason') or t.get('status'))))
            continue
        count = t.get('collisions') or 0
        if count:
            events = t.get('collision_events') or []
            first = (' first at %.1f s with %s' % (events[0]['t'], events[0].get('other', '?'))) if events else ''
            found.append((t, 'collision', '%d%s' % (count, first)))
        if id(t) not in ends:
            continue
        value, end, reached = ends[id(t)]
        if not reached and reach > len(ends) / 2.0:
            found.append((t, 'short of %g %%' % level, '%s %.1f %% at %.0f s; %d of %d seeds reach %g %%'
                          % (metric, value, end, reach, len(ends), level)))
        elif median is not None and value <= median - BELOW_PP:
            found.append((t, 'far below its other seeds', '%s %.1f %% at %.0f s; the median seed %.1f %%'
                          % (metric, value, end, median)))
    return found


def markdown(trials, metric, level, paper=None):
    """table.md's section on the failure cases (a line saying there are none, when so). When no trial's
    coverage.csv has the metric's column (records kept before it existed), failures and collisions alone."""
    rows = cases(trials, metric, level, paper)
    has_column = bool(with_column(trials, metric))
    against = (', and every seed that broke down where its strategy\'s other seeds did not: short of %g %% %s '
               'at its end where most of them got there, or %g pp or more under their median end value. '
               '`failures_<world>.png` draws each strategy\'s seeds one by one, these in red, collisions as '
               'crosses' % (level, metric, BELOW_PP)) if has_column else ''
    lines = ['', '## Failure cases', '',
             'Every trial that failed or touched something%s. Interrupted trials are not run yet and are not '
             'listed.' % against, '']
    if not rows:
        return lines + ['None: every trial is ok and collision-free%s.'
                        % (', and no seed broke down' if has_column else '')]
    lines += ['| world | strategy | seed | what | detail |', '|---|---|---|---|---|']
    lines += ['| %s | %s | %s | %s | %s |' % (r['world'], r['strategy'], r['seed'], r['what'], r['detail'])
              for r in rows]
    return lines


def plot(trials, world, out_dir, strategies, metric, level):
    """Writes failures_<world>.png: a panel per strategy with each ok seed's curve of metric, the
    breakdowns of :func:`cell_cases` in red and labelled with their seed, collisions as black crosses on
    the curve (the other seeds in grey), how many seeds reach level and the failed seeds in the panel's
    title.

    Args:
        trials (list of dict): the report's trials (any worlds; only world's are drawn).
        world (str): the world.
        out_dir (str): where the figure goes.
        strategies (list of str): the report's strategy order, the panels' order.
        metric (str), level (float): the curve and its level [%] (the time-to table's).

    Returns:
        list of str: the path written, or empty when no trial of the world has the metric's column.
    """
    panels = []
    for s in strategies:
        cell = cell_of(trials, world, s)
        drawn = judged(cell, metric, level)
        if drawn:
            flagged = {id(t) for t, what, _ in cell_cases(cell, drawn, metric, level)
                       if what not in ('failed', 'collision')}
            panels.append((s, drawn, flagged, sorted((t['seed'] for t in cell if t.get('status') != 'ok'), key=str)))
    if not panels:
        return []
    cols = min(COLUMNS, len(panels))
    rows = int(math.ceil(len(panels) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.0 * rows), squeeze=False, sharex=True, sharey=True)
    try:
        for ax in axes.flat[len(panels):]:
            ax.set_visible(False)
        for ax, (s, drawn, flagged, failed) in zip(axes.flat, panels):
            for t, (time, values), _ in drawn:
                y = values[metric]
                ok = id(t) not in flagged
                ax.plot(time, y, color='0.55' if ok else 'red', linewidth=0.8 if ok else 1.4, alpha=0.6 if ok else 0.9)
                if not ok:
                    ax.annotate(str(t['seed']), (time[-1], y[-1]), fontsize='x-small', color='red',
                                xytext=(2, 0), textcoords='offset points', va='center')
                hits = [e['t'] for e in t.get('collision_events') or [] if isinstance(e.get('t'), (int, float))]
                if hits:
                    ax.plot(hits, np.interp(hits, time, y), 'x', color='black', markersize=6)
            ax.axhline(level, color='0.4', linestyle=':', linewidth=1)
            title = '%s: %d of %d reach %g %%' % (s, sum(r for _, _, r in drawn), len(drawn), level)
            if failed:
                title += '\nfailed: seed%s %s' % ('' if len(failed) == 1 else 's', ', '.join(map(str, failed)))
            ax.set_title(title, fontsize='small')
            ax.set_ylim(0.0, 100.0)
            ax.grid(alpha=0.3)
        for ax in axes.flat[:len(panels)]:
            ax.tick_params(labelbottom=True)
            ax.set_xlabel('sim time [s]', fontsize='small')
        for ax in axes[:, 0]:
            ax.set_ylabel('%s [%%]' % metric.replace('_', ' '), fontsize='small')
        fig.suptitle('%s: every seed of every strategy; red: a seed that broke down, x: a collision' % world)
        fig.tight_layout()
        path = os.path.join(out_dir, 'failures_%s.png' % world)
        write_png(path, fig)
    finally:
        plt.close(fig)
    return [path]
