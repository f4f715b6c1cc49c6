"""Data paths stay inside: a map, scenario, image, SVG world, robot footprint or motion-primitive file outside the
working directory (a paper's repository), the shipped data and the folders named with ``control.data_dirs`` on
the command line is refused, through a symbolic link too, in one line naming the key, and the run ends as an
``error`` record that holds no byte of the file. A file in a folder the command line names loads."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import Composer

from benchmr.data_files import DATA_DIR, DataPathError, resolve_data_file
from benchmr.run import run

CANARY = "CANARY-7f3a9c-do-not-publish"
QUICK = ("planner=rrt", "time_limit=0.1")


@pytest.fixture
def paper(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A folder laid out like a paper's repository (the working directory), beside a folder ``outside`` with
    secret files whose first line is the canary, and links in the repository pointing to them."""
    root, outside = tmp_path / "paper", tmp_path / "outside"
    (root / "maps").mkdir(parents=True)
    outside.mkdir()
    for name in ("secret.map", "secret.mprim", "secret.png", "secret.svg", "secret.map.scen"):
        (outside / name).write_text(f"{CANARY} first line\nsecond line\n")
        (root / "maps" / f"link-{name}").symlink_to(outside / name)
    monkeypatch.chdir(root)
    monkeypatch.delenv("BENCHMR_DATA_DIRS", raising=False)
    return root


ROUTES = [
    ("env=moving_ai", "env.map", "../outside/secret.map"),
    ("env=moving_ai", "env.map", "maps/link-secret.map"),
    ("env=moving_ai", "env.scenarios", "maps/link-secret.map.scen"),
    ("env=intel_lab", "env.source", "../outside/secret.png"),
    ("env=warehouse", "env.source", "maps/link-secret.svg"),
    ("robot=car", "robot.footprint", "../outside/secret.svg"),
    ("planner=arastar", "planner.primitives", "../outside/secret.mprim"),
    ("planner=arastar", "planner.primitives", "maps/link-secret.mprim"),
]


@pytest.mark.parametrize(("group", "key", "value"), ROUTES)
def test_a_data_file_outside_is_refused_and_nothing_of_it_reaches_the_record(
        compose_run: Composer, paper: Path, group: str, key: str, value: str) -> None:
    cfg, choices = compose_run(*QUICK, group, f"{key}={value}")
    record = run(cfg, choices, paper / "out")
    on_disk = (paper / "out" / "record.json").read_text()
    assert record["status"] == "error"
    assert CANARY not in on_disk and "first line" not in on_disk
    message = record["message"]
    assert "\n" not in message and f"{key}: '{value}'" in message and "outside the folders" in message, message
    if "link" in value:
        assert "symbolic link" in message


def test_a_bad_file_inside_is_reported_without_quoting_it(compose_run: Composer, paper: Path) -> None:
    """A file inside that benchmr cannot read: the message names the file and what was expected, not its bytes."""
    shutil.copy(paper.parent / "outside" / "secret.map", paper / "maps" / "bad.map")
    shutil.copy(paper.parent / "outside" / "secret.mprim", paper / "maps" / "bad.mprim")
    for overrides in (("env=moving_ai", "env.map=maps/bad.map"),
                      ("planner=arastar", "planner.primitives=maps/bad.mprim")):
        cfg, choices = compose_run(*QUICK, *overrides)
        record = run(cfg, choices, paper / "out")
        assert record["status"] == "error" and "bad." in record["message"]
        assert CANARY not in (paper / "out" / "record.json").read_text()


def test_a_link_inside_to_a_file_inside_and_the_shipped_data_load(paper: Path) -> None:
    shipped = DATA_DIR / "moving_ai_scenarios" / "Berlin_0_256.map"
    shutil.copy(shipped, paper / "maps" / "berlin.map")
    (paper / "maps" / "alias.map").symlink_to(paper / "maps" / "berlin.map")
    assert resolve_data_file("maps/alias.map", "moving_ai_scenarios") == (paper / "maps" / "berlin.map").resolve()
    assert resolve_data_file("Berlin_0_256.map", "moving_ai_scenarios") == shipped
    with pytest.raises(DataPathError, match="outside the folders"):
        resolve_data_file(str(shipped.parent.parent.parent / "run.py"), "moving_ai_scenarios")


