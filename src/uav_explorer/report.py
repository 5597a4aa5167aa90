"""The sweep report (DESIGN.md §5-§6): tables, the paper's claims put to a test, coverage curves.

ROS-free (numpy, scipy, matplotlib with the Agg backend, PyYAML). A sweep directory DIR holds one
trial per DIR/<world>/<strategy>/<seed>/ with ``summary.json`` and ``coverage.csv``.
:func:`write_report` turns it into::

    DIR/table.md                     the tables and claims, for a human
    DIR/table.csv                    world,strategy,metric,n,mean,ci95,paper - one row per cell and metric
    DIR/curves_<world>.png           mesh coverage vs sim time (the paper's Fig. 6), mean and 95 % CI band
    DIR/completeness_<world>.png     target and surface completeness vs sim time, the same way
                                     (both drawn by :mod:`uav_explorer.curves`)

Conventions:

- Only trials with ``"status": "ok"`` enter means, tests and curves; the others are counted as failed.
- Fractions (coverages, completenesses, accuracy) are reported in percent, differences in percentage
  points (pp); ``table.csv`` uses the same units. ``collisions``, ``path_length_m`` [m], ``replans``
  and ``rtf`` keep theirs.
- Intervals are 95 %: Student t over seeds for a mean (:func:`mean_ci`), a percentile bootstrap for a
  difference of means (:func:`bootstrap_diff_ci`).
- A claim holds when the one-sided Welch test in the paper's direction gives p < :data:`ALPHA`.

Run as ``python -m uav_explorer.report DIR [--paper FILE]``.
"""
import argparse
import csv
import io
import json
import logging
import math
import os
import warnings
from collections import namedtuple

import numpy as np
import yaml
from scipy import stats

from uav_explorer import curves, registry, resources
from uav_explorer.trial import interrupted, no_trials, read_object, summary_paths, write_atomic

LOG = logging.getLogger(__name__)

#: Significance level of the claims' one-sided tests.
ALPHA = 0.05
#: The paper file shipped with the package, in its config/.
PAPER_FILE = 'paper_table2.yaml'
#: summary.json metrics that are fractions 0..1, reported in percent.
FRACTIONS = ('mesh_coverage', 'cell_coverage', 'surface_completeness', 'target_completeness',
             'surface_accuracy')
#: The metrics of the per-metric tables of table.md (and of the figures).
TABLE_METRICS = ('mesh_coverage', 'target_completeness', 'surface_completeness')
#: The metrics of table.csv, in order.
CSV_METRICS = TABLE_METRICS + ('cell_coverage', 'surface_accuracy', 'collisions', 'path_length_m',
                               'replans', 'rtf')
#: The keys a claim of each kind needs (config/paper_table2.yaml, config/view_gain_claims.yaml).
CLAIM_KEYS = {'beats': ('world', 'a', 'b'), 'best': ('worlds', 'a', 'against'),
              'gap': ('world', 'than_world', 'a', 'b')}
#: A claim's measure: ``metric`` from summary.json; at a sim time ``at`` [s] from coverage.csv; or the
#: time [s] to reach ``time_to`` [%] of it (coverage.csv, right-censored). ``sign`` is +1 when the claim
#: says a is higher (the default; for ``time_to``, -1: a is sooner), -1 when it says a is lower.
Measure = namedtuple('Measure', 'metric at time_to sign')
#: A cell's statistic: n values, their mean and the 95 % CI half-width (both in report units).
Stat = namedtuple('Stat', 'n mean ci95')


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
    return paper


def mean_ci(values, level=0.95):
    """Mean and confidence-interval half-width (Student t with n - 1 degrees of freedom).

    Args:
        values (array-like): (n,) samples, one per seed.
        level (float): confidence level of the interval.

    Returns:
        tuple: (mean, half_width); half_width is nan for n < 2, both are nan for n = 0.
    """
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return math.nan, math.nan
    if x.size < 2:
        return float(x[0]), math.nan
    half = stats.t.ppf(0.5 + level / 2, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size)
    return float(x.mean()), float(half)


