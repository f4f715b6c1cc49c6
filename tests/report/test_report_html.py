"""index.html: the page's parts, and the page in a real headless browser (Debian's chromium)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from benchmr.report import generate_report
from benchmr.report.html import markdown_to_html, sweep_command

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="Chromium is not installed (Debian: apt-get install chromium); the browser test needs it"
)


def test_markdown_tables_lists_and_headings_become_html() -> None:
    text = "| a | n |\n| :--- | ---: |\n| `x` | 3 |\n\n#### Ranks\n\n- one\n- two\n\nA note."
    page = markdown_to_html(text)
    assert "<th>a</th><th>n</th>" in page
    assert '<tr><td><code>x</code></td><td class="number">3</td></tr>' in page
    assert "<h5>Ranks</h5>" in page and "<li>one</li>\n<li>two</li>" in page
    assert '<p class="note">A note.</p>' in page
    assert "&lt;b&gt;" in markdown_to_html("<b>")  # text is escaped


def test_sweep_command_and_experiment_file(tmp_path: Path) -> None:
    sweeps = tmp_path / "sweeps"
    sweeps.mkdir()
    (sweeps / "mine.yaml").write_text("experiment:\n  name: mine\n")
    (tmp_path / "multirun.yaml").write_text(
        "hydra:\n  overrides:\n    task: [+sweep=mine, planner=rrt]\n"
        f"  runtime:\n    config_sources:\n    - path: {sweeps}\n      provider: benchmr-sweeps\n"
    )
    assert sweep_command(tmp_path) == ("benchmr -m +sweep=mine planner=rrt", sweeps / "mine.yaml")
    assert sweep_command(tmp_path / "nothing") == (None, None)


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from report.report_records import write_sweep

    sweep = write_sweep(tmp_path_factory.mktemp("html") / "sweep")
    return generate_report(sweep)


def test_the_page_embeds_every_figure_drawn_and_the_summary(report: Path) -> None:
    page = (report / "index.html").read_text()
    drawn = re.findall(r"- \*\*(\w+)\*\*: \[", (report / "index.md").read_text())
    assert drawn and re.findall(r'<figure id="(\w+)"><img alt="\w+" src="data:image/png;base64,', page) == drawn
    assert "<h2>Summary</h2>" in page and "success % [95 % CI]" in page
    assert "Machine and versions" in page and "testhost" in page
    assert "No multirun.yaml" in page  # the synthetic sweep has none: said, not faked


def _browser_check(page: Path) -> str:
    assert CHROMIUM is not None
    result = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=10000", "--dump-dom",
         page.as_uri()],
        capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    match = re.search(r'<html[^>]*data-check="([^"]*)"', result.stdout)
    assert match is not None, f"the page's check did not run: {result.stdout[:300]!r}"
    return match.group(1)


@needs_chromium
def test_the_page_loads_in_chromium_with_every_figure_visible(report: Path) -> None:
    figures = len(re.findall(r"<figure id=", (report / "index.html").read_text()))
    assert _browser_check(report / "index.html") == f"ok {figures} figures"


@needs_chromium
def test_the_browser_check_catches_a_broken_figure_and_a_script_error(report: Path, tmp_path: Path) -> None:
    page = (report / "index.html").read_text()
    broken = re.sub(r'src="data:image/png;base64,[^"]{20}', 'src="data:image/png;base64,AAAA', page, count=1)
    broken = broken.replace("</body>", "<script>undefinedFunction();</script></body>")
    (tmp_path / "index.html").write_text(broken)
    check = _browser_check(tmp_path / "index.html")
    assert check.startswith("failed not visible: ") and "undefinedFunction" in check
