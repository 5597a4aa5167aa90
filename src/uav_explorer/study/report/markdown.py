"""table.md: the report's tables and claims as Markdown, for a human. ROS-free."""
import json
import math
import os

from uav_explorer.study.report.claims import ALPHA
from uav_explorer.study.report.claims import with_column
from uav_explorer.study.report.stats import planning_cell
from uav_explorer.study.report.tables import TABLE_METRICS, TIMES, TIME_TO, over_time, time_to
from uav_explorer.study.report.trials import ok_trials, planning_timings


VERDICTS = {True: 'holds', False: 'does not hold', None: 'not testable'}  # a claim's ``holds``, in words


def _num(x, fmt='%.1f'):
    return 'n/a' if x is None or (isinstance(x, float) and math.isnan(x)) else fmt % x


def _mean_ci(s):
    """A cell's :data:`~uav_explorer.study.report.tables.Stat` as "mean ± CI half-width" ("—": no trial)."""
    return '—' if s.n == 0 else '%s ± %s' % (_num(s.mean), _num(s.ci95))


def _cell(row, metric):
    if row is None:
        return '—'
    return '%s (paper %s)' % (_mean_ci(row[metric]), _num(row['paper'][metric]))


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
    lines += effort_markdown(trials, rows)
    lines += ['', '## The claims', '',
              'Δ = mean(a) − mean(b) in percentage points (pp), with a 95 %% percentile-bootstrap CI (for a '
              '"time to" claim: the difference of the lower medians in s; for a gap claim: the difference of '
              'the two worlds\' Δ); a claim holds when the one-sided test in its direction gives p < %g '
              '(Welch\'s t-test on means, the log-rank test on times to a level).' % ALPHA, '',
              '| claim | metric | world | a | b | measured Δ (95 % CI) | paper Δ [pp] | paper Δ in CI | p | verdict '
              '| why |',
              '|---|---|---|---|---|---|---|---|---|---|---|']
    for c in claim_rows:
        measured = _measured(c['diff'], c['diff_ci'], c['unit'])
        in_ci = {True: 'yes', False: 'no', None: 'n/a'}[c['paper_in_ci']]
        lines.append('| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |' % (
            c['claim'], c['metric'], c['world'], c['a'], c['b'], measured, _num(c['paper_diff_pp'], '%g'), in_ci,
            _num(c['p'], '%.3g'), VERDICTS[c['holds']], c['why']))
    if not claim_rows:
        lines.append('| (no claims in the paper file) | | | | | | | | | | |')
    for family in dict.fromkeys(c['family'] for c in claim_rows if c.get('family')):
        rows_f = [c for c in claim_rows if c.get('family') == family]
        lines += ['', '## Pre-registered claims: %s (Holm–Bonferroni over its %d claims)' % (family, len(rows_f)), '',
                  'Each claim one-sided at %g after the family-wise correction; its effect is the comparison the '
                  'verdict rests on (for a claim over several worlds or rivals: the closest one), with its 95 %% '
                  'bootstrap interval.' % ALPHA, '',
                  '| claim | world | effect (95 % CI) | p | p (Holm) | verdict |', '|---|---|---|---|---|---|']
        lines += ['| %s | %s | %s | %s | %s | %s |' % (c['claim'], c['world'], _measured(c['diff'], c['diff_ci'], c['unit']),
                                                    _num(c['p'], '%.3g'), _num(c['p_holm'], '%.3g'),
                                                    VERDICTS[c['holds']]) for c in rows_f]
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


def over_time_markdown(trials, metrics=('mesh_coverage', 'target_completeness'), times=TIMES, paper=None):
    """The markdown section of :func:`over_time` for the given metrics."""
    lines = ['', '## Over time', '', 'Mean ± 95 % CI half-width [%] at the given sim time (the last column: '
             'the end of the trials), from coverage.csv. Fig. 6 is `curves_<world>.png`.']
    for metric in metrics:
        rows = over_time(with_column(trials, metric), metric, times, paper)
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


def effort_markdown(trials, rows):
    """table.md's section on what a strategy spends: path length, and (for trials that record it) the
    planning time per decision, the planner thread's CPU time, over the cell's trials as
    :func:`~uav_explorer.study.report.stats.planning_cell` says it. Planning time depends on the
    machine; its columns say so."""
    timed = bool(planning_timings(trials))
    head = '| world | strategy | path length [m] |'
    rule = '|---|---|---|'
    if timed:
        head += ' trials timed | decisions (median) | planning time, median [ms] | planning time, largest p95 [ms] |'
        rule += '---|---|---|---|'
    lines = ['', '## Path length and planning time', '',
             'Path length: mean ± 95 % CI half-width over the ok trials [m].' + (
                 ' Planning time: the planner thread\'s CPU time per decision, each trial\'s median and p95 '
                 '(summary.json\'s planning_time_ms); here, over the cell\'s ok trials that record it, the median '
                 'of their decision counts and of their medians, and the largest p95 ("—": none do, records '
                 'older than the column). It depends on the machine (versions.cpu).' if timed else ''),
             '', head, rule]
    for r in rows:
        line = '| %s | %s | %s |' % (r['world'], r['strategy'], _mean_ci(r['path_length_m']))
        if timed:
            cell = planning_cell(planning_timings(ok_trials(trials, r['world'], r['strategy'])))
            if cell:
                line += ' %d | %s | %s | %s |' % (cell['trials'], _num(cell['decisions'], '%.0f'),
                                                  _num(cell['median']), _num(cell['p95']))
            else:
                line += ' 0 | — | — | — |'
        lines.append(line)
    return lines


def change_markdown(name, before, after, n_before, n_added):
    """The section "What <name>'s trials change": every claim judged on the other sweeps' trials alone
    (``before``) and with ``name``'s trials added (``after``), both from :func:`claims` over the same
    claims, side by side, each verdict with the p it rests on (a family's Holm-adjusted p)."""

    def p_of(c):
        return c['p_holm'] if c.get('p_holm') is not None else c['p']

    changed = [(b, a) for b, a in zip(before, after) if b['holds'] != a['holds']]
    lines = ['', "## What %s's trials change" % name, '',
             'Every claim judged twice: on the trials of the other sweeps alone (%d ok) and with the %d ok '
             'trials of %s added. p is the one the verdict rests on (for a pre-registered family: after '
             'Holm–Bonferroni). %d of %d verdicts change%s' % (
                 n_before, n_added, name, len(changed), len(after),
                 (': ' + '; '.join('"%s" %s → %s' % (a['claim'], VERDICTS[b['holds']], VERDICTS[a['holds']])
                                   for b, a in changed) + '.') if changed else '.'), '',
             '| claim | world | effect without (95 % CI) | p without | verdict without | effect with (95 % CI) '
             '| p with | verdict with |', '|---|---|---|---|---|---|---|---|']
    for b, a in zip(before, after):
        lines.append('| %s | %s | %s | %s | %s | %s | %s | %s |' % (
            a['claim'], a['world'], _measured(b['diff'], b['diff_ci'], b['unit']), _num(p_of(b), '%.3g'),
            VERDICTS[b['holds']], _measured(a['diff'], a['diff_ci'], a['unit']), _num(p_of(a), '%.3g'),
            ('**%s**' if b['holds'] != a['holds'] else '%s') % VERDICTS[a['holds']]))
    return lines