def welch(a, b):
    """Welch's t-test that mean(a) > mean(b) (one-sided, unequal variances).

    When every value of a is the same and every value of b is the same (identical deterministic
    runs: the trials are reproducible to the seed and some strategies ignore it), the t statistic is
    0/0. The sample means are then the exact outcomes, so p is 0.0 if mean(a) > mean(b), else 1.0.

    Args:
        a, b (array-like): (n,) and (m,) samples.

    Returns:
        tuple: (mean(a) - mean(b), p); p is nan when either sample has fewer than 2 values.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.size == 0 or b.size == 0:
        return math.nan, math.nan
    diff = float(a.mean() - b.mean())
    if a.size < 2 or b.size < 2:
        return diff, math.nan
    if np.ptp(a) == 0 and np.ptp(b) == 0:
        return diff, 0.0 if a[0] > b[0] else 1.0
    with warnings.catch_warnings():
        # one constant sample (a deterministic strategy) is fine for Welch; scipy warns all the same
        warnings.simplefilter('ignore', RuntimeWarning)
        return diff, float(stats.ttest_ind(a, b, equal_var=False, alternative='greater').pvalue)


def bootstrap_diff_ci(a, b, seed=0, n=10000, level=0.95):
    """Percentile-bootstrap interval of mean(a) - mean(b), each sample resampled on its own.

    Args:
        a, b (array-like): (n_a,) and (n_b,) samples.
        seed (int): seed of the resampling; the same inputs and seed give the same interval.
        n (int): number of bootstrap resamples.
        level (float): confidence level.

    Returns:
        tuple: (low, high), nan if a sample is empty.
    """
    return bootstrap_sum_ci(((a, 1), (b, -1)), seed, n, level)


def bootstrap_sum_ci(terms, seed=0, n=10000, level=0.95):
    """Percentile-bootstrap interval of sum(sign * mean(x)) over (x, sign) terms, each resampled on its own.

    ``((a, 1), (b, -1))`` is mean(a) - mean(b); four terms give a difference of differences.

    Returns:
        tuple: (low, high), nan if a sample is empty.
    """
    terms = [(np.asarray(x, dtype=float), sign) for x, sign in terms]
    if any(x.size == 0 for x, _ in terms):
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    total = 0.0
    for x, sign in terms:
        total = total + sign * x[rng.integers(0, x.size, (n, x.size))].mean(axis=1)
    lo, hi = np.percentile(total, [50 * (1 - level), 50 * (1 + level)])
    return float(lo), float(hi)


def welch_gap(a1, b1, a2, b2):
    """Welch-type t-test that (mean(a1) - mean(b1)) - (mean(a2) - mean(b2)) > 0 (one-sided).

    The four samples are independent; the standard error adds their var/n and the degrees of freedom
    are Welch-Satterthwaite's. With every sample constant (deterministic runs) the gap is exact: p is
    0.0 if it is > 0, else 1.0.

    Returns:
        tuple: (gap, p); p is nan when a sample has fewer than 2 values.
    """
    xs = [np.asarray(x, dtype=float) for x in (a1, b1, a2, b2)]
    if any(x.size == 0 for x in xs):
        return math.nan, math.nan
    gap = float(xs[0].mean() - xs[1].mean() - xs[2].mean() + xs[3].mean())
    if any(x.size < 2 for x in xs):
        return gap, math.nan
    v = [x.var(ddof=1) / x.size for x in xs]
    se = math.sqrt(sum(v))
    if se == 0:
        return gap, 0.0 if gap > 0 else 1.0
    df = se ** 4 / sum(vi ** 2 / (x.size - 1) for vi, x in zip(v, xs))
    return gap, float(stats.t.sf(gap / se, df))


def logrank_sooner(ta, ra, tb, rb):
    """One-sided log-rank test that a reaches a level sooner than b, with right-censored times.

    Args:
        ta, tb (array-like): times [s] of each trial of a and b: when it reached the level, or its
            end when it never did.
        ra, rb (array-like of bool): whether each trial reached it (False: censored at its end).

    Returns:
        float: p. When each sample is constant (identical deterministic runs, as :func:`welch`) or
        the test is undefined (no trial reached the level), the comparison is exact: 0.0 if every
        trial of a reached it before any trial of b ended or reached it, else 1.0.
    """
    ta, tb = np.asarray(ta, dtype=float), np.asarray(tb, dtype=float)
    ra, rb = np.asarray(ra, dtype=bool), np.asarray(rb, dtype=bool)
    exact = 0.0 if ra.all() and ta.max() < tb.min() else 1.0
    if all(np.ptp(t) == 0 and (r.all() or not r.any()) for t, r in ((ta, ra), (tb, rb))):
        return exact                                      # deterministic runs: as welch does for means
    x = stats.CensoredData(uncensored=ta[ra], right=ta[~ra])
    y = stats.CensoredData(uncensored=tb[rb], right=tb[~rb])
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', RuntimeWarning)
        p = float(stats.logrank(x, y, alternative='greater').pvalue)  # 'greater': x's events come sooner
    return exact if math.isnan(p) else p


def _ok(trials, world, strategy):
    return [t for t in trials if t['world'] == world and t['strategy'] == strategy
            and t.get('status') == 'ok']


def _values(trials, world, strategy, metric):
    """(n,) values of metric over the ok trials of a cell (percent for fractions), skipping missing."""
    scale = 100.0 if metric in FRACTIONS else 1.0
    return np.array([t[metric] * scale for t in _ok(trials, world, strategy)
                     if isinstance(t.get(metric), (int, float)) and math.isfinite(t[metric])], dtype=float)


def _layout(trials, paper=None):
    """Worlds (the paper's order first, then by name) and strategies (the registry's order first) present."""
    def ordered(names, first):
        first = list(first)
        return sorted(set(names), key=lambda n: (first.index(n) if n in first else len(first), n))
    paper_worlds = ((paper or {}).get('table2') or {}).get('mesh_coverage') or {}
    return (ordered((t['world'] for t in trials), paper_worlds),
            ordered((t['strategy'] for t in trials), registry.names()))


def _paper_cell(paper, metric, world, strategy):
    cell = (((paper or {}).get('table2') or {}).get(metric) or {}).get(world) or {}
    value = cell.get(strategy)
    return float(value) if isinstance(value, (int, float)) else None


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
    worlds, strategies = _layout(trials, paper)
    for world in worlds:
        for strategy in strategies:
            cell = [t for t in trials if t['world'] == world and t['strategy'] == strategy]
            if not cell:
                continue
            ok = _ok(trials, world, strategy)
            stopped = sum(1 for t in cell if interrupted(t))
            row = {'world': world, 'strategy': strategy, 'n_ok': len(ok), 'n_failed': len(cell) - len(ok) - stopped,
                   'n_interrupted': stopped}
            for metric in CSV_METRICS:
                x = _values(trials, world, strategy, metric)
                row[metric] = Stat(x.size, *mean_ci(x))
            collisions = _values(trials, world, strategy, 'collisions')
            row['collisions_sum'] = int(collisions.sum()) if collisions.size else None
            row['collisions_max'] = int(collisions.max()) if collisions.size else None
            row['paper'] = {m: _paper_cell(paper, m, world, strategy) for m in CSV_METRICS}
            rows.append(row)
    return rows


def _missing(trials, world, strategy, n):
    failed = sum(1 for t in trials if t['world'] == world and t['strategy'] == strategy
                 and t.get('status') != 'ok' and not interrupted(t))
    return '%s/%s has %d ok trial%s%s (needs >= 2)' % (world, strategy, n, '' if n == 1 else 's',
                                                       ', %d failed' % failed if failed else '')


def _measure(c):
    """The :data:`Measure` of a claim dict; ValueError naming the claim and key when out of range."""
    name = c.get('text')
    at, level, direction = c.get('at'), c.get('time_to'), c.get('direction')
    if at is not None and level is not None:
        raise ValueError('claim %r: give at most one of at and time_to' % name)
    for key, value, low, high in (('at', at, 0.0, math.inf), ('time_to', level, 0.0, 100.0)):
        if value is not None and not (isinstance(value, (int, float)) and low < value <= high):
            raise ValueError('claim %r: %s must be a number in (%g, %g], got %r' % (name, key, low, high, value))
    if direction not in (None, 'higher', 'lower', 'sooner', 'later'):
        raise ValueError('claim %r: direction must be higher, lower, sooner or later, got %r' % (name, direction))
    if (direction in ('sooner', 'later')) != (level is not None) and direction is not None:
        raise ValueError('claim %r: direction %s does not fit a claim %s time_to'
                         % (name, direction, 'with' if level is not None else 'without'))
    if level is not None and c.get('kind') == 'gap':
        raise ValueError('claim %r: a gap claim compares means; time_to has none' % name)
    sign = -1 if direction in ('lower', 'sooner') or (direction is None and level is not None) else 1
    return Measure(c.get('metric', 'mesh_coverage'), None if at is None else float(at),
                   None if level is None else float(level), sign)


def _unit(m):
    return 's' if m.time_to is not None else 'pp' if m.metric in FRACTIONS or m.at is not None else ''


def _verb(m):
    if m.time_to is not None:
        return 'sooner than' if m.sign < 0 else 'later than'
    return 'above' if m.sign > 0 else 'below'


def _sample(trials, world, strategy, m):
    """A cell's values for a claim: (values, reached or None) over its ok trials that have them.

    Values are percent for fractions; with ``m.at`` the metric's coverage.csv value at that time
    (linear between rows; a trial that ends sooner has none); with ``m.time_to`` the time to the level
    and whether it was reached.
    """
    if m.at is None and m.time_to is None:
        return _values(trials, world, strategy, m.metric), None
    cell = _with_column(_ok(trials, world, strategy), m.metric)
    if m.time_to is not None:
        rows = _times_to(cell, m.metric, m.time_to)
        return np.array([r[1] for r in rows], dtype=float), np.array([r[2] for r in rows], dtype=bool)
    values = []
    for t in cell:
        c = curves.load_curve(t['dir'], (m.metric,))
        if c is not None and c[0][-1] >= m.at:
            values.append(float(np.interp(m.at, c[0], c[1][m.metric])))
    return np.array(values, dtype=float), None


def _times_to(cell, metric, level):
    """[(seed, time [s], reached)] of a cell's trials with a usable curve (:func:`curves.time_to`): what
    the time-to table and a ``time_to`` claim both read."""
    rows = []
    for t in cell:
        c = curves.load_curve(t['dir'], (metric,))
        if c is not None:
            rows.append((t['seed'], *curves.time_to(c, metric, level)))
    return rows


def _lower_median(x):
    return float(np.sort(x)[(len(x) - 1) // 2])


def _compare(trials, world, a, b, m):
    """a vs b in one world for measure m; ``missing`` lists cells with < 2 usable trials.

    ``diff`` is mean(a) - mean(b) (for ``time_to``: the difference of the lower medians [s]), ``p`` the
    one-sided test in the claim's direction, ``margin`` the difference in that direction.
    """
    (xa, ra), (xb, rb) = _sample(trials, world, a, m), _sample(trials, world, b, m)
    missing = [_missing(trials, world, s, x.size) for s, x in ((a, xa), (b, xb)) if x.size < 2]
    if missing:
        return {'missing': missing}
    if m.time_to is not None:
        diff = _lower_median(xa) - _lower_median(xb)
        p = logrank_sooner(xa, ra, xb, rb) if m.sign < 0 else logrank_sooner(xb, rb, xa, ra)
        ci = (math.nan, math.nan)
    else:
        diff = float(xa.mean() - xb.mean())
        p = welch(xa, xb)[1] if m.sign > 0 else welch(xb, xa)[1]
        ci = bootstrap_diff_ci(xa, xb)
    return {'missing': [], 'world': world, 'b': b, 'diff': diff, 'ci': ci, 'p': p, 'margin': m.sign * diff,
            'exact': m.time_to is None and np.ptp(xa) == 0 and np.ptp(xb) == 0}


def _compare_gap(trials, c, m):
    """The gap claim: (a - b) in ``world`` against (a - b) in ``than_world``, in the claim's direction."""
    cells = [(w, s) for w in (c['world'], c['than_world']) for s in (c['a'], c['b'])]
    xs = [_sample(trials, w, s, m)[0] for w, s in cells]
    missing = [_missing(trials, w, s, x.size) for (w, s), x in zip(cells, xs) if x.size < 2]
    if missing:
        return {'missing': missing}
    gap, p = welch_gap(*xs)
    if m.sign < 0:
        p = welch_gap(xs[2], xs[3], xs[0], xs[1])[1]
    return {'missing': [], 'world': c['world'], 'b': c['b'], 'diff': gap, 'p': p, 'margin': m.sign * gap,
            'ci': bootstrap_sum_ci(zip(xs, (1, -1, -1, 1))), 'exact': all(np.ptp(x) == 0 for x in xs)}


