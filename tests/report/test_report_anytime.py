"""The anytime figure's numbers on analytic cases: the median best cost over ALL runs (an unsolved run is +inf),
its order-statistic interval and the solved share's Wilson band, checked against hand-computed values and against
benchmr.report.statistics run on each time separately."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from benchmr.report.figures import FIGURES, ReportData, anytime_curves
from benchmr.report.statistics import median_interval, wilson_interval


def _runs(outcomes: dict[str, tuple[bool, bool]], time_limit: float = 10.0) -> pd.DataFrame:
    """One row per run of planner ``p`` on one scenario; ``outcomes``: run id -> (exact, collision_free)."""
    return pd.DataFrame(
        [{"run_id": run_id, "planner": "p", "found": True, "exact": exact, "collision_free": free,
          "planning_time": time_limit, "time_limit": time_limit, "scenario_id": "s", "env": "e", "steer": "st",
          "seed": k, "variant": "raw", "smoother": "none",
          "status": "solved" if exact and free else "colliding" if exact else "approximate"}
         for k, (run_id, (exact, free)) in enumerate(outcomes.items())]
    )  # fmt: skip


def _progress(entries: dict[str, list[tuple[float, float]]]) -> pd.DataFrame:
    return pd.DataFrame(
        [{"run_id": run_id, "planner": "p", "time": t, "best_cost": c} for run_id, steps in entries.items()
         for t, c in steps]
    )  # fmt: skip


def _at(curve_grid: np.ndarray, time: float) -> int:
    """The first grid index at or after ``time`` (s)."""
    return int(np.searchsorted(curve_grid, time * (1 + 1e-9)))


FOUR = {
    "a": [(1.0, 10.0), (3.0, 8.0), (5.0, 5.0)],
    "b": [(2.0, 12.0)],
    "c": [(2.5, 11.0), (6.0, 9.0)],
    "d": [(4.0, 30.0)],  # a slow run with a long first path
}


def test_the_median_over_four_runs_is_known_at_every_time() -> None:
    runs = _runs(dict.fromkeys(FOUR, (True, True)))
    curve = anytime_curves(runs, _progress(FOUR))["p"]
    expected = [(0.9, math.nan), (1.5, math.nan), (2.2, math.nan),  # fewer than 3 of 4 solved: no median
                (2.6, (11 + 12) / 2), (3.5, (11 + 12) / 2),  # {10 or 8, 11, 12, inf}
                (4.5, (11 + 12) / 2),  # {8, 11, 12, 30}: the slow run joins, the median does not rise
                (5.5, (11 + 12) / 2), (7.0, (9 + 12) / 2)]  # fmt: skip
    for time, median in expected:
        value = curve.median[_at(curve.grid, time)]
        assert (math.isnan(value) and math.isnan(median)) or value == pytest.approx(median), time
    finite = curve.median[np.isfinite(curve.median)]
    assert np.all(np.diff(finite) <= 0)  # every run's best cost only falls: so does the median over all runs
    # four runs: no 95 % interval from order statistics exists
    assert np.isnan(curve.low).all() and np.isnan(curve.high).all()
    shares = {0.9: 0, 1.5: 25, 2.2: 50, 2.6: 75, 4.5: 100}
    for time, share in shares.items():
        at = _at(curve.grid, time)
        low, high = wilson_interval(share // 25, 4)
        assert curve.solved[at] == share
        assert curve.solved_low[at] == pytest.approx(100 * low) and curve.solved_high[at] == pytest.approx(100 * high)


def test_the_survivorship_median_would_rise_where_this_one_does_not() -> None:
    """The same runs, the old way (median over the runs solved by then): 11 before the slow run, 11.5 after."""
    runs = _runs(dict.fromkeys(FOUR, (True, True)))
    curve = anytime_curves(runs, _progress(FOUR))["p"]
    before, after = _at(curve.grid, 3.5), _at(curve.grid, 4.5)
    assert float(np.median([8.0, 11.0, 12.0])) < float(np.median([8.0, 11.0, 12.0, 30.0]))
    assert curve.median[before] == curve.median[after] == pytest.approx(11.5)


def test_colliding_and_approximate_runs_count_as_unsolved_even_with_progress() -> None:
    entries = {**FOUR, "x": [(0.5, 1.0)], "y": [(0.5, 2.0)]}
    outcomes = {**dict.fromkeys(FOUR, (True, True)), "x": (True, False), "y": (False, False)}
    curve = anytime_curves(_runs(outcomes), _progress(entries))["p"]
    assert curve.runs == 6 and curve.solved.max() == pytest.approx(400 / 6)
    late = _at(curve.grid, 7.0)
    assert curve.median[late] == pytest.approx((12 + 30) / 2)  # {5, 9, 12, 30, inf, inf}: 3rd and 4th of 6
    assert curve.solved[_at(curve.grid, 0.6)] == 0  # x's and y's progress at 0.5 s does not count


def test_the_interval_of_the_median_matches_order_statistics_at_every_time() -> None:
    entries = {f"r{i}": [(i + 1.0, 10.0 + i)] for i in range(10)}
    curve = anytime_curves(_runs(dict.fromkeys(entries, (True, True)), time_limit=20.0), _progress(entries))["p"]
    at = _at(curve.grid, 10.5)
    assert (curve.median[at], curve.low[at], curve.high[at]) == (14.5, 11.0, 18.0)  # ranks 2 and 9 of 10
    at = _at(curve.grid, 6.5)  # six solved, four +inf
    assert (curve.median[at], curve.low[at], curve.high[at]) == (14.5, 11.0, math.inf)
    for k, time in enumerate(curve.grid):
        values = [min([c for t, c in steps if t <= time], default=math.inf) for steps in entries.values()]
        median, low, high = median_interval(values)
        assert (curve.median[k] if np.isfinite(median) else math.inf) == pytest.approx(median)
        if np.isfinite(low):
            assert curve.low[k] == low and curve.high[k] == high
        else:
            assert np.isnan(curve.low[k]) and np.isnan(curve.high[k])


def test_the_figure_draws_an_unbounded_band_to_the_top_of_the_panel(tmp_path: object) -> None:
    entries = {f"r{i}": [(i + 1.0, 10.0 + i)] for i in range(10)}
    runs = _runs(dict.fromkeys(entries, (True, True)), time_limit=20.0)
    data = ReportData(runs=runs, progress=_progress(entries).assign(seed=0), sweep_dir=None)  # type: ignore[arg-type]
    figure = FIGURES["anytime"](data)
    cost_ax = figure.axes[0]
    top = cost_ax.get_ylim()[1]
    assert 18.0 < top < 20.0  # a little above the largest finite bound (18), not stretched to infinity
    assert "+∞" in figure.legends[0].get_title().get_text()
