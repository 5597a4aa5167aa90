"""The sweep report (uav_explorer.study.report): statistics, the paper's claims, table.md/table.csv, figures."""
import csv
import json
import math
import os

import numpy as np
import pytest

from uav_explorer.study.report import claims as report_claims
from uav_explorer.study.report import cli as report_cli
from uav_explorer.study.report import markdown as report_md
from uav_explorer.study.report import stats as report_stats
from uav_explorer.study.report import tables as report_tables
from uav_explorer.study.report import trials as report_trials
from uav_explorer.core import resources
FR_SINGLE = [0.90, 0.92, 0.94]    # single_target/frontier_random: 92.0 ± 4.3027 * 2 / sqrt(3) = 5.0 %


def add_trial(root, world, strategy, seed, status='ok', duration=570.0, curve=True, **metrics):
    """A trial directory with summary.json and a short coverage.csv ramping up to mesh_coverage."""
    folder = root / world / strategy / str(seed)
    folder.mkdir(parents=True)
    summary = {'status': status, 'reason': '' if status == 'ok' else 'sim died', 'world': world,
               'strategy': strategy, 'seed': seed, 'duration': duration, 'collisions': 0, 'rtf': 2.5}
    summary.update(metrics)
    (folder / 'summary.json').write_text(json.dumps(summary))
    if curve:
        end = metrics.get('mesh_coverage', 0.5)
        lines = ['t,mesh_coverage,cell_coverage,surface_completeness,target_completeness,surface_accuracy,'
                 'occupied_voxels,collisions,path_length_m,replans',
                 '0.25,,,,,,,,,']                       # early rows may be empty
        lines += ['%g,%g,%g,%g,%g,1,100,0,%g,1' % (t, end * t / 10, end * t / 10, 0.5 * t / 10, 0.6 * t / 10, t)
                  for t in np.arange(0.5, 10.01, 0.25)]
        (folder / 'coverage.csv').write_text('\n'.join(lines) + '\n')
    return folder


def sweep(root, cells, **kw):
    """cells: {(world, strategy): [mesh_coverage per seed]}."""
    for (world, strategy), values in cells.items():
        for seed, v in enumerate(values):
            add_trial(root, world, strategy, seed, mesh_coverage=v, target_completeness=v - 0.1,
                      surface_completeness=v - 0.2, **kw)
    return report_trials.load_trials(str(root))


def by_text(claims, word):
    return next(c for c in claims if word in c['claim'])


# -- statistics ---------------------------------------------------------------------------------------

def test_mean_ci_hand_values():
    mean, half = report_stats.mean_ci([1, 2, 3])
    assert mean == pytest.approx(2.0) and half == pytest.approx(4.302653 / math.sqrt(3), abs=1e-4)
    assert half == pytest.approx(2.4841, abs=1e-4)
    assert report_stats.mean_ci([1, 2, 3], level=0.90)[1] == pytest.approx(2.919986 / math.sqrt(3), abs=1e-4)
    mean, half = report_stats.mean_ci([4.0])
    assert mean == 4.0 and math.isnan(half)
    assert all(math.isnan(v) for v in report_stats.mean_ci([]))


def test_welch_larger_equal_and_constant_samples():
    diff, p = report_stats.welch([10, 11, 12, 13], [1, 2, 3, 4])
    assert diff == pytest.approx(9.0) and p < 0.05
    # one-sided: the reversed question is answered "no", equal samples give p = 0.5
    assert report_stats.welch([1, 2, 3, 4], [10, 11, 12, 13])[1] > 0.95
    assert report_stats.welch([1, 2, 3], [1, 2, 3]) == (0.0, pytest.approx(0.5))
    # identical deterministic runs: 0/0 in the t statistic, the means decide exactly
    assert report_stats.welch([0.7] * 5, [0.6] * 5) == (pytest.approx(0.1), 0.0)
    assert report_stats.welch([0.6] * 5, [0.7] * 5)[1] == 1.0
    assert report_stats.welch([0.7] * 5, [0.7] * 5) == (0.0, 1.0)
    assert math.isnan(report_stats.welch([1.0], [0.0, 1.0])[1])


def test_bootstrap_ci_is_reproducible_and_covers_the_difference():
    a, b = [95, 96, 97], [84, 85, 86]
    lo, hi = report_stats.bootstrap_diff_ci(a, b)
    assert lo < 11 < hi and 9.6 <= lo and hi <= 12.4          # resampled means stay within 95..97, 84..86
    assert report_stats.bootstrap_diff_ci(a, b) == (lo, hi)
    assert report_stats.bootstrap_diff_ci([0.7] * 4, [0.6] * 4) == pytest.approx((0.1, 0.1))


# -- claims -------------------------------------------------------------------------------------------

def test_claims_hold_when_the_data_say_so(tmp_path):
    cells = {('single_target', 'frontier_random'): [0.95, 0.96, 0.97],
             ('single_target', 'random_walk'): [0.84, 0.85, 0.86],
             ('single_target', 'frontier'): [0.90, 0.91, 0.92],
             ('single_target', 'predefined'): [0.99, 0.99, 0.99],
             ('multiple_targets', 'frontier'): [0.80, 0.81, 0.82],
             ('multiple_targets', 'random_walk'): [0.80, 0.81, 0.82],   # no advantage here
             ('multiple_targets', 'frontier_random'): [0.85, 0.86, 0.87],
             ('multiple_targets', 'predefined'): [0.90, 0.91, 0.92]}
    result = report_claims.claims(sweep(tmp_path, cells), report_trials.load_paper())
    assert len(result) == 3
    first = by_text(result, 'frontier_random beats')
    assert first['holds'] is True and first['p'] < 0.05
    assert first['diff'] == pytest.approx(11.0) and first['paper_diff_pp'] == 11.13
    assert first['paper_in_ci'] is True
    second = by_text(result, 'frontier beats')
    assert second['holds'] is False and second['p'] == pytest.approx(0.5)
    assert second['paper_in_ci'] is False                    # measured 0 pp, paper 3.77 pp
    best = by_text(result, 'predefined')
    assert best['holds'] is True and best['p'] < 0.05
    assert best['diff'] == pytest.approx(3.0)             # the smallest margin of the six
    assert 'closest: frontier_random in single_target' in best['why']
    assert best['paper_in_ci'] is None