def claims(trials, paper, alpha=ALPHA):
    """Tests claims (the paper's, or a claims file's) on the ok trials.

    A ``beats`` claim (a above b in one world) holds when the one-sided test in the claim's direction
    gives p < alpha. A ``best`` claim (a above every strategy of ``against`` in every world of
    ``worlds``) holds when every one of those one-sided tests gives p < alpha (an intersection-union
    test: no multiplicity correction is needed); its ``p`` is the largest p, its difference the
    smallest margin. A ``gap`` claim says a's lead over b is larger in ``world`` than in
    ``than_world`` (a difference of differences). "Above" is the claim's ``direction``: ``higher`` (the
    default), ``lower``, or for ``time_to`` claims ``sooner`` (the default) or ``later``.

    Means are tested with Welch's t-test (:func:`welch`, :func:`welch_gap`), times to a level with the
    log-rank test (:func:`logrank_sooner`), which takes trials that never reach it as censored.

    Args:
        trials (list of dict): from :func:`load_trials`.
        paper (dict or None): from :func:`load_paper`; its ``claims`` are tested in order.
        alpha (float): significance level.

    Returns:
        list of dict: ``claim`` (text), ``kind``, ``metric`` (with ``@ T s`` or ``time to L %``),
        ``world``, ``a``, ``b``, ``unit`` ('pp', 's' or ''), ``diff`` (measured mean(a) - mean(b), or
        for time_to the difference of lower medians), ``diff_ci`` ((low, high) 95 % bootstrap; nan for
        time_to), ``paper_diff_pp`` (float or None), ``paper_in_ci`` (bool, or None when there is
        nothing to compare), ``p``, ``holds`` (bool, or None when not testable: a cell needed has < 2
        usable trials, or a ``best`` claim's world has no trials), ``why`` and ``tests``: every
        comparison the verdict rests on (a ``best`` claim has one per world and rival), each a dict of
        ``world``, ``b``, ``diff``, ``diff_ci``, ``p`` and ``holds``; empty when not testable, but
        for a ``best`` claim of which only some worlds have trials: those worlds' comparisons (``p``
        and ``diff`` are theirs, and ``why`` says so).

    Raises:
        ValueError: a claim of unknown kind, without the keys of its kind, or with a measure out of range.
    """
    out = []
    present = {t['world'] for t in trials}
    for c in (paper or {}).get('claims') or []:
        kind = c.get('kind', 'beats')
        if kind not in CLAIM_KEYS:
            raise ValueError('claim %r: unknown kind %r (%s)' % (c.get('text'), kind, ', '.join(CLAIM_KEYS)))
        lacking = [k for k in CLAIM_KEYS[kind] if k not in c]
        if lacking:
            raise ValueError('claim %r lacks %s' % (c.get('text'), ', '.join(lacking)))
        m = _measure(c)
        absent = []
        if kind == 'best':
            worlds, against = list(c['worlds']), [s for s in c['against'] if s != c['a']]
            # A sweep of some of the claim's worlds (a variant run in one world, ``--worlds``) still
            # tests it there; the claim as a whole stays untestable, and says where it was tested.
            # None of them: not testable, as any claim whose cells lack trials.
            absent = [w for w in worlds if w not in present]
            if len(absent) == len(worlds):
                absent = []
            tested = [w for w in worlds if w not in absent]
            tests = [_compare(trials, w, c['a'], b, m) for w in tested for b in against]
        elif kind == 'gap':
            worlds, against = ['%s vs %s' % (c['world'], c['than_world'])], [c['b']]
            tests = [_compare_gap(trials, c, m)]
        else:
            worlds, against = [c['world']], [c['b']]
            tests = [_compare(trials, c['world'], c['a'], c['b'], m)]
        paper_diff = c.get('difference_pp')
        label = m.metric + (' @ %g s' % m.at if m.at is not None else
                            ', time to %g %%' % m.time_to if m.time_to is not None else '')
        r = {'claim': c.get('text', ''), 'kind': kind, 'metric': label, 'world': ', '.join(worlds),
             'a': c['a'], 'b': ', '.join(against), 'unit': _unit(m), 'diff': math.nan, 'diff_ci': (math.nan, math.nan),
             'paper_diff_pp': None if paper_diff is None else float(paper_diff), 'paper_in_ci': None,
             'p': math.nan, 'holds': None, 'why': '', 'tests': []}
        missing = [x for t in tests for x in t['missing']]
        if missing:
            r['why'] = 'not testable: ' + '; '.join(dict.fromkeys(missing))
            out.append(r)
            continue
        worst = max(tests, key=lambda t: t['p'])
        closest = min(tests, key=lambda t: t['margin'])
        passed = [t['p'] < alpha for t in tests]
        failing = [t for t, ok in zip(tests, passed) if not ok]
        r.update(diff=closest['diff'], diff_ci=closest['ci'], p=worst['p'], holds=not failing,
                 tests=[{'world': t['world'], 'b': t['b'], 'diff': t['diff'], 'diff_ci': t['ci'], 'p': t['p'],
                         'holds': ok} for t, ok in zip(tests, passed)])
        if r['paper_diff_pp'] is not None and not math.isnan(closest['ci'][0]):
            lo, hi = closest['ci']
            r['paper_in_ci'] = bool(lo <= r['paper_diff_pp'] <= hi)
        where = (lambda t: '%s in %s' % (t['b'], t['world'])) if kind == 'best' else (lambda t: t['b'])
        what = ('the lead of %s over %s' % (c['a'], c['b'])) if kind == 'gap' else None
        unit = ' ' + r['unit'] if r['unit'] else ''
        if not failing:
            r['why'] = 'p = %.3g < %g' % (worst['p'], alpha)
            if kind == 'best':
                r['why'] += ' against all %d; closest: %s (%+.1f%s)' % (len(tests), where(closest),
                                                                      closest['diff'], unit)
        elif kind == 'gap':
            r['why'] = 'p = %.3g >= %g: %s not significantly %s in %s than in %s (%+.1f%s)' % (
                worst['p'], alpha, what, 'larger' if m.sign > 0 else 'smaller', c['world'], c['than_world'],
                closest['diff'], unit)
        else:
            r['why'] = '; '.join('p = %.3g >= %g: %s not significantly %s %s (%+.1f%s)'
                                 % (t['p'], alpha, c['a'], _verb(m), where(t), t['diff'], unit) for t in failing)
        if any(t['exact'] for t in tests):
            r['why'] += ' (constant samples, deterministic runs: exact comparison of the means)'
        if absent:
            r['why'] = 'not testable as a whole: no trials of %s; in %s alone it %s: %s' % (
                ', '.join(absent), ', '.join(tested), 'holds' if r['holds'] else 'does not hold', r['why'])
            r['holds'] = None
        out.append(r)
    return out


