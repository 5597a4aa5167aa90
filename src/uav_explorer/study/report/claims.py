"""Claims put to a test: a claims file's comparisons (beats, best, gap) of one measure between strategies
and worlds, each with its effect, its interval and its p-value. ROS-free.

A claim's measure is a summary.json metric, a coverage.csv value at a sim time (``at``), or the time to
a level (``time_to``, right-censored). A claim holds when the one-sided test in the claim's direction
gives p < :data:`ALPHA`."""
import math
from collections import namedtuple

import numpy as np

from uav_explorer.study.report import curves
from uav_explorer.study.report.stats import (bootstrap_diff_ci, bootstrap_median_diff_ci, bootstrap_sum_ci, holm,
                                             logrank_sooner, welch, welch_gap)
from uav_explorer.study.report.trials import FRACTIONS, cell_values, missing_reason, ok_trials


#: Significance level of the claims' one-sided tests.
ALPHA = 0.05


#: The keys a claim of each kind needs (config/paper_table2.yaml, config/view_gain_claims.yaml).
CLAIM_KEYS = {'beats': ('world', 'a', 'b'), 'best': ('worlds', 'a', 'against'),
              'gap': ('world', 'than_world', 'a', 'b')}


#: A claim's measure: ``metric`` from summary.json; at a sim time ``at`` [s] from coverage.csv; or the
#: time [s] to reach ``time_to`` [%] of it (coverage.csv, right-censored). ``sign`` is +1 when the claim
#: says a is higher (the default; for ``time_to``, -1: a is sooner), -1 when it says a is lower.
Measure = namedtuple('Measure', 'metric at time_to sign')


def measure(c):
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


def unit_of(m):
    return 's' if m.time_to is not None else 'pp' if m.metric in FRACTIONS or m.at is not None else ''


def verb_of(m):
    if m.time_to is not None:
        return 'sooner than' if m.sign < 0 else 'later than'
    return 'above' if m.sign > 0 else 'below'


def sample(trials, world, strategy, m):
    """A cell's values for a claim: (values, reached or None) over its ok trials that have them.

    Values are percent for fractions; with ``m.at`` the metric's coverage.csv value at that time
    (linear between rows; a trial that ends sooner has none); with ``m.time_to`` the time to the level
    and whether it was reached.
    """
    if m.at is None and m.time_to is None:
        return cell_values(trials, world, strategy, m.metric), None
    cell = with_column(ok_trials(trials, world, strategy), m.metric)
    if m.time_to is not None:
        rows = times_to(cell, m.metric, m.time_to)
        return np.array([r[1] for r in rows], dtype=float), np.array([r[2] for r in rows], dtype=bool)
    values = []
    for t in cell:
        c = curves.load_curve(t['dir'], (m.metric,))
        if c is not None and c[0][-1] >= m.at:
            values.append(float(np.interp(m.at, c[0], c[1][m.metric])))
    return np.array(values, dtype=float), None


def times_to(cell, metric, level):
    """[(seed, time [s], reached)] of a cell's trials with a usable curve (:func:`curves.time_to`): what
    the time-to table and a ``time_to`` claim both read."""
    rows = []
    for t in cell:
        c = curves.load_curve(t['dir'], (metric,))
        if c is not None:
            rows.append((t['seed'], *curves.time_to(c, metric, level)))
    return rows