def test_claim_with_too_few_trials_is_not_testable(tmp_path):
    cells = {('single_target', 'frontier_random'): [0.95, 0.96, 0.97],
             ('single_target', 'random_walk'): [0.84, 0.85, 0.86],
             ('multiple_targets', 'frontier'): [0.80],
             ('multiple_targets', 'random_walk'): [0.80, 0.81]}
    result = report_claims.claims(sweep(tmp_path, cells), report_trials.load_paper())
    assert by_text(result, 'frontier_random beats')['holds'] is True
    second = by_text(result, 'frontier beats')
    assert second['holds'] is None and math.isnan(second['p'])
    assert 'multiple_targets/frontier has 1 ok trial' in second['why']
    assert 'random_walk' not in second['why']
    best = by_text(result, 'predefined')
    assert best['holds'] is None and 'single_target/predefined has 0 ok trials' in best['why']


def test_failed_trials_do_not_make_a_claim_testable(tmp_path):
    sweep(tmp_path, {('single_target', 'random_walk'): [0.84, 0.85]})
    add_trial(tmp_path, 'single_target', 'frontier_random', 0, mesh_coverage=0.95)
    add_trial(tmp_path, 'single_target', 'frontier_random', 1, status='failed', mesh_coverage=0.99)
    first = by_text(report_claims.claims(report_trials.load_trials(str(tmp_path)), report_trials.load_paper()), 'frontier_random')
    assert first['holds'] is None and 'single_target/frontier_random has 1 ok trial, 1 failed' in first['why']


# -- the written report -------------------------------------------------------------------------------

def test_write_report_tables_and_figures(tmp_path):
    sweep(tmp_path, {('single_target', 'frontier_random'): FR_SINGLE,
                     ('single_target', 'random_walk'): [0.80, 0.82, 0.84]})
    add_trial(tmp_path, 'single_target', 'frontier_random', 7, status='failed', curve=False,
              mesh_coverage=0.10)
    paths = report_cli.write_report(str(tmp_path))
    names = sorted(os.path.basename(p) for p in paths)
    assert names == ['completeness_single_target.png', 'curves_single_target.png', 'table.csv', 'table.md']
    assert all(os.path.isfile(p) for p in paths)
    assert not [f for f in os.listdir(tmp_path) if f.startswith('.')]     # no temp files left
    for png in ('curves_single_target.png', 'completeness_single_target.png'):
        assert (tmp_path / png).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'

    md = (tmp_path / 'table.md').read_text()
    # the failed trial (10 %) is not in the mean: 92.0 ± 5.0 over the three ok seeds
    assert '| frontier_random | 92.0 ± 5.0 (paper n/a) |' in md
    assert '| random_walk | 82.0 ± 5.0 (paper n/a) |' in md
    assert '| single_target | frontier_random | 3 | 1 |' in md
    assert '## target_completeness [%]' in md and '82.0 ± 5.0' in md
    assert '4 seeds (0, 1, 2, 7); sim duration: 570 s.' in md
    assert 'differing durations' not in md
    assert 'not testable' in md and '11.13' in md

    rows = list(csv.DictReader(open(tmp_path / 'table.csv')))
    cell = next(r for r in rows if (r['world'], r['strategy'], r['metric'])
                == ('single_target', 'frontier_random', 'mesh_coverage'))
    assert int(cell['n']) == 3 and float(cell['mean']) == pytest.approx(92.0)
    assert float(cell['ci95']) == pytest.approx(4.302653 * 2 / math.sqrt(3), rel=1e-4)
    assert cell['paper'] == ''
    assert {r['metric'] for r in rows} >= {'mesh_coverage', 'target_completeness', 'surface_completeness'}


def test_table_rows_count_failed_and_sum_collisions(tmp_path):
    add_trial(tmp_path, 'single_target', 'frontier', 0, mesh_coverage=0.9, collisions=2)
    add_trial(tmp_path, 'single_target', 'frontier', 1, mesh_coverage=0.8, collisions=3)
    add_trial(tmp_path, 'single_target', 'frontier', 2, status='failed')
    paper = {'table2': {'mesh_coverage': {'single_target': {'frontier': 87.5}}}}
    [row] = report_tables.table(report_trials.load_trials(str(tmp_path)), paper)
    assert (row['n_ok'], row['n_failed'], row['collisions_sum'], row['collisions_max']) == (2, 1, 5, 3)
    assert row['mesh_coverage'].mean == pytest.approx(85.0) and row['mesh_coverage'].n == 2
    assert row['paper']['mesh_coverage'] == 87.5 and row['paper']['target_completeness'] is None
    assert row['rtf'].mean == pytest.approx(2.5)


def test_differing_durations_are_reported(tmp_path):
    add_trial(tmp_path, 'single_target', 'frontier', 0, mesh_coverage=0.9, duration=300.0)
    add_trial(tmp_path, 'single_target', 'frontier', 1, mesh_coverage=0.8, duration=570.0)
    report_cli.write_report(str(tmp_path))
    md = (tmp_path / 'table.md').read_text()
    assert 'differing durations (300 s, 570 s)' in md


def test_a_parameter_variant_is_named_and_a_cell_mixing_it_with_the_defaults_is_flagged(tmp_path):
    low = {'view_gain': {'heights': [0.5, 1.0]}}
    add_trial(tmp_path, 'single_target', 'frontier', 0, mesh_coverage=0.9)
    add_trial(tmp_path, 'single_target', 'view_gain', 0, mesh_coverage=0.9, nbv_params=low)
    add_trial(tmp_path, 'single_target', 'view_gain', 1, mesh_coverage=0.8, nbv_params=low)
    report_cli.write_report(str(tmp_path))
    md = (tmp_path / 'table.md').read_text()
    assert ('Parameter variant: 2 view_gain trials ran with nbv_params {"view_gain": {"heights": [0.5, 1.0]}}'
            in md)
    assert 'mix trials of different parameters' not in md
    add_trial(tmp_path, 'single_target', 'view_gain', 2, mesh_coverage=0.7)
    report_cli.write_report(str(tmp_path))
    assert 'Cells mix trials of different parameters (single_target/view_gain)' in (tmp_path / 'table.md').read_text()
    plain = tmp_path / 'plain'
    add_trial(plain, 'single_target', 'frontier', 0, mesh_coverage=0.9)
    report_cli.write_report(str(plain))
    assert 'Parameter variant' not in (plain / 'table.md').read_text()


