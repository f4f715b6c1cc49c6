"""The comparisons papers make, in the summary: steer functions and a run's smoothed path against its raw one
(paired on the run), Spearman trends along a swept parameter, normalized curvature and AOL columns; and the
distributions figure of a sweep that varies only one planner's sampler (Fig. 9: it was left out, the sampler
column being pandas' ``str`` dtype)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from report.report_records import make_record

from benchmr.records import write_record
from benchmr.report.figures import ReportData
from benchmr.report.figures.distributions import distributions_figure
from benchmr.report.runs_table import collect, planner_choices
from benchmr.report.summary_tables import all_comparisons, all_trends, summary_keys, summary_markdown

SEEDS = range(1, 9)


def _sweep(root: Path, vary: str) -> Path:
    """One planner (rrt_star) on ratio 0.1: ``vary`` "steer" (dubins, reeds_shepp: 3 m shorter), "sampler"
    (uniform, halton) or "ratio" (0.05 ... 0.3: 10 m longer per 0.1); smoothed paths 5 m shorter."""
    values: dict[str, list[Any]] = {"steer": ["dubins", "reeds_shepp"], "sampler": ["uniform", "halton"],
                                    "ratio": [0.05, 0.1, 0.15, 0.25, 0.3]}
    for value in values[vary]:
        for seed in SEEDS:
            ratio = value if vary == "ratio" else 0.1
            record = make_record("rrt_star", ratio, seed)
            record["run_id"] += f"-{value}"
            record["status"] = "solved"
            if vary == "steer":
                record["components"]["steer"]["name"] = value
            if vary == "sampler":
                record["components"]["planner"]["params"]["sampler"] = value
            length = 50.0 + 5.0 * seed - (3.0 + 0.01 * seed if value == "reeds_shepp" else 0.0) \
                + (100.0 * ratio if vary == "ratio" else 0.0)
            for variant in ("raw", "smoothed"):
                block = record["metrics"][variant]
                block.update(found=True, exact=True, collision_free=True)
                block["path_length"] = length - (5.0 + 0.01 * seed if variant == "smoothed" else 0.0)
            write_record(record, root / f"job={value}" / f"seed={seed}")
    return root


def test_steer_functions_and_smoothed_against_raw_are_compared_paired(tmp_path: Path) -> None:
    runs, _ = collect(_sweep(tmp_path / "sweep", "steer"))
    keys = summary_keys(runs)
    assert keys == ["planner", "steer", "variant"]
    found = [c for c in all_comparisons(runs) if c.metric == "path_length"]
    steer = [c for c in found if c.by == "steer"]
    variant = [c for c in found if c.by == "variant"]
    assert {c.group for c in steer} == {("rrt_star", "raw"), ("rrt_star", "smoothed")}
    # dubins' paths are the longer ones
    assert all(c.test == "wilcoxon" and c.pairs == 8 and c.p_holm < 0.05 and c.delta > 0 for c in steer)
    assert {c.group for c in variant} == {("rrt_star", "dubins"), ("rrt_star", "reeds_shepp")}
    assert all(c.a == "raw" and c.pairs == 8 and c.p_holm < 0.05 for c in variant)  # paired on the run
    text = summary_markdown(runs)
    assert "the smoothed path's path length is lower than the raw path's" in text
    assert "steer reeds_shepp's path length is lower than steer dubins's" in text
    assert "| normalized curvature | AOL (rad/m) |" in text


def test_a_swept_parameter_gets_a_spearman_trend_per_planner(tmp_path: Path) -> None:
    runs, _ = collect(_sweep(tmp_path / "sweep", "ratio"))
    assert "env.obstacle_ratio" in summary_keys(runs)
    trends = [t for t in all_trends(runs) if t.metric == "path_length" and t.group == ("rrt_star", "raw")]
    assert len(trends) == 1 and trends[0].axis == "env.obstacle_ratio" and trends[0].n == 40
    assert trends[0].rho > 0.5 and trends[0].p_holm < 0.05  # 25 m over the ratios against 35 m over the seeds
    assert "#### Trends along env.obstacle_ratio (Spearman)" in summary_markdown(runs)


def test_a_sweep_of_one_planners_sampler_draws_its_distributions(tmp_path: Path) -> None:
    runs, progress = collect(_sweep(tmp_path / "sweep", "sampler"))
    assert planner_choices(runs) == ["planner.sampler"]
    assert summary_keys(runs) == ["planner.sampler", "planner", "variant"]
    figure = distributions_figure(ReportData(runs=runs, progress=progress, sweep_dir=tmp_path / "sweep"))
    labels = {t.get_text() for ax in figure.axes for t in ax.get_xticklabels()}
    assert {"halton\nraw", "uniform\nsmoothed"} <= labels
