"""``benchmr-report A B``: two sweeps side by side and compared group by group."""

from __future__ import annotations

import json
import shutil
import sqlite3
from pathlib import Path

import pytest
from PIL import Image

from benchmr.report import generate_report
from benchmr.report.compare import compare_sweeps, comparisons
from benchmr.report.generate import main
from benchmr.report.runs_table import collect, record_files
from benchmr.report.statistics import cliffs_delta


@pytest.fixture
def two_sweeps(sweep: Path, tmp_path: Path) -> tuple[Path, Path]:
    """B: A's records with every rrt path 10 m longer (a regression of one planner)."""
    longer = tmp_path / "longer"
    shutil.copytree(sweep, longer)
    for path in record_files(longer):
        record = json.loads(path.read_text())
        if record["components"]["planner"]["name"] == "rrt" and record["metrics"]["raw"]["path_length"] is not None:
            record["metrics"]["raw"]["path_length"] += 10.0
            path.write_text(json.dumps(record))
    return sweep, longer


def test_groups_are_compared_between_the_sweeps(two_sweeps: tuple[Path, Path]) -> None:
    a, b = two_sweeps
    runs_a, runs_b = collect(a)[0], collect(b)[0]
    keys, found = comparisons(runs_a, runs_b, ("A", "B"))
    assert keys == ["env.obstacle_ratio", "planner", "variant"]
    lengths = {c.group: c for c in found if c.metric == "path_length"}
    rrt = lengths[("0.1", "rrt", "raw")]
    # seed 1's path collides (not a success): lengths of seeds 2 and 3 only
    assert (rrt.median_a, rrt.median_b) == (62.5, 72.5)
    assert rrt.test == "mann-whitney" and rrt.pairs == 2  # 2 pairs: fewer than a signed-rank test needs
    assert rrt.delta == cliffs_delta([62, 63], [72, 73]) == -1.0
    unchanged = lengths[("0.1", "rrt_star", "raw")]
    assert unchanged.delta == 0.0 and unchanged.p == pytest.approx(1.0)
    assert lengths[("0.1", "rrt", "smoothed")].median_a == lengths[("0.1", "rrt", "smoothed")].median_b


def test_compare_writes_figures_side_by_side_a_table_and_a_page(
    two_sweeps: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a, b = two_sweeps
    database = tmp_path / "both.db"
    out = tmp_path / "out"
    arguments = [str(a), str(b), "--figures", "success,distributions,summary", "--output", str(out)]
    assert main([*arguments, "--plannerarena", str(database)]) == 0
    printed = capsys.readouterr().out
    assert "#### longer against sweep" in printed
    assert "| 0.1 | rrt | raw | path length (m) | 62.50 | 72.50 | 2 / 2 (2 paired) |" not in printed  # unpaired
    assert "| 0.1 | rrt | raw | path length (m) | 62.50 | 72.50 | 2 / 2 | mann-whitney |" in printed
    single = Image.open(generate_report(a, figures=["success"], output=tmp_path / "alone") / "success.png")
    pair = Image.open(out / "success.png")
    assert pair.size == (2 * single.width + 20, single.height + 40)  # the two figures next to each other
    assert compare_sweeps(a, a, ["success"], tmp_path / "self")[0] == tmp_path / "self"
    page = (out / "index.html").read_text()
    assert page.count("<figure id=") == 2 and "longer against sweep" in page
    with sqlite3.connect(database) as connection:  # both sweeps' experiments in one Planner Arena file
        assert connection.execute("SELECT COUNT(*) FROM experiments").fetchone() == (4,)