def lower_median(x):
    return float(np.sort(x)[(len(x) - 1) // 2])


def compare(trials, world, a, b, m, intervals=False):
    """a vs b in one world for measure m; ``missing`` lists cells with < 2 usable trials.

    ``diff`` is mean(a) - mean(b) (for ``time_to``: the difference of the lower medians [s]), ``p`` the
    one-sided test in the claim's direction, ``margin`` the difference in that direction. With
    ``intervals`` a ``time_to`` difference gets its bootstrap interval too (a pre-registered family's
    claims report every effect with one).
    """
    (xa, ra), (xb, rb) = sample(trials, world, a, m), sample(trials, world, b, m)
    missing = [missing_reason(trials, world, s, x.size) for s, x in ((a, xa), (b, xb)) if x.size < 2]
    if missing:
        return {'missing': missing}
    if m.time_to is not None:
        diff = lower_median(xa) - lower_median(xb)
        p = logrank_sooner(xa, ra, xb, rb) if m.sign < 0 else logrank_sooner(xb, rb, xa, ra)
        ci = bootstrap_median_diff_ci(xa, xb) if intervals else (math.nan, math.nan)
    else:
        diff = float(xa.mean() - xb.mean())
        p = welch(xa, xb)[1] if m.sign > 0 else welch(xb, xa)[1]
        ci = bootstrap_diff_ci(xa, xb)
    return {'missing': [], 'world': world, 'b': b, 'diff': diff, 'ci': ci, 'p': p, 'margin': m.sign * diff,
            'exact': m.time_to is None and np.ptp(xa) == 0 and np.ptp(xb) == 0}


def compare_gap(trials, c, m):
    """The gap claim: (a - b) in ``world`` against (a - b) in ``than_world``, in the claim's direction."""
    cells = [(w, s) for w in (c['world'], c['than_world']) for s in (c['a'], c['b'])]
    xs = [sample(trials, w, s, m)[0] for w, s in cells]
    missing = [missing_reason(trials, w, s, x.size) for (w, s), x in zip(cells, xs) if x.size < 2]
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
        m = measure(c)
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
            tests = [compare(trials, w, c['a'], b, m, bool(c.get('family'))) for w in tested for b in against]
        elif kind == 'gap':
            worlds, against = ['%s vs %s' % (c['world'], c['than_world'])], [c['b']]
            tests = [compare_gap(trials, c, m)]
        else:
            worlds, against = [c['world']], [c['b']]
            tests = [compare(trials, c['world'], c['a'], c['b'], m, bool(c.get('family')))]
        paper_diff = c.get('difference_pp')
        label = m.metric + (' @ %g s' % m.at if m.at is not None else
                            ', time to %g %%' % m.time_to if m.time_to is not None else '')
        r = {'claim': c.get('text', ''), 'kind': kind, 'metric': label, 'world': ', '.join(worlds),
             'family': c.get('family'), 'p_holm': None,
             'a': c['a'], 'b': ', '.join(against), 'unit': unit_of(m), 'diff': math.nan, 'diff_ci': (math.nan, math.nan),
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
                                 % (t['p'], alpha, c['a'], verb_of(m), where(t), t['diff'], unit) for t in failing)
        if any(t['exact'] for t in tests):
            r['why'] += ' (constant samples, deterministic runs: exact comparison of the means)'
        if absent:
            r['why'] = 'not testable as a whole: no trials of %s; in %s alone it %s: %s' % (
                ', '.join(absent), ', '.join(tested), 'holds' if r['holds'] else 'does not hold', r['why'])
            r['holds'] = None
        out.append(r)
    return family_wise(out, alpha)


def family_wise(rows, alpha=ALPHA):
    """A pre-registered file's claims (``family``) judged together: Holm-Bonferroni over every claim of
    the family, as pre-registered; a claim that could not be tested (no trials, say) enters the
    correction with p = 1, so missing data never makes the others' correction milder, and keeps its
    verdict "not testable". A tested claim holds when its adjusted p (``p_holm``) < alpha. Claims
    without a family keep their verdicts."""
    for family in dict.fromkeys(r['family'] for r in rows if r.get('family')):
        members = [r for r in rows if r.get('family') == family]
        tested = [r['holds'] is not None and not math.isnan(r['p']) for r in members]
        adjusted_all = holm([r['p'] if t else 1.0 for r, t in zip(members, tested)])
        for r, t, adjusted in zip(members, tested, adjusted_all):
            if not t:
                continue
            r['p_holm'] = adjusted
            raw = r['holds']
            r['holds'] = adjusted < alpha
            r['why'] = 'Holm-adjusted p = %.3g over the %d claims of %s (%d tested; %s): %s' % (
                adjusted, len(members), family, sum(tested), 'holds' if r['holds'] else 'does not hold' if raw
                else 'fails already before the correction', r['why'])
    return rows


def with_column(trials, metric):
    return [t for t in trials if metric in curves.columns(t['dir'])]
