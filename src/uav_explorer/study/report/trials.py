"""The trials a report reads: one or more sweep directories, their cells (world x strategy) and values.

ROS-free. A sweep directory DIR holds one trial per DIR/<world>/<strategy>/<seed>/ with ``summary.json``
and ``coverage.csv``. Only trials with ``"status": "ok"`` enter means, tests and curves; fractions
(coverages, completenesses, accuracy) are read in percent."""
import logging
import math
import os

import numpy as np
import yaml

from uav_explorer.core import resources
from uav_explorer.core.files import read_object
from uav_explorer.evaluation.trial_dir import interrupted, summary_paths
from uav_explorer.planning import strategies


LOG = logging.getLogger(__name__)


#: The paper file shipped with the package, in its config/.
PAPER_FILE = 'paper_table2.yaml'


#: summary.json metrics that are fractions 0..1, reported in percent.
FRACTIONS = ('mesh_coverage', 'cell_coverage', 'surface_completeness', 'target_completeness',
             'surface_accuracy')


def load_trials(out_dir):
    """Every trial of a sweep directory.

    Args:
        out_dir (str): the sweep directory DIR; trials are DIR/<world>/<strategy>/<seed>/summary.json.

    Returns:
        list of dict: each summary plus ``'dir'`` (the trial directory), sorted by path. ``world``,
        ``strategy`` and ``seed`` come from the path where the summary lacks them.

    Raises:
        ValueError: a summary.json is not a JSON object (the message names the file).
    """
    trials = []
    for path in summary_paths(out_dir):
        summary = read_object(path)
        folder = os.path.dirname(path)
        parts = folder.split(os.sep)
        summary.setdefault('world', parts[-3])
        summary.setdefault('strategy', parts[-2])
        summary.setdefault('seed', int(parts[-1]) if parts[-1].isdigit() else parts[-1])
        summary['dir'] = folder
        trials.append(summary)
    return trials


def load_paper(path=None):
    """The paper's Table II cells and claims (the format of config/paper_table2.yaml).

    Args:
        path (str or None): a YAML file; None for the shipped one (an empty paper if it is missing).

    Returns:
        dict: ``{'table2': {metric: {world: {strategy: percent or None}}}, 'claims': [dict, ...]}``.

    Raises:
        OSError: an explicit path cannot be read. ValueError: the file is not a YAML mapping.
    """
    if path is None:
        path = resources.config(PAPER_FILE)
        if not os.path.isfile(path):
            LOG.warning('no paper file at %s: no paper numbers, no claims', path)
            return {'table2': {}, 'claims': []}
    with open(path) as f:
        try:
            paper = yaml.safe_load(f)
        except yaml.YAMLError as e:
            raise ValueError('%s: malformed paper file (%s)' % (path, e)) from None
    if not isinstance(paper, dict):
        raise ValueError('%s: malformed paper file (not a mapping)' % path)
    paper.setdefault('table2', {})
    paper.setdefault('claims', [])
    for c in paper['claims']:  # a pre-registered file names its family: its claims are corrected together
        if isinstance(c, dict) and paper.get('family'):
            c.setdefault('family', paper['family'])
    return paper


def ok_trials(trials, world, strategy):
    return [t for t in trials if t['world'] == world and t['strategy'] == strategy
            and t.get('status') == 'ok']


def metric_value(trial, metric):
    """A summary's value of `metric`, which may name a field inside another ('planning_time_ms.median');
    None when the summary lacks it."""
    value = trial
    for key in metric.split('.'):
        value = value.get(key) if isinstance(value, dict) else None
    return value


def _finite(v):
    """Whether a summary's value is a finite number (not None, a bool, a string, NaN or inf)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def planning_timings(trials):
    """The ``planning_time_ms`` of each trial that records a decision's time ({decisions, median, p95});
    older records, and trials without a decision, have none."""
    return [p for p in (t.get('planning_time_ms') for t in trials)
            if isinstance(p, dict) and p.get('decisions') and _finite(p.get('median')) and _finite(p.get('p95'))]


def cell_values(trials, world, strategy, metric):
    """(n,) values of metric over the ok trials of a cell (percent for fractions), skipping missing."""
    scale = 100.0 if metric in FRACTIONS else 1.0
    values = (metric_value(t, metric) for t in ok_trials(trials, world, strategy))
    return np.array([v * scale for v in values if _finite(v)], dtype=float)


def layout(trials, paper=None):
    """Worlds (the paper's order first, then by name) and strategies (the registry's order first) present."""
    def ordered(names, first):
        first = list(first)
        return sorted(set(names), key=lambda n: (first.index(n) if n in first else len(first), n))
    paper_worlds = ((paper or {}).get('table2') or {}).get('mesh_coverage') or {}
    return (ordered((t['world'] for t in trials), paper_worlds),
            ordered((t['strategy'] for t in trials), strategies.names()))


def paper_cell(paper, metric, world, strategy):
    cell = (((paper or {}).get('table2') or {}).get(metric) or {}).get(world) or {}
    value = cell.get(strategy)
    return float(value) if isinstance(value, (int, float)) else None


def missing_reason(trials, world, strategy, n):
    failed = sum(1 for t in trials if t['world'] == world and t['strategy'] == strategy
                 and t.get('status') != 'ok' and not interrupted(t))
    return '%s/%s has %d ok trial%s%s (needs >= 2)' % (world, strategy, n, '' if n == 1 else 's',
                                                       ', %d failed' % failed if failed else '')


def load_sweeps(out_dir, others=(), worlds=None, other_strategies=None):
    """The trials of a sweep directory and of other sweeps read beside it (``--with``), each with
    ``'sweep'``: the directory it came from.

    Args:
        worlds (iterable of str or None): only these worlds' trials (``--worlds``); None: all.
        other_strategies (iterable of str or None): of the other sweeps, only these strategies'
            trials (``--with-strategies``: the baselines of a study, beside a variant in out_dir).

    Raises:
        ValueError: as :func:`load_trials`, or one world/strategy/seed in two of the directories.
    """
    trials, seen = [], {}
    for folder in (out_dir,) + tuple(others):
        for t in load_trials(folder):
            if worlds is not None and t['world'] not in worlds:
                continue
            if other_strategies is not None and folder != out_dir and t['strategy'] not in other_strategies:
                continue
            key = (t['world'], t['strategy'], str(t['seed']))
            if key in seen:
                raise ValueError('%s/%s/%s is in both %s and %s' % (key + (seen[key], folder)))
            seen[key] = folder
            t['sweep'] = folder
            trials.append(t)
    return trials
