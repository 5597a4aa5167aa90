"""The statistics of a report: means with Student-t intervals, Welch's tests, bootstrap intervals and the
log-rank test for right-censored times to a level. ROS-free (numpy, scipy)."""
import math
import warnings

import numpy as np
from scipy import stats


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


def planning_cell(timings):
    """One cell's planning time from its trials' ``planning_time_ms`` ({decisions, median, p95} each):
    the median over the trials of their decision counts and of their medians, and the largest p95, the
    worst tail any trial of the cell had. table.md and bench/decisions.py both say a cell's planning time
    this way.

    Args:
        timings (list of dict): one per trial that records its planning time.

    Returns:
        dict or None: {trials, decisions, median, p95}; None for no trial.
    """
    if not timings:
        return None
    return {'trials': len(timings), 'decisions': float(np.median([t['decisions'] for t in timings])),
            'median': float(np.median([t['median'] for t in timings])),
            'p95': float(max(t['p95'] for t in timings))}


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


def holm(pvalues):
    """Holm-Bonferroni step-down adjusted p-values (the family-wise correction), in the input's order:
    the k-th smallest p times (m - k + 1), made non-decreasing, at most 1."""
    p = np.asarray(pvalues, dtype=float)
    order = np.argsort(p, kind='stable')
    m = p.size
    adjusted = np.minimum(1.0, np.maximum.accumulate((m - np.arange(m)) * p[order]))
    out = np.empty(m)
    out[order] = adjusted
    return out.tolist()


def bootstrap_median_diff_ci(a, b, seed=0, n=10000, level=0.95):
    """Percentile-bootstrap interval of lower_median(a) - lower_median(b) (times to a level, a trial
    that never got there counted at its end: an interval of the censored medians)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.size == 0 or b.size == 0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)

    def lower_medians(x):
        resampled = np.sort(x[rng.integers(0, x.size, (n, x.size))], axis=1)
        return resampled[:, (x.size - 1) // 2]
    diff = lower_medians(a) - lower_medians(b)
    lo, hi = np.percentile(diff, [50 * (1 - level), 50 * (1 + level)])
    return float(lo), float(hi)