def _num(x, fmt='%.1f'):
    return 'n/a' if x is None or (isinstance(x, float) and math.isnan(x)) else fmt % x


def _cell(row, metric):
    if row is None:
        return '—'
    s, paper = row[metric], row['paper'][metric]
    value = '—' if s.n == 0 else '%s ± %s' % (_num(s.mean), _num(s.ci95))
    return '%s (paper %s)' % (value, _num(paper))


def _measured(diff, ci, unit):
    """A claim's measured difference with its unit and, when it has one, its 95 % interval."""
    if math.isnan(diff):
        return 'n/a'
    unit = ' ' + unit if unit else ''
    lo, hi = ci
    return '%+.1f%s' % (diff, unit) + ('' if math.isnan(lo) else ' [%+.1f, %+.1f]' % (lo, hi))


def _seed_text(seeds):
    if seeds and all(isinstance(s, int) for s in seeds) and seeds == list(range(seeds[0], seeds[-1] + 1)) \
            and len(seeds) > 2:
        return '%d–%d' % (seeds[0], seeds[-1])
    return ', '.join(str(s) for s in seeds)


def _variant_lines(trials):
    """table.md's lines on parameter variants (a sweep's ``--nbv-params``, a summary's ``nbv_params``):
    none when every trial ran nbv_planner's defaults."""
    variants = {}
    for t in trials:
        if t.get('nbv_params'):
            text = json.dumps(t['nbv_params'], sort_keys=True)
            variants.setdefault(t['strategy'], {}).setdefault(text, []).append(t)
    if not variants:
        return []
    lines = []
    for strategy, by_text in variants.items():
        for text, ts in by_text.items():
            lines.append('Parameter variant: %d %s trials ran with nbv_params %s (the other trials: the '
                         'defaults of config/nbv_planner.yaml).' % (len(ts), strategy, text))
    mixed = sorted({(t['world'], t['strategy']) for t in trials
                    if len({json.dumps(u.get('nbv_params'), sort_keys=True) for u in trials
                            if (u['world'], u['strategy']) == (t['world'], t['strategy'])}) > 1})
    if mixed:
        lines.append('**Cells mix trials of different parameters (%s): their means and curves are not of one '
                     'setting.**' % ', '.join('%s/%s' % c for c in mixed))
    return lines


