"""Statistics a reviewer can check: intervals, paired rank tests with Holm's correction, effect sizes, Friedman ranks.

Everything is computed with scipy (no further package: each procedure is a few lines on top of scipy's tests,
and the tests check them against scipy's own references and hand-computed cases):

* success rates with Wilson's score interval (:func:`wilson_interval`);
* medians with a distribution-free interval from order statistics (:func:`median_interval`); unsolved runs
  enter a time as censored at the time limit (+inf: larger than every measured time), so the median is still
  defined while fewer than half of the runs are unsolved;
* pairwise comparisons of planners (:func:`compare_pairs`): Wilcoxon's signed-rank test over the runs that pair
  up (same scenario, same seed), Mann-Whitney's U test when fewer than :data:`MIN_PAIRS` do, Holm's step-down
  correction over the comparisons of one metric, and Cliff's delta as the effect size; the same comparisons of
  the values of a varied axis (a sampler, an objective, a smoother) within each planner;
* across scenarios (:func:`friedman_ranks`): Friedman's test over blocks (a scenario and seed) and the planners'
  mean ranks with Nemenyi's critical difference (Demšar 2006), drawn by the ``critical_difference`` figure.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

#: the confidence of every interval and the significance level of every test
CONFIDENCE = 0.95
ALPHA = 1.0 - CONFIDENCE
#: the fewest pairs of runs for Wilcoxon's signed-rank test; fewer, and the samples are compared unpaired
MIN_PAIRS = 6
#: the fewest values a median interval can be computed from at 95 % (with 5 the interval would cover 94 %)
MIN_MEDIAN_INTERVAL = 6


def wilson_interval(successes: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Wilson's score interval of a success rate (fractions in [0, 1]); ``(nan, nan)`` for ``n == 0``."""
    if n == 0:
        return math.nan, math.nan
    z = float(stats.norm.ppf(0.5 + confidence / 2))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return min(p, max(0.0, centre - half)), max(p, min(1.0, centre + half))  # contains p despite rounding


def median_interval(values: Sequence[float] | np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float, float]:
    """The median and a distribution-free ``confidence`` interval ``[x_(l), x_(u)]`` from order statistics.

    ``l`` is the largest rank with P(B < l) <= (1 - confidence) / 2 for B ~ Binomial(n, 1/2), and ``u = n + 1 - l``
    (symmetric ranks, coverage at least ``confidence``). Values may be +inf (censored: larger than every measured
    value); a median or bound on a censored value is +inf. NaN values are left out. With fewer than
    :data:`MIN_MEDIAN_INTERVAL` values the bounds are NaN (no interval of that coverage exists).
    """
    x = np.sort(np.asarray(values, dtype=float))
    x = x[~np.isnan(x)]
    n = len(x)
    if n == 0:
        return math.nan, math.nan, math.nan
    median = float(np.median(x)) if np.isfinite(x).all() else _censored_median(x)
    lower_rank = median_interval_rank(n, confidence)
    if lower_rank is None:
        return median, math.nan, math.nan
    low, high = float(x[lower_rank]), float(x[n - 1 - lower_rank])
    return median, low, high


def median_interval_rank(n: int, confidence: float = CONFIDENCE) -> int | None:
    """The 0-based rank ``l`` of :func:`median_interval`'s bounds among ``n`` sorted values (the interval is
    ``[x[l], x[n - 1 - l]]``), or None where no interval of that coverage exists (fewer than
    :data:`MIN_MEDIAN_INTERVAL` values)."""
    alpha = 1.0 - confidence
    lower_rank = int(stats.binom.ppf(alpha / 2, n, 0.5))  # smallest k with P(B <= k) >= alpha / 2
    if stats.binom.cdf(lower_rank, n, 0.5) > alpha / 2:
        lower_rank -= 1  # now P(B <= lower_rank) <= alpha / 2: x_(lower_rank + 1) is the lower bound
    return None if lower_rank < 0 or n < MIN_MEDIAN_INTERVAL else lower_rank


def _censored_median(x: np.ndarray) -> float:
    """The median of sorted values with +inf among them (+inf when the middle falls on one)."""
    n = len(x)
    middle = x[(n - 1) // 2], x[n // 2]
    if not (np.isfinite(middle[0]) and np.isfinite(middle[1])):
        return math.inf
    return float((middle[0] + middle[1]) / 2)


def cliffs_delta(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray) -> float:
    """Cliff's delta: P(a > b) - P(a < b) over all pairs of one value of ``a`` and one of ``b`` (in [-1, 1])."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if len(x) == 0 or len(y) == 0:
        return math.nan
    y = np.sort(y)
    greater = np.searchsorted(y, x, side="left").sum()  # pairs with y < x
    less = (len(y) - np.searchsorted(y, x, side="right")).sum()  # pairs with y > x
    return float((greater - less) / (len(x) * len(y)))


def effect_size_words(delta: float) -> str:
    """Romano et al.'s (2006) words for |Cliff's delta|: negligible < 0.147 <= small < 0.33 <= medium < 0.474 <=
    large."""
    size = abs(delta)
    if math.isnan(size):
        return "–"
    return "negligible" if size < 0.147 else "small" if size < 0.33 else "medium" if size < 0.474 else "large"


def holm(p_values: Sequence[float]) -> list[float]:
    """Holm's step-down adjusted p-values (NaN stays NaN and does not count as a test)."""
    p = np.asarray(p_values, dtype=float)
    adjusted = np.full(p.shape, math.nan)
    valid = np.flatnonzero(~np.isnan(p))
    order = valid[np.argsort(p[valid], kind="stable")]
    m = len(order)
    running = 0.0
    for rank, index in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[index]))
        adjusted[index] = running
    return adjusted.tolist()


