"""Packaging for reuse: the wheel carries conf/ and sweeps/ and the Hydra plugins, benchmr installed from it runs a
sweep from an empty folder, and a user's own ``conf/`` and ``sweeps/`` folders are found beside the shipped ones."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tarfile
import textwrap
import zipfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import ConfigCompositionException

from benchmr.components import CONF_DIR, SWEEPS_DIR, shipped_folder, user_folder

REPOSITORY = Path(__file__).resolve().parents[1]
SOURCES = ["pyproject.toml", "setup.py", "MANIFEST.in", "README.md", "benchmr", "hydra_plugins", "conf", "sweeps"]


def shipped(folder: str) -> list[str]:
    root = REPOSITORY / folder
    return sorted(str(p.relative_to(root)) for p in root.rglob("*.yaml"))


@pytest.fixture(scope="module")
def source_tree(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the files a build reads (a build writes build/ and *.egg-info into its source folder)."""
    tree = tmp_path_factory.mktemp("source")
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info", "_conf", "_sweeps")
    for name in SOURCES:
        source = REPOSITORY / name
        if source.is_dir():
            shutil.copytree(source, tree / name, ignore=ignore)
        else:
            shutil.copy2(source, tree / name)
    return tree


@pytest.fixture(scope="module")
def wheel(source_tree: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    dist = tmp_path_factory.mktemp("dist")
    result = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                             "-w", str(dist), str(source_tree)], capture_output=True, text=True, timeout=300,
                            check=False)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    (built,) = dist.glob("benchmr-*.whl")
    return built


def test_the_wheel_carries_configs_sweeps_data_and_plugins(wheel: Path) -> None:
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {f"benchmr/_conf/{name}" for name in shipped("conf")} <= names
    assert {f"benchmr/_sweeps/{name}" for name in shipped("sweeps")} <= names
    assert "benchmr/_conf/config.yaml" in names and "benchmr/_sweeps/quickstart.yaml" in names
    assert {"hydra_plugins/benchmr_plugins/__init__.py", "hydra_plugins/benchmr_plugins/sweeper.py",
            "hydra_plugins/benchmr_plugins/sweeps_source.py"} <= names
    assert "hydra_plugins/__init__.py" not in names, "hydra_plugins is a namespace package shared with other plugins"
    assert "benchmr/data/polygon_mazes/car.svg" in names
    assert not [n for n in names if n.startswith(("conf/", "sweeps/", "tests/"))]


def test_the_source_distribution_carries_configs_and_the_build_hook(source_tree: Path, tmp_path: Path) -> None:
    build = ("import sys; from setuptools import build_meta; "
             "print(build_meta.build_sdist(sys.argv[1]))")
    result = subprocess.run([sys.executable, "-c", build, str(tmp_path)], capture_output=True, text=True,
                            cwd=source_tree, timeout=120, check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    with tarfile.open(tmp_path / result.stdout.strip().splitlines()[-1]) as archive:
        names = {name.partition("/")[2] for name in archive.getnames()}
    assert {"setup.py", "MANIFEST.in", "conf/config.yaml", "sweeps/quickstart.yaml"} <= names
    assert {f"conf/{name}" for name in shipped("conf")} <= names


def test_benchmr_installed_from_the_wheel_runs_a_sweep_from_an_empty_folder(wheel: Path, tmp_path: Path) -> None:
    target = tmp_path / "site"
    install = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-index", "-q", "--target",
                              str(target), str(wheel)], capture_output=True, text=True, timeout=300, check=False)
    assert install.returncode == 0, install.stderr[-3000:]
    paper = tmp_path / "paper"  # a paper's repository: its own planner option and experiment file, nothing else
    (paper / "conf" / "planner").mkdir(parents=True)
    (paper / "conf" / "planner" / "rrt_short.yaml").write_text(
        "defaults:\n  - rrt\n  - _self_\nparams:\n  range: 2.0\n")
    (paper / "sweeps").mkdir()
    (paper / "sweeps" / "tiny.yaml").write_text(textwrap.dedent("""\
        # @package _global_
        experiment: {name: tiny, version: 1}
        defaults:
          - override /robot: point
          - override /env: random_outdoor
        env: {width: 20, height: 20, obstacle_ratio: 0.05}
        time_limit: 0.2
        control: {seeds: [0]}
        report: {figures: [summary]}
        hydra:
          sweeper:
            params:
              planner: rrt,rrt_short
        """))
    environment = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    environment["PYTHONPATH"] = str(target)  # ahead of the editable install of the development environment

    where = subprocess.run(
        [sys.executable, "-c", "import benchmr, hydra_plugins.benchmr_plugins as p; from benchmr.components import "
         "CONF_DIR, SWEEPS_DIR; print(benchmr.__file__, p.__file__, CONF_DIR, SWEEPS_DIR, sep='\\n')"],
        capture_output=True, text=True, cwd=paper, env=environment, timeout=120, check=False)
    assert where.returncode == 0, where.stderr
    assert where.stdout.split() == [str(target / "benchmr" / "__init__.py"),
                                    str(target / "hydra_plugins" / "benchmr_plugins" / "__init__.py"),
                                    str(target / "benchmr" / "_conf"), str(target / "benchmr" / "_sweeps")]

    result = subprocess.run([sys.executable, "-m", "benchmr.app", "-m", "+sweep=tiny", "hydra.launcher.n_jobs=1"],
                            capture_output=True, text=True, cwd=paper, env=environment, timeout=300, check=False)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert "Traceback" not in result.stderr
    records = [json.loads(p.read_text()) for p in sorted((paper / "outputs" / "sweeps" / "tiny").rglob("record.json"))]
    assert sorted(r["components"]["planner"]["name"] for r in records) == ["rrt", "rrt_short"]
    assert all(r["status"] in ("solved", "approximate", "failed") for r in records), [r["message"] for r in records]
    short = next(r for r in records if r["components"]["planner"]["name"] == "rrt_short")
    assert short["config"]["planner"]["params"]["range"] == 2.0
    assert short["config"]["experiment"] == {"name": "tiny", "version": 1}
    assert (paper / "outputs" / "sweeps" / "tiny" / "v1" / "report" / "index.md").is_file()  # versioned
    assert sorted(p.name for p in paper.iterdir()) == ["conf", "outputs", "sweeps"]


