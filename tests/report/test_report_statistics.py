"""The report's statistics against scipy's references and hand-computed cases."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from benchmr.report.statistics import (
    cliffs_delta,
    compare,
    compare_pairs,
    effect_size_words,
    friedman_ranks,
    holm,
    median_interval,
    nemenyi_critical_difference,
    wilson_interval,
)


@pytest.mark.parametrize(("successes", "n"), [(0, 10), (3, 10), (10, 10), (17, 20), (1, 1)])
def test_wilson_interval_equals_scipys(successes: int, n: int) -> None:
    reference = stats.binomtest(successes, n).proportion_ci(confidence_level=0.95, method="wilson")
    assert wilson_interval(successes, n) == pytest.approx((reference.low, reference.high), abs=1e-12)


def test_wilson_interval_by_hand() -> None:
    # p = 0.5, n = 4, z = 1.959964: centre 0.5, half = z/(1+z²/4) * sqrt(1/16 + z²/64)
    z = 1.959963984540054
    half = z / (1 + z * z / 4) * math.sqrt(0.25 / 4 + z * z / 64)
    assert wilson_interval(2, 4) == pytest.approx((0.5 - half, 0.5 + half))
    assert all(math.isnan(v) for v in wilson_interval(0, 0))
    for n in range(1, 300):  # the interval holds the observed share, also where rounding would put it outside
        assert wilson_interval(n, n)[1] == 1.0 and wilson_interval(0, n)[0] == 0.0
        low, high = wilson_interval(n // 3, n)
        assert low <= (n // 3) / n <= high


@pytest.mark.parametrize("n", [6, 7, 10, 23, 60])
def test_median_interval_equals_scipys_order_statistic_interval(n: int) -> None:
    values = np.random.default_rng(n).lognormal(size=n)
    median, low, high = median_interval(values)
    reference = stats.quantile_test(values, p=0.5).confidence_interval(0.95)
    assert median == pytest.approx(np.median(values))
    assert (low, high) == pytest.approx((reference.low, reference.high))


def test_median_interval_by_hand_and_its_limits() -> None:
    # n = 10: P(B <= 1) = 11/1024 <= 0.025 < P(B <= 2) = 56/1024, so the bounds are x_(2) and x_(9)
    assert median_interval(np.arange(1.0, 11.0)) == (5.5, 2.0, 9.0)
    median, low, high = median_interval([1.0, 2.0, 3.0, 4.0, 5.0])  # 2/32 > 5 %: no 95 % interval exists
    assert median == 3.0 and math.isnan(low) and math.isnan(high)
    # censored values (+inf) count as larger than every value: the median stays finite below half of them
    median, low, high = median_interval([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, math.inf, math.inf, math.inf])
    assert (median, low, high) == (5.5, 2.0, math.inf)
    assert median_interval([1.0, math.inf, math.inf])[0] == math.inf


def test_cliffs_delta_by_hand_and_from_mann_whitney() -> None:
    assert cliffs_delta([1, 2], [3, 4]) == -1.0
    assert cliffs_delta([3, 4], [1, 2]) == 1.0
    assert cliffs_delta([1, 3], [2, 2]) == 0.0  # one pair above, one below per value
    assert cliffs_delta([1, 2, 3], [2]) == 0.0
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=17), rng.normal(0.5, size=11)
    u = stats.mannwhitneyu(a, b).statistic  # U counts pairs with a > b (ties 1/2): delta = 2U / (m n) - 1
    assert cliffs_delta(a, b) == pytest.approx(2 * u / (len(a) * len(b)) - 1)
    assert [effect_size_words(d) for d in (0.1, -0.2, 0.4, -0.9)] == ["negligible", "small", "medium", "large"]


def test_holm_by_hand() -> None:
    # sorted 0.01, 0.02, 0.04 (m = 3): 0.03, max(0.03, 0.04), max(0.04, 0.04) -> in input order
    assert holm([0.04, 0.01, 0.02]) == pytest.approx([0.04, 0.03, 0.04])
    assert holm([0.5, 0.6]) == pytest.approx([1.0, 1.0])
    adjusted = holm([math.nan, 0.01, 0.03])
    assert math.isnan(adjusted[0]) and adjusted[1:] == pytest.approx([0.02, 0.03])


def _runs(values: dict[str, list[float]], seeds: list[int] | None = None) -> pd.DataFrame:
    rows = []
    for planner, column in values.items():
        for i, value in enumerate(column):
            seed = seeds[i] if seeds is not None else i
            rows.append({"planner": planner, "scenario_id": f"s{seed}", "seed": seed, "m": value})
    return pd.DataFrame(rows)


def test_paired_runs_use_wilcoxon_and_unpaired_ones_mann_whitney() -> None:
    a = [10.0, 11.0, 12.5, 9.0, 10.5, 13.0, 12.0, 11.5]
    b = [12.0, 12.5, 13.0, 11.0, 12.0, 15.0, 13.5, 11.0]
    paired = compare(_runs({"a": a, "b": b}), "m", "a", "b")
    assert paired.test == "wilcoxon" and paired.pairs == 8
    assert paired.p == pytest.approx(stats.wilcoxon(a, b).pvalue)
    assert paired.delta == pytest.approx(cliffs_delta(a, b))
    rows = pd.concat([_runs({"a": a}), _runs({"b": b}, seeds=list(range(100, 108)))])
    unpaired = compare(rows, "m", "a", "b")
    assert unpaired.test == "mann-whitney" and unpaired.pairs == 0
    assert unpaired.p == pytest.approx(stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)


def test_censored_times_rank_above_every_measured_time() -> None:
    a = [0.1, 0.2, 0.15, 0.3, 0.12, 0.11]
    b = [math.inf] * 6  # never solved
    comparison = compare(_runs({"a": a, "b": b}), "m", "a", "b")
    assert comparison.delta == -1.0
    assert comparison.p == pytest.approx(stats.wilcoxon(a, [10.0] * 6).pvalue)


def test_compare_pairs_adjusts_over_every_comparison() -> None:
    rng = np.random.default_rng(3)
    rows = _runs({p: list(rng.normal(i, 1, 10)) for i, p in enumerate("abc")})
    comparisons = compare_pairs(rows, "m")
    assert [(c.a, c.b) for c in comparisons] == [("a", "b"), ("a", "c"), ("b", "c")]
    assert [c.p_holm for c in comparisons] == pytest.approx(holm([c.p for c in comparisons]))


def test_friedman_mean_ranks_and_statistic_equal_scipys() -> None:
    rng = np.random.default_rng(4)
    values = {p: list(rng.normal(i, 1, 12)) for i, p in enumerate("abc")}
    result = friedman_ranks(_runs(values), "m")
    assert result is not None and result.blocks == 12
    reference = stats.friedmanchisquare(*values.values())
    assert result.statistic == pytest.approx(reference.statistic) and result.p == pytest.approx(reference.pvalue)
    ranks = stats.rankdata(np.column_stack(list(values.values())), axis=1).mean(axis=0)
    assert list(result.mean_ranks.values()) == pytest.approx(list(ranks))
    assert friedman_ranks(_runs({"a": [1.0, 2.0], "b": [2.0, 3.0]}), "m") is None  # two planners: no Friedman


def test_nemenyi_critical_difference_matches_demsars_table() -> None:
    # Demšar (2006), Table 5(a): q_0.05 = 2.343 (k = 3), 2.569 (4), 2.728 (5); CD = q sqrt(k (k + 1) / (6 N))
    for k, q in ((3, 2.343), (4, 2.569), (5, 2.728)):
        assert nemenyi_critical_difference(k, 10) == pytest.approx(q * math.sqrt(k * (k + 1) / 60), rel=1e-3)


def test_signed_rank_p_is_scipys_wilcoxon_with_ties_and_zeros() -> None:
    from benchmr.report.statistics import signed_rank_p

    generator = np.random.default_rng(1)
    for n in (6, 9, 13, 14, 20):  # exact permutations up to 13 pairs, scipy's own test above
        for trial in range(10):
            d = np.round(generator.normal(0.3, 1.0, n), 1)
            d[0] = 0.0 if trial % 2 else d[0]
            d[1] = d[2]  # a tie
            assert signed_rank_p(d) == pytest.approx(float(stats.wilcoxon(d).pvalue), rel=1e-12)
    assert signed_rank_p(np.arange(1.0, 9.0)) == pytest.approx(float(stats.wilcoxon(np.arange(1.0, 9.0)).pvalue))