def markdown(out_dir, trials, rows, claim_rows, others=(), other_strategies=None):
    """table.md text: per-metric tables, collisions and RTF, the claims, seeds and durations."""
    worlds = list(dict.fromkeys(r['world'] for r in rows))
    strategies = list(dict.fromkeys(r['strategy'] for r in rows))
    by_cell = {(r['world'], r['strategy']): r for r in rows}
    n_ok = sum(r['n_ok'] for r in rows)
    n_stopped = sum(r['n_interrupted'] for r in rows)
    seeds = sorted({t['seed'] for t in trials}, key=lambda s: (not isinstance(s, int), str(s).zfill(12)))
    durations = sorted({t.get('duration') for t in trials}, key=lambda d: (d is None, d or 0))
    dur_text = ', '.join('unknown' if d is None else '%g s' % d for d in durations)
    title = os.path.basename(os.path.abspath(out_dir))
    if others:
        title += ', with the trials of %s' % ', '.join(os.path.basename(os.path.abspath(o)) for o in others)
        if other_strategies is not None:
            title += ' (of those: %s)' % ', '.join(other_strategies)
    lines = ['# Sweep report: %s' % title, '',
             '%d trials (%d ok, %d failed%s); worlds: %s; strategies: %s.'
             % (len(trials), n_ok, len(trials) - n_ok - n_stopped,
                ', %d interrupted: not finished, they run when the sweep is resumed' % n_stopped if n_stopped else '',
                ', '.join(worlds), ', '.join(strategies)),
             '%d seeds (%s); sim duration: %s.' % (len(seeds), _seed_text(seeds), dur_text)]
    if len(durations) > 1:
        lines.append('**The trials have differing durations (%s): means and curves mix trials of '
                     'different lengths.**' % dur_text)
    lines += _variant_lines(trials)
    lines += ['', 'Cells: mean ± 95 % CI half-width (Student t over the ok seeds) [%]; failed trials are '
              'excluded. "paper": Table II of "Autonomous 3D Reconstruction with UAVs" (n/a: not available).']
    for metric in TABLE_METRICS:
        lines += ['', '## %s [%%]' % metric, '', '| strategy | %s |' % ' | '.join(worlds),
                  '|---|%s' % ('---|' * len(worlds))]
        lines += ['| %s | %s |' % (s, ' | '.join(_cell(by_cell.get((w, s)), metric) for w in worlds))
                  for s in strategies]
    lines += ['', '## Trials, collisions and real-time factor', '',
              '| world | strategy | ok | failed | collisions (sum) | collisions (max per trial) | RTF (mean) |',
              '|---|---|---|---|---|---|---|']
    lines += ['| %s | %s | %d | %d | %s | %s | %s |'
              % (r['world'], r['strategy'], r['n_ok'], r['n_failed'], _num(r['collisions_sum'], '%d'),
                 _num(r['collisions_max'], '%d'), _num(r['rtf'].mean, '%.2f')) for r in rows]
    lines += ['', '## The claims', '',
              'Δ = mean(a) − mean(b) in percentage points (pp), with a 95 %% percentile-bootstrap CI (for a '
              '"time to" claim: the difference of the lower medians in s; for a gap claim: the difference of '
              'the two worlds\' Δ); a claim holds when the one-sided test in its direction gives p < %g '
              '(Welch\'s t-test on means, the log-rank test on times to a level).' % ALPHA, '',
              '| claim | metric | world | a | b | measured Δ (95 % CI) | paper Δ [pp] | paper Δ in CI | p | verdict '
              '| why |',
              '|---|---|---|---|---|---|---|---|---|---|---|']
    verdicts = {True: 'holds', False: 'does not hold', None: 'not testable'}
    for c in claim_rows:
        measured = _measured(c['diff'], c['diff_ci'], c['unit'])
        in_ci = {True: 'yes', False: 'no', None: 'n/a'}[c['paper_in_ci']]
        lines.append('| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |' % (
            c['claim'], c['metric'], c['world'], c['a'], c['b'], measured, _num(c['paper_diff_pp'], '%g'), in_ci,
            _num(c['p'], '%.3g'), verdicts[c['holds']], c['why']))
    if not claim_rows:
        lines.append('| (no claims in the paper file) | | | | | | | | | | |')
    several = [c for c in claim_rows if len(c['tests']) > 1]
    if several:
        lines += ['', '## Every comparison of the claims that make several', '',
                  'A "best" claim holds when each of its one-sided tests does; the table above gives the '
                  'closest one and the largest p. Here is each, in the claim\'s order (Δ and p as above).', '',
                  '| claim | world | a | b | measured Δ (95 %% CI) | p | p < %g |' % ALPHA,
                  '|---|---|---|---|---|---|---|']
        for c in several:
            for t in c['tests']:
                lines.append('| %s | %s | %s | %s | %s | %s | %s |' % (
                    c['claim'], t['world'], c['a'], t['b'], _measured(t['diff'], t['diff_ci'], c['unit']),
                    _num(t['p'], '%.3g'), 'yes' if t['holds'] else 'no'))
    return '\n'.join(lines) + '\n'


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