@dataclass(frozen=True)
class Comparison:
    """One pairwise comparison of ``a`` and ``b``, two values of the column ``by`` (two planners, or two samplers,
    objectives or smoothers of one planner), on a metric within one group: ``group`` holds the values of the
    columns ``group_keys`` (e.g. a steer function; for an axis, the planner among them).

    ``delta`` is Cliff's delta of a's values against b's (negative: a's values tend to be lower); ``test`` is
    ``"wilcoxon"`` (``n_a == n_b == pairs``) or ``"mann-whitney"``; ``p_holm`` is Holm-adjusted over the
    comparisons of the same metric.
    """

    metric: str
    group: tuple[str, ...]
    a: str
    b: str
    n_a: int
    n_b: int
    pairs: int
    median_a: float
    median_b: float
    test: str
    p: float
    delta: float
    p_holm: float = math.nan
    by: str = "planner"
    group_keys: tuple[str, ...] = ()


def paired_values(rows: pd.DataFrame, metric: str, a: Any, b: Any, by: str = "planner") -> pd.DataFrame:
    """The runs of ``a`` and ``b`` (values of the column ``by``: planners by default) that pair up: same scenario
    and seed, both with a value; columns ``a`` and ``b``."""
    keyed = rows.dropna(subset=[metric]).groupby([by, "scenario_id", "seed"])[metric].median()
    table = pd.DataFrame({"a": keyed.get(a, pd.Series(dtype=float)), "b": keyed.get(b, pd.Series(dtype=float))})
    return table.dropna()


def compare(rows: pd.DataFrame, metric: str, a: Any, b: Any, group: tuple[str, ...] = (), by: str = "planner",
            group_keys: tuple[str, ...] = ()) -> Comparison:
    """Compare ``a`` and ``b``, values of the column ``by`` (planners by default), on ``metric`` over ``rows`` (one
    row per run; NaN: no value); ``group`` and ``group_keys`` only label the result.

    Wilcoxon's signed-rank test (two-sided, zero differences dropped as scipy's default ``wilcox``) over the
    paired runs when at least :data:`MIN_PAIRS` pair up, else Mann-Whitney's U test (two-sided). +inf values
    (censored) are ranked above every finite one.
    """
    values_a = rows.loc[rows[by] == a, metric].astype(float).dropna().to_numpy()
    values_b = rows.loc[rows[by] == b, metric].astype(float).dropna().to_numpy()
    pairs = paired_values(rows, metric, a, b, by)
    p = math.nan
    test = "–"
    if len(pairs) >= MIN_PAIRS:
        test = "wilcoxon"
        x, y = _rankable(pairs["a"].to_numpy(), pairs["b"].to_numpy())
        p = signed_rank_p(x - y) if np.any(x != y) else 1.0  # all differences zero: no evidence
    elif len(values_a) >= 2 and len(values_b) >= 2:
        test = "mann-whitney"
        x, y = _rankable(values_a, values_b)
        p = float(stats.mannwhitneyu(x, y, alternative="two-sided").pvalue)
    return Comparison(
        metric=metric,
        group=group,
        a=str(a),
        b=str(b),
        n_a=len(values_a),
        n_b=len(values_b),
        pairs=len(pairs),
        median_a=median_interval(values_a)[0],
        median_b=median_interval(values_b)[0],
        test=test,
        p=p,
        delta=cliffs_delta(values_a, values_b),
        by=by,
        group_keys=tuple(group_keys),
    )


#: the most pairs whose sign flips scipy's Wilcoxon test enumerates exactly when differences tie or are zero
EXACT_PERMUTATION_PAIRS = 13


def signed_rank_p(differences: np.ndarray) -> float:
    """Wilcoxon's signed-rank test's two-sided p-value of paired ``differences``, as ``scipy.stats.wilcoxon``'s
    default (zero differences dropped): with ties or zeros among up to :data:`EXACT_PERMUTATION_PAIRS` pairs, the
    same exact permutation test of the signs, with the statistic vectorized (scipy's own call evaluates it once per
    sign pattern in Python: a second per comparison); otherwise scipy's test."""
    d = np.asarray(differences, dtype=float)
    nonzero = d[d != 0]
    tied = len(np.unique(np.abs(nonzero))) < len(nonzero) or len(nonzero) < len(d)
    if not tied or len(d) > EXACT_PERMUTATION_PAIRS:
        return float(stats.wilcoxon(d).pvalue)
    ranks = np.zeros_like(d)
    ranks[d != 0] = stats.rankdata(np.abs(nonzero))

    def positive_rank_sum(sample: np.ndarray, axis: int = -1) -> np.ndarray:
        return np.sum(np.where(np.moveaxis(sample, axis, -1) > 0, ranks, 0.0), axis=-1)

    result = stats.permutation_test((d,), positive_rank_sum, permutation_type="samples", vectorized=True,
                                    alternative="two-sided")
    return float(result.pvalue)