def test_benchmr_choose_installed_from_the_wheel_recommends_for_a_users_ros_map(wheel: Path, tmp_path: Path) -> None:
    """issue 25's done-when: from an empty folder with a wheel install, a ROS map.yaml + PGM and a YAML footprint
    made here give recommendation.json, the page and the held-out confirmation, within the budget."""
    target = tmp_path / "site"
    install = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-index", "-q", "--target",
                              str(target), str(wheel)], capture_output=True, text=True, timeout=300, check=False)
    assert install.returncode == 0, install.stderr[-3000:]
    user = tmp_path / "robot"  # the user's folder: their map and footprint, nothing else
    user.mkdir()
    pixels = np.full((40, 60), 254, dtype=np.uint8)  # a 6 m x 4 m room at 0.1 m, a wall from the top
    pixels[0, :] = pixels[-1, :] = pixels[:, 0] = pixels[:, -1] = 0
    pixels[0:28, 30] = 0
    (user / "map.pgm").write_bytes(b"P5\n60 40\n255\n" + pixels.tobytes())
    (user / "map.yaml").write_text("image: map.pgm\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    (user / "footprint.yaml").write_text("footprint: [[0.15, 0.1], [-0.15, 0.1], [-0.15, -0.1], [0.15, -0.1]]\n")
    environment = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    environment["PYTHONPATH"] = str(target)
    budget_s = 120.0
    done = subprocess.run([sys.executable, "-m", "benchmr.choose", "map=./map.yaml", "robot.footprint=./footprint.yaml",
                           "robot.turning_radius=0.3", "budget_minutes=2", "pairs=3", "held_out=2", "seeds=1",
                           "planners=[rrt,rrt_star]", "smoothers=[none]", "cores=2"],
                          cwd=user, env=environment, capture_output=True, text=True, timeout=1200, check=False)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    output = user / "outputs" / "choose" / "map"
    result = json.loads((output / "recommendation.json").read_text())
    assert result["elapsed_s"] <= budget_s  # the command's own clock: it stops its sweeps at the budget
    assert "confirmation" in result and "Held-out confirmation" in (output / "index.html").read_text()
    assert {s["split"] for s in result["scenarios"]} == {"choose", "held_out"}


# ---- where configs are found (the development install) --------------------------------------------------------------


def test_one_definition_of_the_shipped_folders() -> None:
    assert shipped_folder("conf") == CONF_DIR == REPOSITORY / "conf"  # a checkout reads its own folders
    assert shipped_folder("sweeps") == SWEEPS_DIR == REPOSITORY / "sweeps"
    with pytest.raises(ValueError, match="ships"):
        shipped_folder("outputs")


@pytest.fixture
def in_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    monkeypatch.chdir(tmp_path)
    GlobalHydra.instance().clear()
    yield tmp_path
    GlobalHydra.instance().clear()


def compose_here(*overrides: str) -> object:
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides), return_hydra_config=True)


def test_a_users_conf_folder_adds_options_and_wins_over_shipped_names(in_folder: Path) -> None:
    (in_folder / "conf" / "planner").mkdir(parents=True)
    (in_folder / "conf" / "planner" / "my_planner.yaml").write_text("_target_: fakes.RaisingPlanner\n")
    (in_folder / "conf" / "planner" / "rrt.yaml").write_text("_target_: fakes.HangingPlanner\n")
    (in_folder / "conf" / "config.yaml").write_text("defaults:\n  - planner: my_planner\ntime_limit: 99\n")
    assert user_folder("conf") == in_folder.resolve() / "conf"

    cfg = compose_here("planner=my_planner")
    assert cfg.planner == {"_target_": "fakes.RaisingPlanner"}  # type: ignore[attr-defined]
    assert cfg.time_limit == 1.0, "a config.yaml at the top of ./conf does not replace benchmr's"  # type: ignore
    assert compose_here("planner=rrt").planner._target_ == "fakes.HangingPlanner"  # type: ignore[attr-defined]
    assert compose_here("planner=kpiece").planner.ompl_name == "KPIECE1"  # type: ignore[attr-defined]
    with pytest.raises(ConfigCompositionException, match=r"(?s)my_planner.*rrt_star"):
        compose_here("planner=nope")  # the list of options has both


def test_no_user_folders_in_the_repository_itself(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPOSITORY)
    assert user_folder("conf") is None and user_folder("sweeps") is None
