"""Claims of an experiment file: parsed as plain data (unknown keys refused in one line), tested on records with
known answers (a clearly better group is reproduced, the reversed claim contradicted, a tiny sample inconclusive
with a large detectable effect; a monotone series is a trend), the report's claims section redrawn from the
records folder alone, and the dry run's count of runs and CPU-hours."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from omegaconf import OmegaConf
from report.report_records import make_record

from benchmr.records import write_record
from benchmr.report.claims import (
    SECTION_MARK,
    ClaimError,
    detectable_paired,
    detectable_trend,
    detectable_unpaired,
    judge_claims,
    parse_claims,
    sweep_claims,
)
from benchmr.report.runs_table import collect
from benchmr.sweep_plan import RUN_OVERHEAD_S, cpu_hours, plan_text
from benchmr.trust import RefusedConfig, check_shared

REPOSITORY = Path(__file__).resolve().parents[1]
BENCHMR = [sys.executable, "-c", "from benchmr.app import main; main()"]

SHORTER = {"id": "star_shorter", "figure": "Fig. X", "words": "rrt_star finds shorter paths than rrt",
           "metric": "path_length", "a": {"planner": "rrt_star"}, "b": {"planner": "rrt"}, "expect": "lower"}
TREND = {"id": "longer_when_dense", "words": "paths grow with the obstacle ratio", "metric": "path_length",
         "trend": "env.obstacle_ratio", "per": "planner", "expect": "increasing"}


def _write(root: Path, seeds: range, ratios: tuple[float, ...] = (0.1,), claims: list[dict[str, Any]] | None = None,
           length: Any = None) -> Path:
    """rrt and rrt_star on each ratio and seed, every path a success; path length ``length(planner, ratio, seed)``
    (default: rrt_star 2 m + 0.01 m * seed shorter than rrt's 50 + 5 * seed m); a multirun.yaml with ``claims``."""
    def default(planner: str, ratio: float, seed: int) -> float:
        return 50.0 + 5.0 * seed - ((2.0 + 0.01 * seed) if planner == "rrt_star" else 0.0)

    length = length or default
    for planner in ("rrt", "rrt_star"):
        for ratio in ratios:
            for seed in seeds:
                record = make_record(planner, ratio, seed)
                record["status"] = "solved"
                for variant in ("raw", "smoothed"):
                    block = record["metrics"][variant]
                    block.update(found=True, exact=True, collision_free=True)
                    block["path_length"] = length(planner, ratio, seed) - (5.0 if variant == "smoothed" else 0.0)
                write_record(record, root / f"env.obstacle_ratio={ratio},planner={planner}" / f"seed={seed}")
    if claims is not None:
        OmegaConf.save(OmegaConf.create({"claims": claims, "seed": 0}), root / "multirun.yaml")
    return root


# ---- parsing and refusing --------------------------------------------------------------------------------------


def test_claims_parse_as_plain_data() -> None:
    claims = parse_claims([SHORTER, TREND, {**SHORTER, "id": "vs_constant", "b": 55}])
    assert [c.id for c in claims] == ["star_shorter", "longer_when_dense", "vs_constant"]
    assert claims[0].a == {"planner": "rrt_star"} and claims[0].b == {"planner": "rrt"}
    assert claims[1].trend == "env.obstacle_ratio" and claims[1].per == "planner"
    assert claims[2].b == 55.0
    assert claims[0].compared() == "planner=rrt_star vs planner=rrt"


@pytest.mark.parametrize(("claim", "message"), [
    ({**SHORTER, "expectt": "lower"}, "claims[0].expectt: no such claim key"),
    ({**SHORTER, "metric": "path_lenght"}, "claims[0] (star_shorter).metric: 'path_lenght' is not a metric"),
    ({**SHORTER, "expect": "better"}, "claims[0] (star_shorter).expect: expected one of lower, higher"),
    ({**TREND, "expect": "lower"}, "expected one of increasing, decreasing for a trend"),
    ({k: v for k, v in SHORTER.items() if k != "b"}, "expected two groups a and b"),
    ({**SHORTER, "a": {"planner": "${oc.env:HOME}"}}, "claims[0].a.planner: a claim is plain data"),
    ({**SHORTER, "a": ["rrt"]}, "claims[0] (star_shorter).a: expected a mapping of run columns"),
])
def test_a_bad_claim_is_refused_in_one_line_naming_the_file_and_key(claim: dict[str, Any], message: str) -> None:
    with pytest.raises(RefusedConfig) as refused:
        check_shared(OmegaConf.create({"claims": [claim]}), "_global_", "sweeps/mine.yaml")
    text = str(refused.value)
    assert text.startswith("sweeps/mine.yaml: ") and message in text and "\n" not in text


def test_a_duplicate_id_and_a_non_list_are_refused() -> None:
    with pytest.raises(ClaimError, match=r"claims\[1\] \(star_shorter\).id: 'star_shorter' is used"):
        parse_claims([SHORTER, SHORTER])
    with pytest.raises(RefusedConfig, match="claims: expected a list of claims"):
        check_shared(OmegaConf.create({"claims": {"id": "x"}}), "_global_", "sweeps/mine.yaml")


def test_every_shipped_experiment_file_has_valid_claims() -> None:
    files = sorted((REPOSITORY / "sweeps").glob("*.yaml"))
    with_claims = 0
    for path in files:
        claims = yaml.safe_load(path.read_text()).get("claims")
        with_claims += bool(parse_claims(claims, f"{path.name}: claims"))
    assert with_claims >= 7  # one file per figure of Fig. 6-12 at least


# ---- verdicts on records with known answers --------------------------------------------------------------------


def test_a_clearly_better_group_is_reproduced_and_the_reversed_claim_contradicted(tmp_path: Path) -> None:
    runs, _ = collect(_write(tmp_path / "sweep", range(1, 13)))
    reversed_claim = {**SHORTER, "id": "star_longer", "expect": "higher"}
    verdicts = judge_claims(parse_claims([SHORTER, reversed_claim]), runs)
    assert [v.verdict for v in verdicts] == ["reproduced", "contradicted"]
    for v in verdicts:
        assert v.test.startswith("Wilcoxon") and v.n == 12  # paired on scenario and seed
        assert v.effect == pytest.approx(-1.0)  # every pair: rrt_star shorter
        assert v.p_holm < 0.05 and v.p_holm == pytest.approx(min(1.0, 2 * v.p))  # Holm over the file's 2 tests
        assert v.detectable == pytest.approx(detectable_paired(12, 0.05 / 2))


def test_a_null_difference_is_inconclusive_not_reproduced(tmp_path: Path) -> None:
    def same(planner: str, ratio: float, seed: int) -> float:
        return 50.0 + 5.0 * seed + (0.1 * ((seed + 1) // 2) * (-1) ** seed if planner == "rrt_star" else 0.0)

    runs, _ = collect(_write(tmp_path / "sweep", range(1, 13), length=same))
    (verdict,) = judge_claims(parse_claims([SHORTER]), runs)
    assert verdict.verdict == "inconclusive" and verdict.p_holm > 0.05
    assert "not significant" in verdict.why


def test_a_tiny_sample_is_inconclusive_with_a_large_detectable_effect(tmp_path: Path) -> None:
    runs, _ = collect(_write(tmp_path / "sweep", range(1, 4)))  # 3 seeds: fewer pairs than the paired test needs
    (verdict,) = judge_claims(parse_claims([SHORTER]), runs)
    assert verdict.verdict == "inconclusive" and verdict.test == "Mann-Whitney U" and verdict.n == 6
    assert math.isinf(verdict.detectable)  # 3 against 3 values: p >= 0.1, whatever the data
    assert "n too small to detect any effect" in verdict.why
    assert detectable_unpaired(10, 10, 0.05) > 0.5 > detectable_unpaired(100, 100, 0.05)


def test_smoothed_paths_are_compared_with_raw_ones_paired_on_the_run(tmp_path: Path) -> None:
    runs, _ = collect(_write(tmp_path / "sweep", range(1, 9)))
    claim = {"id": "smoothing_shortens", "words": "smoothing shortens paths", "metric": "path_length",
             "a": {"variant": "smoothed"}, "b": {"variant": "raw"}, "within": {"planner": "rrt"}, "expect": "lower"}
    (verdict,) = judge_claims(parse_claims([claim]), runs)
    assert verdict.verdict == "reproduced" and verdict.n == 8 and verdict.effect == pytest.approx(-1.0)


def test_a_monotone_series_is_a_trend_per_planner(tmp_path: Path) -> None:
    ratios = (0.05, 0.1, 0.15, 0.25, 0.3)  # (make_record fails rrt at 0.2)

    def grows(planner: str, ratio: float, seed: int) -> float:  # rrt: up with the ratio; rrt_star: flat noise
        return 50.0 + (100.0 * ratio if planner == "rrt" else 0.3 * ((seed * 7 + int(ratio * 100)) % 5)) + 0.01 * seed

    runs, _ = collect(_write(tmp_path / "sweep", range(1, 5), ratios, length=grows))
    verdicts = judge_claims(parse_claims([TREND]), runs)
    assert (verdicts[0].group, verdicts[0].verdict) == ("planner=rrt", "reproduced")
    assert verdicts[0].effect > 0.9 and verdicts[0].n == 20 and verdicts[0].test == "Spearman"
    assert verdicts[1].group == "planner=rrt_star" and verdicts[1].verdict == "inconclusive"
    assert detectable_trend(20, 0.025) == pytest.approx(verdicts[0].detectable)
    falling = judge_claims(parse_claims([{**TREND, "expect": "decreasing"}]), runs)
    assert falling[0].verdict == "contradicted"


def test_a_claim_on_a_column_the_records_lack_is_inconclusive_with_why(tmp_path: Path) -> None:
    runs, _ = collect(_write(tmp_path / "sweep", range(1, 7)))
    claim = {**SHORTER, "a": {"planner": "rrt_star", "planner.sampler": "halton"}}
    (verdict,) = judge_claims(parse_claims([claim]), runs)
    assert verdict.verdict == "inconclusive" and verdict.why == "the records have no column planner.sampler"


# ---- the report redraws them from the records folder -------------------------------------------------------------


def test_the_report_redraws_the_verdicts_from_the_sweep_folder(tmp_path: Path) -> None:
    from benchmr.report.generate import generate_report

    root = _write(tmp_path / "sweep", range(1, 9), claims=[SHORTER])
    claims, source = sweep_claims(root)
    assert [c.id for c in claims] == ["star_shorter"] and source is not None and source.endswith("multirun.yaml")
    for _ in range(2):  # the second report keeps its summary and replaces (never repeats) the claims section
        folder = generate_report(root, figures=["summary"], jobs=1)
        summary = (folder / "summary.md").read_text()
        assert summary.count(SECTION_MARK) == 1 and "| star_shorter | Fig. X | path_length |" in summary
        assert "reproduced" in (folder / "claims.md").read_text()
        assert "star_shorter" in (folder / "index.html").read_text()
    csv = (folder / "claims.csv").read_text().splitlines()
    assert csv[0].startswith("claim,figure,words") and csv[1].startswith("star_shorter,Fig. X,")
    (root / "multirun.yaml").unlink()  # a job's own composed config holds them too
    (root / "env.obstacle_ratio=0.1,planner=rrt" / ".hydra").mkdir()
    OmegaConf.save(OmegaConf.create({"claims": [TREND]}),
                   root / "env.obstacle_ratio=0.1,planner=rrt" / ".hydra" / "config.yaml")
    assert [c.id for c in sweep_claims(root)[0]] == ["longer_when_dense"]


# ---- the dry run ---------------------------------------------------------------------------------------------------


def test_plan_text_counts_runs_and_cpu_hours() -> None:
    jobs = [(0.5, 3), (0.5, 3), (2.0, 3), (2.0, 3)]
    assert cpu_hours(jobs) == pytest.approx((6 * (0.5 + RUN_OVERHEAD_S) + 6 * (2.0 + RUN_OVERHEAD_S)) / 3600)
    text = plan_text("outputs/sweeps/x", jobs, 2)
    assert "4 jobs, 12 runs (time limit: runs 0.5 s: 6, 2 s: 6)" in text and "nothing ran" in text
    assert "cluster" in plan_text("x", [(60.0, 1000)], 2)


def test_dry_run_counts_a_sweep_with_known_axes_and_runs_nothing(tmp_path: Path) -> None:
    (tmp_path / "sweeps").mkdir()
    (tmp_path / "sweeps" / "mine.yaml").write_text(
        "# @package _global_\nexperiment: {name: mine, version: 1}\ncontrol: {seeds: [0, 1, 2]}\n"
        "claims:\n  - {id: c, words: w, metric: path_length, a: {planner: rrt}, b: {planner: rrt_star}, "
        "expect: lower}\n"
        "hydra:\n  sweeper:\n    params:\n      planner: rrt,rrt_star,kpiece\n      time_limit: 0.5,2\n")
    environment = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    result = subprocess.run([*BENCHMR, "-m", "+sweep=mine", "--dry-run"], capture_output=True, text=True,
                            cwd=tmp_path, timeout=300, check=False, env=environment)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "6 jobs, 18 runs (time limit: runs 0.5 s: 9, 2 s: 9)" in result.stdout
    assert f"at most {(9 * 0.55 + 9 * 2.05) / 3600:.2f} CPU-hours" in result.stdout
    assert not (tmp_path / "outputs").exists()  # nothing written
    (tmp_path / "sweeps" / "mine.yaml").write_text(
        (tmp_path / "sweeps" / "mine.yaml").read_text().replace("expect: lower", "expect: lower, expected: x"))
    refused = subprocess.run([*BENCHMR, "-m", "+sweep=mine", "--dry-run"], capture_output=True, text=True,
                             cwd=tmp_path, timeout=300, check=False, env=environment)
    assert refused.returncode == 2
    assert refused.stderr.strip().splitlines() == [
        "benchmr: sweeps/mine.yaml: claims[0].expected: no such claim key (expected one of id, figure, words, "
        "metric, a, b, within, trend, per, expect, note)"]


def test_a_trend_along_a_time_limit_is_ranked_within_each_map(tmp_path: Path) -> None:
    root = tmp_path / "sweep"
    for limit in (0.5, 1.0, 2.0):
        for seed in range(1, 7):  # maps 10 m apart; on each, 0.5 m shorter per doubling of the limit
            record = make_record("rrt_star", 0.1, seed)
            record.update(run_id=f"{record['run_id']}-{limit}", status="solved", time_limit=limit)
            record["config"]["time_limit"] = limit
            record["metrics"]["raw"].update(found=True, exact=True, collision_free=True,
                                            path_length=50.0 + 10.0 * seed - {0.5: 0.0, 1.0: 0.5, 2.0: 1.0}[limit])
            record["metrics"]["smoothed"] = None
            write_record(record, root / f"time_limit={limit}" / f"seed={seed}")
    runs, _ = collect(root)
    claim = {"id": "shorter_with_time", "words": "w", "metric": "path_length", "trend": "time_limit",
             "expect": "decreasing"}
    (verdict,) = judge_claims(parse_claims([claim]), runs)
    assert verdict.test == "Spearman within maps" and verdict.n == 18
    assert verdict.effect == pytest.approx(-1.0) and verdict.verdict == "reproduced"