def _rankable(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Both samples with +inf (censored) replaced by one value above every finite value of either (rank tests
    only see the order; censored values tie with each other)."""
    finite = np.concatenate([x[np.isfinite(x)], y[np.isfinite(y)]])
    top = (2.0 * float(np.abs(finite).max()) + 1.0) if len(finite) else 1.0
    return np.where(np.isinf(x), top, x), np.where(np.isinf(y), top, y)


def compare_values(rows: pd.DataFrame, metric: str, by: str = "planner",
                   group_keys: Sequence[str] = ()) -> list[Comparison]:
    """Every pair of values of the column ``by`` (missing values left out) compared on ``metric`` within each group
    of ``group_keys``; not adjusted (:func:`compare_pairs` adjusts)."""
    groups = rows.groupby(list(group_keys), sort=True, dropna=False) if group_keys else [((), rows)]
    found: list[Comparison] = []
    for key, group in groups:
        label = tuple(str(k) for k in (key if isinstance(key, tuple) else (key,)))
        values = sorted(group[by].dropna().unique(), key=str)
        found += [compare(group, metric, a, b, label, by, tuple(group_keys))
                  for a, b in itertools.combinations(values, 2)]
    return found


def compare_pairs(rows: pd.DataFrame, metric: str, group_keys: Sequence[str] = (),
                  axes: Sequence[tuple[str, Sequence[str]]] = ()) -> list[Comparison]:
    """Every pair of planners compared on ``metric`` within each group of ``group_keys`` and, for each ``(axis,
    keys)`` of ``axes``, every pair of the axis's values (two samplers, objectives, ...) within each group of
    ``keys`` (the planner among them), paired on scenario and seed; Holm-adjusted together."""
    found = compare_values(rows, metric, "planner", group_keys)
    for axis, keys in axes:
        found += compare_values(rows, metric, axis, keys)
    return holm_adjusted(found)


def holm_adjusted(comparisons: Sequence[Comparison]) -> list[Comparison]:
    """``comparisons`` with ``p_holm`` adjusted over all of them (Holm's method)."""
    adjusted = holm([c.p for c in comparisons])
    return [Comparison(**{**c.__dict__, "p_holm": q}) for c, q in zip(comparisons, adjusted, strict=True)]


@dataclass(frozen=True)
class FriedmanResult:
    """Friedman's test over ``blocks`` blocks of ``len(mean_ranks)`` planners: mean ranks (1 is best), chi²,
    p-value and Nemenyi's critical difference of mean ranks at :data:`ALPHA`."""

    metric: str
    mean_ranks: dict[str, float]
    blocks: int
    statistic: float
    p: float
    critical_difference: float


def nemenyi_critical_difference(planners: int, blocks: int, alpha: float = ALPHA) -> float:
    """Nemenyi's critical difference of mean ranks, q_alpha * sqrt(k (k + 1) / (6 N)), with q_alpha the
    studentized range quantile over sqrt(2) (Demšar 2006, Table 5)."""
    q = float(stats.studentized_range.ppf(1 - alpha, planners, np.inf)) / math.sqrt(2)
    return q * math.sqrt(planners * (planners + 1) / (6.0 * blocks))


def friedman_ranks(rows: pd.DataFrame, metric: str, lower_is_better: bool = True) -> FriedmanResult | None:
    """Friedman's test of the planners on ``metric`` over the blocks (scenario, seed) where every planner has a
    value (+inf: censored, ranked worst for lower-is-better); ``None`` for fewer than 3 planners or 2 blocks."""
    table = rows.dropna(subset=[metric]).groupby(["scenario_id", "seed", "planner"])[metric].median().unstack()
    table = table.dropna()
    if table.shape[1] < 3 or table.shape[0] < 2:
        return None
    values = table.to_numpy(dtype=float)
    oriented = values if lower_is_better else -values
    ranks = stats.rankdata(np.where(np.isinf(oriented), np.sign(oriented) * np.finfo(float).max, oriented), axis=1)
    columns = [values[:, j] for j in range(values.shape[1])]
    finite = [np.where(np.isinf(c), np.finfo(float).max, c) for c in columns]
    if np.all(ranks == ranks[:, :1]):
        statistic, p = 0.0, 1.0
    else:
        result = stats.friedmanchisquare(*finite)
        statistic, p = float(result.statistic), float(result.pvalue)
    return FriedmanResult(
        metric=metric,
        mean_ranks={str(name): float(rank) for name, rank in zip(table.columns, ranks.mean(axis=0), strict=True)},
        blocks=int(table.shape[0]),
        statistic=statistic,
        p=p,
        critical_difference=nemenyi_critical_difference(table.shape[1], table.shape[0]),
    )