def test_paper_file_has_null_cells_and_the_three_claims():
    paper = report_trials.load_paper()
    cells = paper['table2']['mesh_coverage']
    assert set(cells) == {'single_target', 'multiple_targets'}
    assert all(v is None for w in cells.values() for v in w.values())
    assert set(cells['single_target']) == {'predefined', 'random_walk', 'frontier', 'frontier_random'}
    assert [c.get('difference_pp') for c in paper['claims']] == [11.13, 3.77, None]


# -- errors and the command line ------------------------------------------------------------------------

def test_malformed_summary_names_the_file(tmp_path):
    folder = add_trial(tmp_path, 'single_target', 'frontier', 0, mesh_coverage=0.9)
    (folder / 'summary.json').write_text('{"status": "ok", ')
    with pytest.raises(ValueError, match='single_target/frontier/0/summary.json'):
        report_trials.load_trials(str(tmp_path))
    with pytest.raises(SystemExit, match='summary.json'):
        report_cli.main([str(tmp_path)])


def test_cli_empty_dir_exits_with_a_message(tmp_path):
    with pytest.raises(SystemExit) as e:
        report_cli.main([str(tmp_path)])
    assert 'no trials' in str(e.value) and str(tmp_path) in str(e.value)
    with pytest.raises(SystemExit, match='not a directory'):
        report_cli.main([str(tmp_path / 'missing')])


def test_cli_prints_the_written_paths(tmp_path, capsys):
    sweep(tmp_path, {('single_target', 'frontier'): [0.9, 0.8]})
    paper = tmp_path / 'paper.yaml'
    paper.write_text('table2: {mesh_coverage: {single_target: {frontier: 80.0}}}\nclaims: []\n')
    report_cli.main([str(tmp_path), '--paper', str(paper)])
    printed = capsys.readouterr().out.split()
    assert sorted(os.path.basename(p) for p in printed) == [
        'completeness_single_target.png', 'curves_single_target.png', 'table.csv', 'table.md']
    assert '85.0 ± 63.5 (paper 80.0)' in (tmp_path / 'table.md').read_text()


def test_over_time_gives_the_mean_curve_at_each_time_and_at_the_end(tmp_path):
    # curves ramp linearly to mesh_coverage at t = 10 s: at 5 s they are at half of it
    trials = sweep(tmp_path, {('single_target', 'frontier'): [0.8, 0.6]})
    rows = report_tables.over_time(trials, 'mesh_coverage', times=(5.0, 20.0))
    (row,) = rows
    assert (row['world'], row['strategy'], row['n']) == ('single_target', 'frontier', 2)
    (t5, m5, h5), (t_end, m_end, h_end) = row['cells']  # 20 s is past the end: only 5 s and the end
    assert (t5, t_end) == (5.0, 10.0)
    assert m5 == pytest.approx(35.0) and m_end == pytest.approx(70.0)
    # two values 80, 60 -> sd 14.14, half-width t(0.975, 1) * 14.14 / sqrt(2) = 12.706 * 10
    assert h_end == pytest.approx(127.06, rel=1e-3)
    text = '\n'.join(report_md.over_time_markdown(trials, metrics=('mesh_coverage',), times=(5.0,)))
    assert '| single_target | frontier | 2 | 35.0 ± 63.5 | 70.0 ± 127.1 |' in text


def test_an_interrupted_trial_is_not_counted_as_failed(tmp_path):
    trials = sweep(tmp_path, {('single_target', 'frontier'): [0.8, 0.6]})
    folder = add_trial(tmp_path, 'single_target', 'frontier', 2, status='failed', curve=False)
    s = json.loads((folder / 'summary.json').read_text())
    s['reason'] = 'interrupted at t=12.00 s of 570 s'
    (folder / 'summary.json').write_text(json.dumps(s))
    trials = report_trials.load_trials(str(tmp_path))
    (row,) = report_tables.table(trials, report_trials.load_paper())
    assert (row['n_ok'], row['n_failed'], row['n_interrupted']) == (2, 0, 1)
    text = report_md.markdown(str(tmp_path), trials, [row], [])
    assert '3 trials (2 ok, 0 failed, 1 interrupted' in text


def add_recall_trial(root, world, strategy, seed, recall, step=5.0):
    """A trial whose coverage.csv has target_recall_10cm = recall[i] at t = i * step."""
    folder = add_trial(root, world, strategy, seed, curve=False, mesh_coverage=0.9)
    lines = ['t,mesh_coverage,target_completeness,target_recall_10cm']
    lines += ['%g,0.5,0.5,%s' % (i * step, '' if r is None else '%g' % r) for i, r in enumerate(recall)]
    (folder / 'coverage.csv').write_text('\n'.join(lines) + '\n')


def test_time_to_90_percent_recall_is_the_first_row_there_and_censored_when_never(tmp_path):
    add_recall_trial(tmp_path, 'office', 'frontier', 0, [None, 0.5, 0.89, 0.9, 0.95])      # 15 s
    add_recall_trial(tmp_path, 'office', 'frontier', 1, [None, 0.91, 0.95, 0.97, 0.99])    # 5 s
    add_recall_trial(tmp_path, 'office', 'frontier', 2, [0.1, 0.2, 0.3, 0.4, 0.5])         # never: >= 20 s
    add_recall_trial(tmp_path, 'office', 'random_walk', 0, [0.1, 0.2, 0.3, 0.4, 0.5])
    add_recall_trial(tmp_path, 'office', 'random_walk', 1, [0.1, 0.2, 0.3, 0.4, 0.95])     # 20 s
    trials = report_trials.load_trials(str(tmp_path))
    rows = {r['strategy']: r for r in report_tables.time_to(trials)}
    f = rows['frontier']
    assert (f['n'], f['reached'], f['median'], f['median_censored']) == (3, 2, 15.0, False)
    assert f['times'] == [(0, 15.0, True), (1, 5.0, True), (2, 20.0, False)]
    rw = rows['random_walk']
    # 20 s reached and 20 s censored: the lower median is the reached one, sorted first
    assert (rw['reached'], rw['median'], rw['median_censored']) == (1, 20.0, False)
    text = '\n'.join(report_md.time_to_markdown(trials))
    assert '| office | frontier | 3 | 2 | 15 | 15, 5, ≥20 |' in text
    assert 'right-censored' in text