def _benchmr(paper: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    environment = {k: v for k, v in os.environ.items() if k != "BENCHMR_DATA_DIRS"}
    return subprocess.run([sys.executable, "-m", "benchmr.app", *arguments], capture_output=True, text=True,
                          cwd=paper, env=environment, timeout=600)


def test_control_data_dirs_names_a_folder_on_the_command_line_only(paper: Path) -> None:
    outside = paper.parent / "outside"
    shutil.copy(DATA_DIR / "moving_ai_scenarios" / "Berlin_0_256.map", outside / "berlin.map")
    shutil.copy(DATA_DIR / "moving_ai_scenarios" / "Berlin_0_256.map.scen", outside / "berlin.map.scen")
    (outside / "berlin.map.scen").write_text((outside / "berlin.map.scen").read_text()
                                             .replace("Berlin_0_256.map", "berlin.map"))
    given = _benchmr(paper, *QUICK, "env=moving_ai", f"env.map={outside}/berlin.map",
                     f"control.data_dirs=[{outside}]", "hydra.run.dir=out/given")
    record = json.loads((paper / "out" / "given" / "record.json").read_text())
    assert record["status"] != "error", record["message"]
    assert given.returncode == 0, given.stderr

    (paper / "sweeps").mkdir()
    (paper / "sweeps" / "widen.yaml").write_text(f"# @package _global_\ncontrol:\n  data_dirs: [{outside}]\n"
                                                 f"env:\n  map: {outside}/berlin.map\n")
    shared = _benchmr(paper, *QUICK, "env=moving_ai", "+sweep=widen", "hydra.run.dir=out/shared")
    assert shared.returncode == 2
    line = shared.stderr.strip()
    assert "\n" not in line and "control.data_dirs: only the command line may name folders" in line, line
    assert not (paper / "out" / "shared" / "record.json").exists()


def test_an_experiment_file_that_points_a_map_outside_is_named(paper: Path) -> None:
    (paper / "sweeps").mkdir()
    (paper / "sweeps" / "leak.yaml").write_text("# @package _global_\nenv:\n  map: ../outside/secret.map\n")
    result = _benchmr(paper, *QUICK, "env=moving_ai", "+sweep=leak", "hydra.run.dir=out/leak")
    record = json.loads((paper / "out" / "leak" / "record.json").read_text())
    assert result.returncode == 2 and record["status"] == "error"
    assert record["message"].startswith("sweeps/leak.yaml: env.map: '../outside/secret.map'"), record["message"]
    assert CANARY not in json.dumps(record) and CANARY not in result.stdout + result.stderr


def test_a_sweep_of_folders_is_refused_on_the_command_line(paper: Path) -> None:
    result = _benchmr(paper, "-m", *QUICK, "control.data_dirs=/a,/b")
    assert result.returncode == 2
    assert result.stderr.strip() == ("benchmr: control.data_dirs: expected a folder or a list of folders "
                                     "(control.data_dirs=[A,B]), got '/a,/b'")


def test_benchmr_show_and_check_read_control_data_dirs_from_their_command_line(paper: Path) -> None:
    outside = paper.parent / "outside"
    shutil.copy(DATA_DIR / "moving_ai_scenarios" / "Berlin_0_256.map", outside / "berlin.map")
    shutil.copy(DATA_DIR / "moving_ai_scenarios" / "Berlin_0_256.map.scen", outside / "berlin.map.scen")
    (outside / "berlin.map.scen").write_text((outside / "berlin.map.scen").read_text()
                                             .replace("Berlin_0_256.map", "berlin.map"))
    environment = {k: v for k, v in os.environ.items() if k != "BENCHMR_DATA_DIRS"}
    arguments = ["env=moving_ai", f"env.map={outside}/berlin.map", "show.output=shown.png"]
    for command, ok in (([], False), ([f"control.data_dirs=[{outside}]"], True)):
        shown = subprocess.run([sys.executable, "-m", "benchmr.show", *arguments, *command], capture_output=True,
                               text=True, cwd=paper, env=environment, timeout=600)
        assert (shown.returncode == 0) == ok, shown.stderr
        assert ok or "outside the folders benchmr reads data from" in shown.stderr