def _curves(trials, world, strategy, metrics=TABLE_METRICS):
    """The usable coverage curves of a cell's ok trials."""
    return [c for c in (curves.load_curve(t['dir'], metrics) for t in _ok(trials, world, strategy)) if c is not None]


#: sim times [s] of the over-time table (the last column is each trial's end).
TIMES = (60.0, 120.0, 300.0)


def over_time(trials, metric, times=TIMES, paper=None):
    """Mean and 95 % CI of a metric at given sim times, per world x strategy, from coverage.csv.

    Returns:
        list of dict: ``world``, ``strategy``, ``n``, ``cells`` ([(time, mean, half_width or None)]
        in percent, only times every curve reaches).
    """
    out = []
    worlds, strategies = _layout(trials, paper)  # the paper's world order, as the other tables
    for w in worlds:
        for s in strategies:
            cs = _curves(trials, w, s, (metric,))
            if cs:
                out.append({'world': w, 'strategy': s, 'n': len(cs), 'cells': curves.at_times(cs, metric, times)})
    return out


def over_time_markdown(trials, metrics=('mesh_coverage', 'target_completeness'), times=TIMES, paper=None):
    """The markdown section of :func:`over_time` for the given metrics."""
    lines = ['', '## Over time', '', 'Mean ± 95 % CI half-width [%] at the given sim time (the last column: '
             'the end of the trials), from coverage.csv. Fig. 6 is `curves_<world>.png`.']
    for metric in metrics:
        rows = over_time(_with_column(trials, metric), metric, times, paper)
        if not rows:
            continue
        lines += ['', '### %s [%%]' % metric, '']
        heads = ['%g s' % g for g, _, _ in max((r['cells'] for r in rows), key=len)]
        lines += ['| world | strategy | n | %s |' % ' | '.join(heads), '|---|---|---|%s' % ('---|' * len(heads))]
        for r in rows:
            cells = ['%.1f ± %s' % (m, 'n/a' if h is None else '%.1f' % h) for _, m, h in r['cells']]
            cells += [''] * (len(heads) - len(cells))
            lines.append('| %s | %s | %d | %s |' % (r['world'], r['strategy'], r['n'], ' | '.join(cells)))
    return lines