def test_a_censored_median_is_marked_as_a_lower_bound(tmp_path):
    for seed in range(3):
        add_recall_trial(tmp_path, 'office', 'predefined', seed, [0.1, 0.95] if seed == 0 else [0.1, 0.2])
    (row,) = report_tables.time_to(report_trials.load_trials(str(tmp_path)))
    assert (row['reached'], row['median'], row['median_censored']) == (1, 5.0, True)
    assert '| office | predefined | 3 | 1 | ≥5 |' in '\n'.join(report_md.time_to_markdown(report_trials.load_trials(str(tmp_path))))


def test_sweeps_without_recall_columns_get_no_time_to_section(tmp_path):
    trials = sweep(tmp_path, {('single_target', 'frontier'): [0.8, 0.6]})
    assert report_tables.time_to(trials) == [] and report_md.time_to_markdown(trials) == []
    paths = report_cli.write_report(str(tmp_path))
    md = open(os.path.join(str(tmp_path), 'table.md')).read()
    assert 'Time to' not in md and 'target_recall_10cm' not in md and paths


# -- claims on curves, times to a level, directions and gaps (config/view_gain_claims.yaml) ------------

def test_welch_gap_hand_values():
    # gap = (3 - 0) - (1 - 0) = 2; se = sqrt(2/2) = 1 (only a1 varies); df = 1: Cauchy, sf(2) = 1/2 - atan(2)/pi
    gap, p = report_stats.welch_gap([2, 4], [0, 0], [1, 1], [0, 0])
    assert gap == pytest.approx(2.0) and p == pytest.approx(0.5 - math.atan(2) / math.pi)
    assert report_stats.welch_gap([1, 1], [0, 0], [0.5, 0.5], [0, 0]) == (0.5, 0.0)      # constant: exact
    assert report_stats.welch_gap([1, 1], [0, 0], [1, 1], [0, 0]) == (0.0, 1.0)
    lo, hi = report_stats.bootstrap_sum_ci(zip(([2, 4], [0, 0], [1, 1], [0, 0]), (1, -1, -1, 1)))
    assert 1.0 <= lo <= 2.0 <= hi <= 3.0


def test_logrank_sooner_takes_never_reached_as_censored():
    sooner = ([5, 10, 15], [True] * 3)
    later = ([40, 60, 60], [True, False, False])          # two never got there in their 60 s
    assert report_stats.logrank_sooner(*sooner, *later) < 0.05
    assert report_stats.logrank_sooner(*later, *sooner) > 0.95
    # undefined log-rank (deterministic, identical; nobody reaching): the exact comparison
    assert report_stats.logrank_sooner([5, 5], [True, True], [9, 9], [True, True]) == 0.0
    assert report_stats.logrank_sooner([5, 5], [True, True], [5, 5], [True, True]) == 1.0
    assert report_stats.logrank_sooner([60, 60], [False, False], [60, 60], [False, False]) == 1.0


def recall_claim(**kw):
    claim = {'text': 'view_gain first', 'kind': 'best', 'metric': 'target_recall_10cm', 'worlds': ['office'],
             'a': 'view_gain', 'against': ['frontier', 'random_walk']}
    claim.update(kw)
    return {'claims': [claim]}


def recall_sweep(tmp_path):
    """office: view_gain reaches 90 % at 5-10 s, frontier at 15-20 s, random_walk never (rows every 5 s to 20 s)."""
    for seed, r in enumerate(([0.5, 0.92, 0.95, 0.97, 0.99], [0.5, 0.85, 0.91, 0.97, 0.99], [0.5, 0.93, 0.96, 0.98, 0.99])):
        add_recall_trial(tmp_path, 'office', 'view_gain', seed, r)
    for seed, r in enumerate(([0.3, 0.6, 0.8, 0.9, 0.95], [0.3, 0.6, 0.8, 0.85, 0.92], [0.3, 0.5, 0.85, 0.91, 0.95])):
        add_recall_trial(tmp_path, 'office', 'frontier', seed, r)
    for seed, r in enumerate(([0.2, 0.3, 0.4, 0.5, 0.6], [0.2, 0.35, 0.4, 0.55, 0.6], [0.25, 0.3, 0.45, 0.5, 0.65])):
        add_recall_trial(tmp_path, 'office', 'random_walk', seed, r)
    return report_trials.load_trials(str(tmp_path))


def test_a_time_to_claim_is_a_log_rank_test_of_who_gets_there_first(tmp_path):
    trials = recall_sweep(tmp_path)
    (c,) = report_claims.claims(trials, recall_claim(time_to=90))
    assert c['holds'] is True and c['p'] < 0.05 and c['unit'] == 's'
    assert c['metric'] == 'target_recall_10cm, time to 90 %'
    assert c['diff'] == pytest.approx(5.0 - 15.0)            # lower medians: 5 s against frontier's 15 s
    assert 'closest: frontier in office (-10.0 s)' in c['why']
    (c,) = report_claims.claims(trials, recall_claim(time_to=90, a='random_walk', against=['view_gain']))
    assert c['holds'] is False and 'random_walk not significantly sooner than view_gain in office' in c['why']


def test_an_at_claim_compares_the_curves_at_that_time(tmp_path):
    trials = recall_sweep(tmp_path)
    (c,) = report_claims.claims(trials, recall_claim(at=7.5))
    # view_gain at 7.5 s: mean of (0.935, 0.88, 0.945) = 92.0 %; frontier: (0.7, 0.7, 0.675) = 69.17 %
    assert c['holds'] is True and c['unit'] == 'pp' and c['metric'] == 'target_recall_10cm @ 7.5 s'
    assert c['diff'] == pytest.approx(92.0 - 69.1667, abs=1e-3)
    (c,) = report_claims.claims(trials, recall_claim(at=25))          # the trials end at 20 s
    assert c['holds'] is None and 'office/view_gain has 0 ok trials' in c['why']


def test_a_lower_claim_holds_for_the_strategy_that_falls_behind(tmp_path):
    trials = recall_sweep(tmp_path)
    (c,) = report_claims.claims(trials, recall_claim(at=10, direction='lower', a='random_walk',
                                              against=['view_gain', 'frontier']))
    assert c['holds'] is True and c['diff'] < 0
    (c,) = report_claims.claims(trials, recall_claim(at=10, direction='lower'))
    assert c['holds'] is False and 'view_gain not significantly below frontier in office' in c['why']


