"""Pairwise comparisons of a varied axis within a planner (Fig. 9: samplers; Fig. 10: objectives): Wilcoxon
signed-rank paired on scenario and seed, Holm, Cliff's delta, and the sentence in summary.md; a real difference is
found, a null one is never called better."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from benchmr.records import write_record
from benchmr.report.runs_table import collect
from benchmr.report.statistics import compare_pairs, holm
from benchmr.report.summary_tables import all_comparisons, compared_axes, summary_keys, summary_markdown
from report.report_records import make_record

SEEDS = range(1, 13)
#: the better value of each axis shortens rrt_star's paths by 2 m + a small per-seed amount; rrt's differences are
#: symmetric (+x and -x in pairs): no difference
SHIFT = {seed: 2.0 + 0.01 * seed for seed in SEEDS}
NULL = {seed: (-1) ** seed * 0.1 * ((seed + 1) // 2) for seed in SEEDS}


def _length(planner: str, better: bool, seed: int) -> float:
    """Uniform paths spread widely over the seeds (5 m per seed), so only a paired test sees the 2 m shift."""
    base = 50.0 + 5.0 * seed
    if not better:
        return base
    return base - SHIFT[seed] if planner == "rrt_star" else base + NULL[seed]


def _write_sweep(root: Path, axis: str, values: tuple[str, str]) -> Path:
    """rrt and rrt_star on ratio 0.1, seeds 1-12, each with the two ``values`` of ``axis`` (``sampler``: the
    planner's parameter, ``objective`` or ``smoother``: the component); ``values[1]`` is the better one for
    rrt_star (for smoothers: its smoothed paths; the raw paths are the same)."""
    for planner in ("rrt", "rrt_star"):
        for value in values:
            for seed in SEEDS:
                record: dict[str, Any] = make_record(planner, 0.1, seed)
                record["run_id"] += f"-{value}"
                record["status"] = "solved"  # every path a success here (make_record's rrt seed 1 collides)
                record["metrics"]["raw"]["collision_free"] = True
                if axis == "sampler":
                    record["components"]["planner"]["params"]["sampler"] = value
                else:
                    record["components"][axis]["name"] = value
                length = _length(planner, value == values[1], seed)
                for variant in ("raw", "smoothed"):
                    if axis == "smoother" and variant == "raw":  # one planner run, smoothed two ways
                        record["metrics"][variant]["path_length"] = _length(planner, False, seed) + 5.0
                    else:
                        record["metrics"][variant]["path_length"] = length - (5.0 if variant == "smoothed" else 0.0)
                write_record(record, root / f"{axis}={value},planner={planner}" / f"seed={seed}")
    return root


@pytest.mark.parametrize(("axis", "column", "values"), [
    ("sampler", "planner.sampler", ("uniform", "halton")),
    ("objective", "objective", ("path_length", "max_min_clearance"))])
def test_a_known_difference_is_found_paired_and_a_null_one_is_not(tmp_path: Path, axis: str, column: str,
                                                                  values: tuple[str, str]) -> None:
    runs, _ = collect(_write_sweep(tmp_path / "sweep", axis, values))
    keys = summary_keys(runs)
    assert column in keys and (column, [k for k in keys if k != column]) in compared_axes(keys)
    found = [c for c in all_comparisons(runs) if c.by == column and c.metric == "path_length"]
    assert {(c.group, c.a, c.b) for c in found} == {
        ((planner, variant), *sorted(values)) for planner in ("rrt", "rrt_star") for variant in ("raw", "smoothed")}
    for c in found:
        assert c.test == "wilcoxon" and c.pairs == 12 and c.group_keys == ("planner", "variant")
        better_first = c.a == values[1]
        differences = [(_length(c.group[0], better_first, s) - _length(c.group[0], not better_first, s))
                       for s in SEEDS]
        assert c.p == pytest.approx(stats.wilcoxon(differences).pvalue)
        if c.group[0] == "rrt_star":
            assert c.p_holm < 0.05
            assert (c.delta < 0) == better_first  # the better value's paths are shorter
        else:
            assert c.p == pytest.approx(1.0) and c.p_holm == pytest.approx(1.0)
    # unpaired, the 2 m shift is lost in the 5 m per seed spread: the pairing is what finds it
    star = runs[(runs["planner"] == "rrt_star") & (runs["variant"] == "raw")]
    unpaired = stats.mannwhitneyu(*(star.loc[star[column] == v, "path_length"] for v in values)).pvalue
    assert unpaired > 0.2
    text = summary_markdown(runs)
    label = column.removeprefix("planner.")
    sentence = (f"planner rrt_star, variant raw: {label} {values[1]}'s path length is lower than {label} "
                f"{values[0]}'s")
    assert sentence in text and f": {label} {values[1]} is better." in text
    assert f"planner rrt, variant raw: {label}" not in text and f"planner rrt, variant smoothed: {label}" not in text
    assert f"#### Pairwise comparisons of the {label} values within a planner" in text


def test_the_planner_comparisons_stay_and_holm_covers_both_kinds(tmp_path: Path) -> None:
    runs, _ = collect(_write_sweep(tmp_path / "sweep", "sampler", ("uniform", "halton")))
    comparisons = [c for c in all_comparisons(runs) if c.metric == "path_length"]
    planners = [c for c in comparisons if c.by == "planner"]
    assert {(c.a, c.b) for c in planners} == {("rrt", "rrt_star")} and len(planners) == 4  # 2 samplers x 2 variants
    assert [c.p_holm for c in comparisons] == pytest.approx(holm([c.p for c in comparisons]))


def test_compare_pairs_compares_an_axis_within_each_planner() -> None:
    rng = np.random.default_rng(5)
    rows = []
    for planner, shift in (("prm", 3.0), ("prm_star", 0.0)):
        for seed in range(10):
            base = rng.normal(40.0, 8.0)
            for objective, offset in (("path_length", 0.0), ("min_curvature", shift + rng.normal(0, 0.1))):
                rows.append({"planner": planner, "objective": objective, "scenario_id": f"s{seed}", "seed": seed,
                             "m": base + offset})
    table = pd.DataFrame(rows)
    comparisons = compare_pairs(table, "m", ["objective"], axes=[("objective", ["planner"])])
    axis = {c.group: c for c in comparisons if c.by == "objective"}
    assert set(axis) == {("prm",), ("prm_star",)}
    assert axis[("prm",)].p_holm < 0.05 and axis[("prm",)].delta > 0  # min_curvature's values are the higher
    assert axis[("prm_star",)].p_holm > 0.05
    assert [c.p_holm for c in comparisons] == pytest.approx(holm([c.p for c in comparisons]))


def test_smoothers_are_compared_on_their_smoothed_paths_only(tmp_path: Path) -> None:
    runs, _ = collect(_write_sweep(tmp_path / "sweep", "smoother", ("shortcut", "grips")))
    found = [c for c in all_comparisons(runs) if c.by == "smoother" and c.metric == "path_length"]
    assert {c.group for c in found} == {("rrt", "smoothed"), ("rrt_star", "smoothed")}
    star = next(c for c in found if c.group[0] == "rrt_star")
    assert (star.a, star.b) == ("grips", "shortcut") and star.delta < 0 and star.p_holm < 0.05
    assert "planner rrt_star, variant smoothed: smoother grips's path length is lower than smoother shortcut's" \
        in summary_markdown(runs)