#: The metric and level [%] of the time-to table: when a strategy has most of the targets' surfaces.
TIME_TO = ('target_recall_10cm', 90.0)
#: Metrics of the over-time table, each shown when the trials' coverage.csv have its column.
OVER_TIME_METRICS = ('mesh_coverage', 'target_completeness', 'target_recall_5cm', 'target_recall_10cm',
                     'target_fscore_5cm')


def _with_column(trials, metric):
    return [t for t in trials if metric in curves.columns(t['dir'])]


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
    trials = _with_column(trials, metric)
    worlds, strategies = _layout(trials, paper) if trials else ([], [])
    for w in worlds:
        for s in strategies:
            rows = _times_to(_ok(trials, w, s), metric, level)
            if not rows:
                continue
            rows.sort(key=lambda r: (isinstance(r[0], str), r[0]))
            ordered = sorted(rows, key=lambda r: (r[1], not r[2]))
            k = (len(ordered) - 1) // 2                       # the lower median: no averaging of a bound
            out.append({'world': w, 'strategy': s, 'n': len(rows), 'reached': sum(r[2] for r in rows),
                        'median': ordered[k][1], 'median_censored': any(not r[2] for r in ordered[:k + 1]),
                        'times': rows})
    return out


def time_to_markdown(trials, metric=TIME_TO[0], level=TIME_TO[1], paper=None):
    """The markdown section of :func:`time_to` (empty when no trial has the metric's column)."""
    rows = time_to(trials, metric, level, paper)
    if not rows:
        return []
    lines = ['', '## Time to %g %% %s' % (level, metric), '',
             'Sim time [s] of the first coverage.csv row at or above %g %%. A trial that never gets there '
             'counts with its end time, marked "≥": a lower bound (right-censored), and so is a median '
             'marked "≥". The median of an even n is the lower one.' % level, '',
             '| world | strategy | n | reached | median [s] | per seed [s] |', '|---|---|---|---|---|---|']
    for r in rows:
        per = ', '.join('%s%.0f' % ('' if ok else '≥', t) for _, t, ok in r['times'])
        lines.append('| %s | %s | %d | %d | %s%.0f | %s |' % (r['world'], r['strategy'], r['n'], r['reached'],
                                                             '≥' if r['median_censored'] else '', r['median'], per))
    return lines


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