def test_a_gap_claim_tests_a_difference_of_differences(tmp_path):
    open_, cluttered = {'frontier_random': [0.90, 0.92, 0.94], 'frontier': [0.70, 0.71, 0.72]}, \
        {'frontier_random': [0.80, 0.81, 0.79], 'frontier': [0.78, 0.79, 0.80]}
    for world, cells in (('single_target', open_), ('pillar_hall', cluttered)):
        for strategy, values in cells.items():
            for seed, v in enumerate(values):
                add_trial(tmp_path, world, strategy, seed, mesh_coverage=v)
    trials = report_trials.load_trials(str(tmp_path))
    claim = {'text': 'randomness helps more in the open', 'kind': 'gap', 'metric': 'mesh_coverage',
             'world': 'single_target', 'than_world': 'pillar_hall', 'a': 'frontier_random', 'b': 'frontier'}
    (c,) = report_claims.claims(trials, {'claims': [claim]})
    assert c['holds'] is True and c['diff'] == pytest.approx(21.0 - 1.0)
    assert c['world'] == 'single_target vs pillar_hall'
    (c,) = report_claims.claims(trials, {'claims': [dict(claim, world='pillar_hall', than_world='single_target')]})
    assert c['holds'] is False
    assert 'the lead of frontier_random over frontier not significantly larger in pillar_hall than in ' \
           'single_target' in c['why']


@pytest.mark.parametrize('keys, message', [
    ({'at': -5}, "'bad': at must be a number in (0, inf], got -5"),
    ({'time_to': 120}, "'bad': time_to must be a number in (0, 100], got 120"),
    ({'at': 60, 'time_to': 90}, "'bad': give at most one of at and time_to"),
    ({'direction': 'up'}, "'bad': direction must be higher, lower, sooner or later, got 'up'"),
    ({'direction': 'sooner'}, "'bad': direction sooner does not fit a claim without time_to"),
    ({'kind': 'gap', 'world': 'a', 'than_world': 'b', 'b': 'frontier', 'time_to': 90}, "a gap claim compares means"),
    ({'kind': 'worst'}, "'bad': unknown kind 'worst' (beats, best, gap)"),
])
def test_a_malformed_claim_is_refused_naming_it_and_the_key(tmp_path, keys, message):
    claim = dict(recall_claim(text='bad')['claims'][0], **keys)
    with pytest.raises(ValueError) as e:
        report_claims.claims(recall_sweep(tmp_path), {'claims': [claim]})
    assert message in str(e.value)


def add_curve_trial(root, world, strategy, seed, rows, **summary):
    """A trial with a coverage.csv of the given columns ({name: [value every 5 s]}) and summary metrics."""
    folder = add_trial(root, world, strategy, seed, curve=False, **summary)
    names = sorted(rows)
    lines = ['t,' + ','.join(names)]
    lines += ['%g,%s' % (5.0 * i, ','.join('%g' % rows[n][i] for n in names)) for i in range(len(rows[names[0]]))]
    (folder / 'coverage.csv').write_text('\n'.join(lines) + '\n')


def test_the_shipped_view_gain_claims_hold_on_a_sweep_that_bears_them_out(tmp_path):
    """New worlds where view_gain gets everything first and predefined least; no paper room."""
    paper = report_trials.load_paper(resources.config('view_gain_claims.yaml'))
    ramp = {'view_gain': 0.012, 'frontier': 0.005, 'frontier_random': 0.0045, 'random_walk': 0.004,
            'predefined': 0.003}                                      # recall per second
    for world in ('office', 'warehouse', 'pillar_hall'):
        for strategy, rate in ramp.items():
            for seed in range(3):
                r = [min(1.0, rate * (1 + 0.05 * seed) * 5 * i) for i in range(31)]   # 0 to 150 s
                add_curve_trial(tmp_path, world, strategy, seed,
                                {'target_recall_10cm': r, 'target_fscore_5cm': [0.9 * x for x in r]},
                                mesh_coverage=0.5 if strategy == 'predefined' else 0.9 + 0.01 * seed)
    result = {c['claim']: c for c in report_claims.claims(report_trials.load_trials(str(tmp_path)), paper)}
    assert len(result) == 12
    for text, c in result.items():
        if 'paper rooms' in text or 'open room' in text:
            assert c['holds'] is None and 'single_target/' in c['why'], text
        else:
            assert c['holds'] is True, (text, c['why'])


def test_the_report_tests_the_claims_files_given_after_the_paper(tmp_path):
    recall_sweep(tmp_path)
    claims_file = tmp_path / 'mine.yaml'
    claims_file.write_text('claims:\n  - {text: "view_gain first to 90", kind: best, metric: target_recall_10cm, '
                           'time_to: 90, worlds: [office], a: view_gain, against: [frontier, random_walk]}\n')
    report_cli.main([str(tmp_path), '--claims', str(claims_file)])
    md = (tmp_path / 'table.md').read_text()
    line = next(x for x in md.splitlines() if x.startswith('| view_gain first to 90 |'))
    assert '| target_recall_10cm, time to 90 % | office | view_gain | frontier, random_walk | -10.0 s |' in line
    assert '| holds |' in line
    assert 'frontier_random beats random_walk' in md           # the paper's claims are still there


def test_each_comparison_of_a_best_claim_is_listed_with_its_own_difference_and_p(tmp_path):
    """At 10 s view_gain is above both rivals; frontier is above random_walk but not view_gain."""
    recall_sweep(tmp_path)
    claims_file = tmp_path / 'mine.yaml'
    claims_file.write_text('claims:\n  - {text: "view_gain above at 10 s", kind: best, metric: target_recall_10cm, '
                           'at: 10, worlds: [office], a: view_gain, against: [frontier, random_walk]}\n'
                           '  - {text: "frontier above at 10 s", kind: best, metric: target_recall_10cm, '
                           'at: 10, worlds: [office], a: frontier, against: [random_walk, view_gain]}\n')
    (c, d) = report_claims.claims(report_trials.load_trials(str(tmp_path)), report_trials.load_paper(str(claims_file)))
    assert [(t['b'], t['holds']) for t in c['tests']] == [('frontier', True), ('random_walk', True)]
    assert [(t['b'], t['holds']) for t in d['tests']] == [('random_walk', True), ('view_gain', False)]
    assert d['holds'] is False and d['p'] == max(t['p'] for t in d['tests'])
    assert c['tests'][0]['diff'] == pytest.approx(100 * (np.mean([0.95, 0.91, 0.96]) - np.mean([0.8, 0.8, 0.85])))
    report_cli.main([str(tmp_path), '--claims', str(claims_file)])
    md = (tmp_path / 'table.md').read_text()
    section = md.split('## Every comparison of the claims that make several')[1].split('\n\n')[2]
    rows = section.splitlines()[2:]                          # under the header and its rule
    assert [r.split(' | ')[1:4] + [r.split(' | ')[-1]] for r in rows] == [
        ['office', 'view_gain', 'frontier', 'yes |'], ['office', 'view_gain', 'random_walk', 'yes |'],
        ['office', 'frontier', 'random_walk', 'yes |'], ['office', 'frontier', 'view_gain', 'no |']]
    assert '| frontier above at 10 s | office | frontier | view_gain | %+.1f pp' % d['tests'][1]['diff'] in md


