"""The sweep report: ``python -m uav_explorer.study.report DIR``. ROS-free.

:func:`write_report` turns a sweep directory DIR into::

    DIR/table.md                     the tables and claims, for a human
    DIR/table.csv                    world,strategy,metric,n,mean,ci95,paper - one row per cell and metric
    DIR/curves_<world>.png           mesh coverage vs sim time (the paper's Fig. 6), mean and 95 % CI band
    DIR/completeness_<world>.png     target and surface completeness vs sim time, the same way
    DIR/recall_<world>.png           target recall at 10 cm vs sim time, every strategy, the same way
                                     (both drawn by :mod:`uav_explorer.study.report.curves`)
    DIR/failures_<world>.png         every seed's target recall at 10 cm, a panel per strategy, the
                                     failure cases marked (:mod:`uav_explorer.study.report.failures`)

Conventions: fractions in percent, differences in percentage points (pp); 95 % intervals (Student t
over seeds for a mean, a percentile bootstrap for a difference of means); a claim holds when its
one-sided test gives p < :data:`uav_explorer.study.report.claims.ALPHA`."""
import argparse
import logging
import os

from uav_explorer.core.files import write_atomic
from uav_explorer.evaluation.trial_dir import no_trials
from uav_explorer.study.report import curves, failures
from uav_explorer.study.report.claims import claims, with_column
from uav_explorer.study.report.markdown import change_markdown, markdown, over_time_markdown, time_to_markdown
from uav_explorer.study.report.tables import OVER_TIME_METRICS, TIME_TO, cell_curves, csv_text, ok_trials, table
from uav_explorer.study.report.trials import PAPER_FILE, layout, load_paper, load_sweeps


def write_report(out_dir, paper_path=None, claim_paths=(), others=(), worlds=None, other_strategies=None,
                 added=False):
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
        added (bool): out_dir's trials are added to the other sweeps' (more seeds of their cells):
            table.md also judges every claim without them and says which verdicts they change.

    Returns:
        list of str: the paths written.

    Raises:
        ValueError: no trials under out_dir, a malformed summary.json or paper file; ``added`` without
            a trial in the other sweeps.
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
    judged = claims(trials, paper)
    change = []
    if added:
        before = [t for t in trials if t['sweep'] != out_dir]
        if not before:
            raise ValueError('nothing to add %s to: the other sweeps (%s) have no trials%s' % (
                out_dir, ', '.join(others) or 'none given', '' if worlds is None else ' of ' + ', '.join(worlds)))
        n_ok = lambda ts: sum(t.get('status') == 'ok' for t in ts)
        change = change_markdown(os.path.basename(os.path.abspath(out_dir)), claims(before, paper), judged,
                                 n_ok(before), n_ok(trials) - n_ok(before))
    md = (markdown(out_dir, trials, rows, judged, others, other_strategies)
          + '\n'.join(change + over_time_markdown(trials, metrics=OVER_TIME_METRICS, paper=paper)
                      + time_to_markdown(trials, paper=paper) + failures.markdown(trials, *TIME_TO, paper=paper))
          + '\n')
    for name, text in (('table.md', md),
                       ('table.csv', csv_text(rows))):
        paths.append(os.path.join(out_dir, name))
        write_atomic(paths[-1], text)
    worlds, strategies = layout(trials, paper)
    own = {t['world'] for t in trials if t['sweep'] == out_dir}
    for world in (w for w in worlds if w in own):  # another sweep's worlds have their figures there
        paths += curves.plot_world({s: cell_curves(trials, world, s) for s in strategies}, world, out_dir, strategies)
        paths += curves.plot_recall({s: recall_curves(trials, world, s) for s in strategies}, world, out_dir,
                                    strategies, *TIME_TO)
        paths += failures.plot(trials, world, out_dir, strategies, *TIME_TO)
    return paths


def recall_curves(trials, world, strategy, metric=TIME_TO[0]):
    """The target-recall curves (the time-to table's metric) of a cell's ok trials that have the column
    (records kept before it existed do not)."""
    out = []
    for t in with_column(ok_trials(trials, world, strategy), metric):
        c = curves.load_curve(t['dir'], (metric,))
        if c is not None:
            out.append(c)
    return out


def parser():
    """The command's argument parser (``python -m uav_explorer.study.report DIR [--paper FILE] ...``)."""
    ap = argparse.ArgumentParser(prog='python -m uav_explorer.study.report',
                                 description='Tables, claims and coverage curves of a sweep directory.')
    ap.add_argument('dir', metavar='DIR', help='the sweep: DIR/<world>/<strategy>/<seed>/summary.json')
    ap.add_argument('--paper', metavar='FILE', help="paper cells and claims (default: the package's config/%s)"
                    % PAPER_FILE)
    ap.add_argument('--claims', metavar='FILE', action='append', default=[],
                    help='more claims to test, in the paper file\'s format (repeatable; e.g. the package\'s '
                    'config/view_gain_claims.yaml)')
    ap.add_argument('--with', dest='others', metavar='DIR', action='append', default=[],
                    help='another sweep whose trials enter the tables and claims beside DIR\'s, read only '
                    '(repeatable; e.g. docs/reproduction for the paper\'s rooms)')
    ap.add_argument('--worlds', nargs='+', metavar='WORLD',
                    help='only these worlds\' trials (of DIR and of the --with sweeps)')
    ap.add_argument('--with-strategies', nargs='+', metavar='STRATEGY',
                    help='of the --with sweeps, only these strategies\' trials: the baselines, beside a '
                    'parameter variant in DIR (sweep --nbv-params) of a strategy they also hold')
    ap.add_argument('--added', action='store_true',
                    help='DIR holds more seeds of the --with sweeps\' cells: also judge every claim without '
                    'DIR\'s trials and say which verdicts they change')
    return ap


def main(argv=None):
    """``python -m uav_explorer.study.report DIR [--paper FILE]``: writes the report, prints the paths."""
    ap = parser()
    args = ap.parse_args(argv)
    if args.with_strategies and not args.others:
        ap.error('--with-strategies filters the --with sweeps: give at least one --with DIR')
    if args.added and not args.others:
        ap.error('--added judges DIR\'s trials as added to the --with sweeps\': give at least one --with DIR')
    logging.basicConfig(level=logging.WARNING, format='%(levelname)s %(name)s: %(message)s')
    for folder in [args.dir] + args.others:
        if not os.path.isdir(folder):
            raise SystemExit('report: %s is not a directory' % folder)
    try:
        paths = write_report(args.dir, args.paper, args.claims, args.others, args.worlds, args.with_strategies,
                             args.added)
    except (OSError, ValueError) as e:
        raise SystemExit('report: %s' % e) from None
    for path in paths:
        print(path)