def write_report(out_dir, paper_path=None, claim_paths=(), others=(), worlds=None, other_strategies=None):
    """Writes table.md, table.csv and the figures of a sweep directory, each atomically.

    Args:
        out_dir (str): the sweep directory.
        paper_path (str or None): the paper file; None for config/paper_table2.yaml.
        claim_paths (iterable of str): more claims files (the paper file's format; their ``table2`` is
            not read), tested after the paper's claims, e.g. config/view_gain_claims.yaml.
        others (iterable of str): other sweep directories whose trials enter the tables and claims
            beside out_dir's (read only; the report is written into out_dir, with figures of the
            worlds out_dir has).
        worlds, other_strategies: filters, as :func:`load_sweeps`.

    Returns:
        list of str: the paths written.

    Raises:
        ValueError: no trials under out_dir, a malformed summary.json or paper file.
        OSError: a file cannot be read or written.
    """
    trials = load_sweeps(out_dir, others, worlds, other_strategies)
    if not trials:
        raise ValueError(no_trials(out_dir) if worlds is None else
                         'no trials of %s under %s' % (', '.join(worlds), ', '.join((out_dir,) + tuple(others))))
    paper = load_paper(paper_path)
    paper = dict(paper, claims=list(paper['claims']) + [c for path in claim_paths for c in load_paper(path)['claims']])
    rows = table(trials, paper)
    paths = []
    md = (markdown(out_dir, trials, rows, claims(trials, paper), others, other_strategies)
          + '\n'.join(over_time_markdown(trials, metrics=OVER_TIME_METRICS, paper=paper)
                      + time_to_markdown(trials, paper=paper)) + '\n')
    for name, text in (('table.md', md),
                       ('table.csv', csv_text(rows))):
        paths.append(os.path.join(out_dir, name))
        write_atomic(paths[-1], text)
    worlds, strategies = _layout(trials, paper)
    own = {t['world'] for t in trials if t['sweep'] == out_dir}
    for world in (w for w in worlds if w in own):  # another sweep's worlds have their figures there
        paths += curves.plot_world({s: _curves(trials, world, s) for s in strategies}, world, out_dir, strategies)
    return paths


def main(argv=None):
    """``python -m uav_explorer.report DIR [--paper FILE]``: writes the report, prints the paths."""
    parser = argparse.ArgumentParser(prog='python -m uav_explorer.report',
                                     description='Tables, claims and coverage curves of a sweep directory.')
    parser.add_argument('dir', metavar='DIR', help='the sweep: DIR/<world>/<strategy>/<seed>/summary.json')
    parser.add_argument('--paper', metavar='FILE', help="paper cells and claims (default: the package's config/%s)"
                        % PAPER_FILE)
    parser.add_argument('--claims', metavar='FILE', action='append', default=[],
                        help='more claims to test, in the paper file\'s format (repeatable; e.g. the package\'s '
                        'config/view_gain_claims.yaml)')
    parser.add_argument('--with', dest='others', metavar='DIR', action='append', default=[],
                        help='another sweep whose trials enter the tables and claims beside DIR\'s, read only '
                        '(repeatable; e.g. docs/reproduction for the paper\'s rooms)')
    parser.add_argument('--worlds', nargs='+', metavar='WORLD',
                        help='only these worlds\' trials (of DIR and of the --with sweeps)')
    parser.add_argument('--with-strategies', nargs='+', metavar='STRATEGY',
                        help='of the --with sweeps, only these strategies\' trials: the baselines, beside a '
                        'parameter variant in DIR (sweep --nbv-params) of a strategy they also hold')
    args = parser.parse_args(argv)
    if args.with_strategies and not args.others:
        parser.error('--with-strategies filters the --with sweeps: give at least one --with DIR')
    logging.basicConfig(level=logging.WARNING, format='%(levelname)s %(name)s: %(message)s')
    for folder in [args.dir] + args.others:
        if not os.path.isdir(folder):
            raise SystemExit('report: %s is not a directory' % folder)
    try:
        paths = write_report(args.dir, args.paper, args.claims, args.others, args.worlds, args.with_strategies)
    except (OSError, ValueError) as e:
        raise SystemExit('report: %s' % e) from None
    for path in paths:
        print(path)


if __name__ == '__main__':
    main()