def test_a_best_claim_is_tested_in_the_worlds_a_sweep_has_and_stays_untestable_as_a_whole(tmp_path):
    """A variant run in one of a claim's worlds: its comparisons there are listed, the verdict is not given."""
    trials = recall_sweep(tmp_path)                          # office only
    (c,) = report_claims.claims(trials, recall_claim(time_to=90, worlds=['office', 'warehouse']))
    assert c['holds'] is None and c['world'] == 'office, warehouse'
    assert c['why'].startswith('not testable as a whole: no trials of warehouse; in office alone it holds: p = ')
    assert [(t['world'], t['b'], t['holds']) for t in c['tests']] == [('office', 'frontier', True),
                                                                      ('office', 'random_walk', True)]
    (d,) = report_claims.claims(trials, recall_claim(time_to=90, worlds=['office'], a='random_walk', against=['view_gain']))
    (e,) = report_claims.claims(trials, recall_claim(time_to=90, worlds=['warehouse', 'office'], a='random_walk',
                                              against=['view_gain']))
    assert e['holds'] is None and e['p'] == d['p'] and e['why'] == (
        'not testable as a whole: no trials of warehouse; in office alone it does not hold: ' + d['why'])
    (f,) = report_claims.claims(trials, recall_claim(worlds=['warehouse']))          # none of its worlds: as before
    assert f['holds'] is None and f['tests'] == [] and f['why'].startswith('not testable: warehouse/view_gain')
    claims_file = tmp_path / 'mine.yaml'
    claims_file.write_text('claims:\n  - {text: "view_gain first to 90", kind: best, metric: target_recall_10cm, '
                           'time_to: 90, worlds: [office, warehouse], a: view_gain, against: [frontier, random_walk]}\n')
    report_cli.main([str(tmp_path), '--claims', str(claims_file)])
    md = (tmp_path / 'table.md').read_text()
    assert '| view_gain first to 90 | office | view_gain | random_walk | ' in md.split('## Every comparison')[1]


def test_the_report_reads_other_sweeps_beside_its_own_and_refuses_a_trial_in_both(tmp_path):
    mine, theirs = tmp_path / 'new_worlds', tmp_path / 'reproduction'
    sweep(mine, {('office', 'frontier'): [0.8, 0.82]})
    sweep(theirs, {('single_target', 'frontier'): [0.9, 0.92]})
    report_cli.main([str(mine), '--with', str(theirs)])
    md = (mine / 'table.md').read_text()
    assert md.startswith('# Sweep report: new_worlds, with the trials of reproduction')
    assert '| frontier | 91.0 ± ' in md and '81.0 ± ' in md            # both worlds in one table
    assert not (theirs / 'table.md').exists()
    assert (mine / 'curves_office.png').exists() and not (mine / 'curves_single_target.png').exists()
    sweep(theirs, {('office', 'frontier'): [0.7]})
    with pytest.raises(SystemExit) as e:
        report_cli.main([str(mine), '--with', str(theirs)])
    assert 'office/frontier/0 is in both %s and %s' % (mine, theirs) in str(e.value)


def test_a_variant_is_reported_against_the_baselines_of_another_sweep(tmp_path):
    variant, study = tmp_path / 'pillar_hall_view_gain_low', tmp_path / 'new_worlds'
    sweep(variant, {('pillar_hall', 'view_gain'): [0.95, 0.96]}, nbv_params={'view_gain': {'heights': [0.5]}})
    sweep(study, {('pillar_hall', 'view_gain'): [0.9, 0.91], ('pillar_hall', 'random_walk'): [0.8, 0.82],
                  ('office', 'random_walk'): [0.7, 0.72]})
    with pytest.raises(SystemExit, match='pillar_hall/view_gain/0 is in both'):
        report_cli.main([str(variant), '--with', str(study)])
    report_cli.main([str(variant), '--with', str(study), '--with-strategies', 'random_walk', '--worlds', 'pillar_hall'])
    md = (variant / 'table.md').read_text()
    assert md.startswith('# Sweep report: pillar_hall_view_gain_low, with the trials of new_worlds '
                         '(of those: random_walk)')
    assert 'worlds: pillar_hall; strategies: random_walk, view_gain.' in md
    assert '| view_gain | 95.5 ± ' in md and '| random_walk | 81.0 ± ' in md   # the variant's, not the study's
    assert 'Parameter variant: 2 view_gain trials' in md and 'office' not in md.split('## The claims')[0]
    with pytest.raises(SystemExit, match='no trials of warehouse'):
        report_cli.main([str(variant), '--with', str(study), '--worlds', 'warehouse'])
    with pytest.raises(SystemExit):
        report_cli.main([str(variant), '--with-strategies', 'random_walk'])     # filters nothing: refused


def test_holm_adjusts_the_smallest_p_by_m_and_keeps_the_order():
    assert report_stats.holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert report_stats.holm([0.5]) == [0.5]
    assert report_stats.holm([0.9, 0.6]) == pytest.approx([1.0, 1.0])


def test_the_median_difference_interval_holds_the_difference_of_the_medians():
    a, b = [30.0, 40.0, 50.0, 60.0, 70.0], [100.0, 120.0, 130.0, 150.0, 160.0]
    lo, hi = report_stats.bootstrap_median_diff_ci(a, b)
    assert lo <= 50.0 - 130.0 <= hi and hi < 0
    assert report_stats.bootstrap_median_diff_ci(a, b) == (lo, hi)  # seeded


def test_a_pre_registered_family_is_judged_after_holm_and_says_so():
    trials = []
    for seed in range(5):
        for s, cov in (('a', 0.90 + 0.001 * seed), ('b', 0.50 + 0.001 * seed), ('c', 0.88 + 0.02 * seed)):
            trials.append({'world': 'w', 'strategy': s, 'seed': seed, 'status': 'ok', 'mesh_coverage': cov,
                           'planning_time_ms': {'median': 10.0 + seed if s == 'a' else 30.0 + seed}, 'dir': '/nowhere'})
    paper = {'claims': [{'text': 'a beats b', 'kind': 'beats', 'metric': 'mesh_coverage', 'world': 'w', 'a': 'a',
                         'b': 'b', 'family': 'f'},
                        {'text': 'a beats c', 'kind': 'beats', 'metric': 'mesh_coverage', 'world': 'w', 'a': 'a',
                         'b': 'c', 'family': 'f'},
                        {'text': 'a plans faster than b', 'kind': 'beats', 'direction': 'lower',
                         'metric': 'planning_time_ms.median', 'world': 'w', 'a': 'a', 'b': 'b', 'family': 'f'},
                        {'text': 'no family', 'kind': 'beats', 'metric': 'mesh_coverage', 'world': 'w', 'a': 'a',
                         'b': 'c'}]}
    rows = report_claims.claims(trials, paper)
    by = {r['claim']: r for r in rows}
    assert by['a beats b']['holds'] and by['a beats b']['p_holm'] >= by['a beats b']['p']
    assert by['a plans faster than b']['holds'] and by['a plans faster than b']['diff'] == pytest.approx(-20.0)
    raw = by['no family']
    assert raw['p_holm'] is None
    assert by['a beats c']['p_holm'] == pytest.approx(min(1.0, by['a beats c']['p'] * 1)) or \
        by['a beats c']['p_holm'] >= by['a beats c']['p']
    assert 'Holm-adjusted p' in by['a beats c']['why'] and 'Holm' not in raw['why']


def test_a_claim_of_the_family_that_cannot_be_tested_still_counts_in_the_correction():
    """Holm over every claim the file pre-registered: a claim without trials (a strategy never run) is
    not dropped from the family, or missing data would make the correction of the others milder."""
    trials = [{'world': 'w', 'strategy': s, 'seed': seed, 'status': 'ok', 'mesh_coverage': cov + 0.001 * seed,
               'dir': '/nowhere'} for seed in range(5) for s, cov in (('a', 0.90), ('b', 0.50))]
    claim = {'kind': 'beats', 'metric': 'mesh_coverage', 'world': 'w', 'a': 'a', 'family': 'f'}
    alone = report_claims.claims(trials, {'claims': [dict(claim, text='a beats b', b='b')]})[0]
    rows = report_claims.claims(trials, {'claims': [dict(claim, text='a beats b', b='b'),
                                                    dict(claim, text='a beats z', b='z'),
                                                    dict(claim, text='a beats y', b='y')]})
    by = {r['claim']: r for r in rows}
    assert by['a beats z']['holds'] is None and by['a beats y']['holds'] is None   # not testable: no z, no y
    assert by['a beats b']['p'] == alone['p']
    assert by['a beats b']['p_holm'] == pytest.approx(min(1.0, 3 * alone['p']))   # m = 3, not 1
    assert 'over the 3 claims of f (1 tested' in by['a beats b']['why']


def test_the_recall_figure_has_every_strategy_with_the_column_and_leaves_older_records_out(tmp_path):
    sweep(tmp_path, {('office', 'frontier'): [0.6, 0.7], ('office', 'view_gain'): [0.8, 0.9]})
    for strategy, slope in (('frontier', 0.04), ('view_gain', 0.09)):
        for seed in (0, 1):
            csv = tmp_path / 'office' / strategy / str(seed) / 'coverage.csv'
            lines = csv.read_text().splitlines()
            rows = [lines[0] + ',target_recall_10cm'] + ['%s,%s' % (r, '' if i == 0 else '%g' % min(1.0, slope * i * 0.25))
                                                         for i, r in enumerate(lines[1:])]
            csv.write_text('\n'.join(rows) + '\n')
    add_trial(tmp_path, 'office', 'frontier', 2, mesh_coverage=0.65)  # kept before the column: left out
    curves_of = {s: report_cli.recall_curves(report_trials.load_trials(str(tmp_path)), 'office', s)
                 for s in ('frontier', 'view_gain')}
    assert [len(curves_of[s]) for s in ('frontier', 'view_gain')] == [2, 2]
    t, c = curves_of['view_gain'][0]
    assert c['target_recall_10cm'][0] == 0.0 and c['target_recall_10cm'][-1] == pytest.approx(87.75)  # percent
    paths = report_cli.write_report(str(tmp_path))
    assert str(tmp_path / 'recall_office.png') in paths
    assert (tmp_path / 'recall_office.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def with_recall(folder, end):
    """Adds a target_recall_10cm column to a trial's coverage.csv, rising linearly to end (0..1)."""
    path = folder / 'coverage.csv'
    lines = path.read_text().splitlines()
    n = len(lines) - 1
    path.write_text('\n'.join([lines[0] + ',target_recall_10cm'] + ['%s,%g' % (r, end * i / (n - 1))
                                                                     for i, r in enumerate(lines[1:])]) + '\n')


def test_the_failure_cases_name_every_failed_touching_or_short_trial_and_draw_them(tmp_path):
    for seed, end in enumerate((0.95, 0.97, 0.62, 0.93)):
        with_recall(add_trial(tmp_path, 'office', 'nbvp', seed, mesh_coverage=0.8), end)
    for seed, end in enumerate((0.52, 0.55, 0.40, 0.53)):                     # none reach 90 %: not a case each
        with_recall(add_trial(tmp_path, 'office', 'frontier', seed, mesh_coverage=0.8), end)
    with_recall(add_trial(tmp_path, 'office', 'fuel', 0, mesh_coverage=0.8, collisions=2,
                          collision_events=[{'t': 4.5, 'other': 'shelf_3', 'position': [1, 2, 1]},
                                            {'t': 6.0, 'other': 'shelf_3', 'position': [1, 2, 1]}]), 0.99)
    add_trial(tmp_path, 'office', 'fuel', 1, status='failed', curve=False)
    add_trial(tmp_path, 'office', 'fuel', 2, status='failed', curve=False, reason='interrupted (Ctrl-C)')
    paths = report_cli.write_report(str(tmp_path))
    md = (tmp_path / 'table.md').read_text()
    section = md[md.index('## Failure cases'):]
    rows = [line for line in section.splitlines() if line.startswith('| office')]
    assert rows == ['| office | frontier | 2 | far below its other seeds | target_recall_10cm 40.0 % at 10 s; '
                    'the median seed 52.5 % |',                                  # the registry's order
                    '| office | nbvp | 2 | short of 90 % | target_recall_10cm 62.0 % at 10 s; 3 of 4 seeds reach 90 % |',
                    '| office | fuel | 0 | collision | 2 first at 4.5 s with shelf_3 |',
                    '| office | fuel | 1 | failed | sim died |']          # not the interrupted seed 2
    assert str(tmp_path / 'failures_office.png') in paths
    assert (tmp_path / 'failures_office.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_a_sweep_without_failure_cases_says_so_and_one_without_the_recall_column_has_no_failures_figure(tmp_path):
    good = tmp_path / 'good'
    for seed in (0, 1):
        with_recall(add_trial(good, 'office', 'fuel', seed, mesh_coverage=0.8), 0.95)
    report_cli.write_report(str(good))
    assert 'None: every trial is ok and collision-free, and no seed broke down.' in (good / 'table.md').read_text()
    old = tmp_path / 'old'
    add_trial(old, 'office', 'fuel', 0, mesh_coverage=0.8)
    assert not [p for p in report_cli.write_report(str(old)) if 'failures_' in p]
    assert 'None: every trial is ok and collision-free.' in (old / 'table.md').read_text()


def test_added_seeds_are_judged_with_and_without_and_a_changed_verdict_is_named(tmp_path):
    study, more = tmp_path / 'new_worlds', tmp_path / 'new_worlds_more_seeds'
    claims_file = tmp_path / 'claims.yaml'
    claims_file.write_text('claims:\n  - {text: "frontier above random_walk", world: office, a: frontier, '
                           'b: random_walk, metric: mesh_coverage}\n'
                           '  - {text: "frontier above predefined", world: office, a: frontier, '
                           'b: predefined, metric: mesh_coverage}\n')
    # Two seeds each: frontier's lead over random_walk is too noisy to hold, over predefined it holds.
    sweep(study, {('office', 'frontier'): [0.80, 0.86], ('office', 'random_walk'): [0.78, 0.84],
                  ('office', 'predefined'): [0.50, 0.51]})
    for seed, (f, r, p) in enumerate([(0.84, 0.80, 0.52), (0.85, 0.79, 0.50), (0.83, 0.80, 0.51),
                                      (0.86, 0.80, 0.49)], start=2):
        add_trial(more, 'office', 'frontier', seed, mesh_coverage=f)
        add_trial(more, 'office', 'random_walk', seed, mesh_coverage=r)
        add_trial(more, 'office', 'predefined', seed, mesh_coverage=p)
    report_cli.main([str(more), '--with', str(study), '--claims', str(claims_file), '--added'])
    md = (more / 'table.md').read_text()
    section = md.split("## What new_worlds_more_seeds's trials change")[1].split('\n## ')[0]
    assert 'on the trials of the other sweeps alone (6 ok) and with the 12 ok trials of new_worlds_more_seeds' \
        in section
    # The paper's three claims are judged too (not testable in the office alone), in both columns.
    assert '1 of 5 verdicts change: "frontier above random_walk" does not hold → holds.' in section
    rows = {line.split(' | ')[0].lstrip('| '): line for line in section.splitlines() if line.startswith('| frontier')}
    assert rows['frontier above random_walk'].startswith('| frontier above random_walk | office | +2.0 pp [-4.0, +8.0] ')
    assert rows['frontier above random_walk'].endswith(' | does not hold | +3.8 pp [+1.5, +5.8] | 0.00602 | **holds** |')
    assert rows['frontier above predefined'].endswith(' | holds |')            # unchanged: not in bold
    # Without --added the report has no such section; --added needs the sweeps it adds to.
    report_cli.main([str(more), '--with', str(study), '--claims', str(claims_file)])
    assert 'trials change' not in (more / 'table.md').read_text()
    with pytest.raises(SystemExit):
        report_cli.main([str(more), '--added'])
    with pytest.raises(SystemExit, match='nothing to add'):
        report_cli.main([str(more), '--with', str(study), '--added', '--worlds', 'office', '--with-strategies',
                         'view_gain'])


def test_path_length_and_planning_time_per_cell_with_older_records_marked(tmp_path):
    for seed, (median, p95, length) in enumerate([(4.0, 9.0, 100.0), (6.0, 11.0, 120.0), (50.0, 90.0, 140.0)]):
        add_trial(tmp_path, 'office', 'fuel', seed, mesh_coverage=0.8, path_length_m=length,
                  planning_time_ms={'decisions': 10 * (seed + 1), 'median': median, 'p95': p95})
    for seed in range(2):                                   # older records: no planning_time_ms
        add_trial(tmp_path, 'office', 'frontier', seed, mesh_coverage=0.7, path_length_m=600.0 + seed)
    add_trial(tmp_path, 'office', 'nbvp', 0, mesh_coverage=0.1, path_length_m=0.0,  # never decided
              planning_time_ms={'decisions': 0, 'median': None, 'p95': None})
    report_cli.write_report(str(tmp_path))
    md = (tmp_path / 'table.md').read_text()
    section = md.split('## Path length and planning time')[1].split('\n## ')[0]
    # the median of the 3 trials' decisions and medians, and the worst trial's p95
    assert '| office | fuel | 120.0 ± 49.7 | 3 | 20 | 6.0 | 90.0 |' in section
    assert '| office | frontier | 600.5 ± 6.4 | 0 | — | — | — |' in section
    assert '| office | nbvp | 0.0 ± n/a | 0 | — | — | — |' in section


def test_a_sweep_without_planning_times_has_path_length_only(tmp_path):
    add_trial(tmp_path, 'office', 'frontier', 0, mesh_coverage=0.7, path_length_m=600.0)
    report_cli.write_report(str(tmp_path))
    section = (tmp_path / 'table.md').read_text().split('## Path length and planning time')[1].split('\n## ')[0]
    assert '| world | strategy | path length [m] |\n' in section and 'planning time' not in section
    assert '| office | frontier | 600.0 ± n/a |' in section
