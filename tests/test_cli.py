"""Every console script behaves like its siblings: ``--help`` and ``--version``, configuration errors as one line
with exit code 2 (a sweep's every value checked before its first run), an ETA only once it can be estimated, no
empty ``app.log``, and a paper folder's own package importable without ``PYTHONPATH=.``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from benchmr.app import progress_text

#: console script -> its entry point (as pyproject.toml's [project.scripts] names them)
SCRIPTS = {
    "benchmr": "benchmr.app:main",
    "benchmr-metrics": "benchmr.metrics.cli:main",
    "benchmr-show": "benchmr.show:main",
    "benchmr-report": "benchmr.report:main",
    "benchmr-bench": "benchmr.bench:main",
    "benchmr-check": "benchmr.check:main",
    "benchmr-choose": "benchmr.choose:main",
}


def console_script(folder: Path, name: str) -> Path:
    """A file like the one pip writes into ``bin/``: run as ``python FILE``, its ``sys.path[0]`` is ``folder``,
    not the working directory (what ``python -c`` would give)."""
    module, function = SCRIPTS[name].split(":")
    folder.mkdir(parents=True, exist_ok=True)
    script = folder / f"{name.replace('-', '_')}_script.py"  # not benchmr.py: it would shadow the package
    script.write_text(f"import sys\nfrom {module} import {function}\nsys.argv[0] = {name!r}\n"
                      f"sys.exit({function}())\n")
    return script


def run_script(tmp_path: Path, name: str, *arguments: str, cwd: Path | None = None,
               timeout: float = 300) -> subprocess.CompletedProcess[str]:
    script = console_script(tmp_path / "bin", name)
    environment = dict(os.environ)
    # PYTHONPATH as the tests run (the worktree, for benchmr itself), never the working directory
    environment["PYTHONPATH"] = os.pathsep.join(p for p in environment.get("PYTHONPATH", "").split(os.pathsep)
                                               if p and Path(p).resolve() != (cwd or tmp_path).resolve())
    return subprocess.run([sys.executable, str(script), *arguments], capture_output=True, text=True,
                          cwd=cwd or tmp_path, timeout=timeout, check=False, env=environment)


@pytest.mark.parametrize("name", list(SCRIPTS))
def test_every_script_answers_version(tmp_path: Path, name: str) -> None:
    result = run_script(tmp_path, name, "--version")
    assert result.returncode == 0, result.stderr
    line = result.stdout.strip()
    assert line.startswith(name) and "benchmr 0." in line, line  # not "Hydra 1.3.8"
    assert "hydra-core" in line


@pytest.mark.parametrize("name", list(SCRIPTS))
def test_every_script_answers_help_with_its_own_usage(tmp_path: Path, name: str) -> None:
    result = run_script(tmp_path, name, "--help")
    assert result.returncode == 0, result.stderr  # benchmr-check crashed: LexerNoViableAltException: --help
    assert "Traceback" not in result.stderr and "Exception" not in result.stderr
    if name == "benchmr":
        assert result.stdout.startswith("benchmr: one motion-planning benchmark run")  # Hydra's help, with groups
        assert "planner:" in result.stdout
    else:
        assert name in result.stdout.split("\n", 1)[0], result.stdout[:200]  # benchmr-show printed benchmr's help
        assert "one motion-planning benchmark run" not in result.stdout


@pytest.mark.parametrize(("overrides", "expected"), [
    (["planner=rtt"], "Could not find 'planner/rtt' (available: "),
    (["planner.params.rnge=5"], "planner.params.rnge"),
    (["planner=["], "override 'planner=[': no viable alternative"),
])
def test_a_composition_error_is_one_line_and_exit_2(tmp_path: Path, overrides: list[str], expected: str) -> None:
    result = run_script(tmp_path, "benchmr", *overrides, "time_limit=0.1")
    assert result.returncode == 2, (result.returncode, result.stderr)  # Hydra's own exit code is 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("benchmr: ") and expected in lines[0], result.stderr
    assert not list(tmp_path.rglob("record.json"))


def test_benchmr_show_composition_error_is_exit_2(tmp_path: Path) -> None:
    result = run_script(tmp_path, "benchmr-show", "env=nowhere")
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().startswith("benchmr-show: ") and len(result.stderr.strip().splitlines()) == 1


def test_a_typo_in_a_later_sweep_value_ends_the_sweep_before_its_first_run(tmp_path: Path) -> None:
    result = run_script(tmp_path, "benchmr", "-m", "planner=rrt,rtt", "steer=dubins", "env=random_outdoor",
                        "robot=point", "time_limit=0.2", "hydra.sweep.dir=sweep")
    assert result.returncode == 2, (result.returncode, result.stderr)
    assert "benchmr: In 'config': Could not find 'planner/rtt'" in result.stderr
    assert "left no record" not in result.stderr
    assert not list((tmp_path / "sweep").rglob("record.json"))  # the rrt job did not run first


def test_a_bad_key_in_a_later_value_of_a_second_axis_is_found(tmp_path: Path) -> None:
    result = run_script(tmp_path, "benchmr", "-m", "planner=rrt", "steer=dubins,reeds_shepp",
                        "steer.params.turning_radius=1,x", "time_limit=0.2", "hydra.sweep.dir=sweep")
    assert result.returncode == 2, (result.returncode, result.stderr)
    assert not list((tmp_path / "sweep").rglob("record.json"))


def test_the_eta_waits_for_a_finished_run() -> None:
    assert "ETA" not in progress_text(b"", 10, 0.0)
    assert "ETA" not in progress_text(b"ss", 10, 0.0)  # skipped runs say nothing about the time a run takes
    assert "ETA" in progress_text(b"s.", 10, 0.0)


def test_a_run_leaves_no_empty_app_log(tmp_path: Path) -> None:
    result = run_script(tmp_path, "benchmr", "env=random_outdoor", "robot=point", "planner=rrt", "steer=dubins",
                        "time_limit=0.2", "hydra.run.dir=run")
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "run" / "record.json").is_file()
    assert not (tmp_path / "run" / "app.log").exists()


PLANNER_MODULE = '''
from benchmr.planners.native_rrt import NativeRRT


class MyPlanner(NativeRRT):
    """benchmr's RRT under the paper's own name."""
'''


def paper_folder(root: Path) -> Path:
    """The README's layout: ``conf/planner/my_rrt.yaml`` naming ``mypackage.planners.MyPlanner``."""
    (root / "mypackage").mkdir(parents=True)
    (root / "mypackage" / "__init__.py").write_text("")
    (root / "mypackage" / "planners.py").write_text(PLANNER_MODULE)
    (root / "conf" / "planner").mkdir(parents=True)
    (root / "conf" / "planner" / "my_rrt.yaml").write_text(
        "_target_: mypackage.planners.MyPlanner\nrange: 0.0\ngoal_bias: 0.05\nsampler: uniform\nmax_nodes: 500000\n")
    return root


@pytest.mark.parametrize("arguments", [
    ["hydra.run.dir=out"],
    ["-m", "seed=0,1", "hydra.sweep.dir=out", "hydra.launcher.n_jobs=2"],
], ids=["run", "sweep"])
def test_a_paper_folders_own_package_is_importable(tmp_path: Path, arguments: list[str]) -> None:
    folder = paper_folder(tmp_path / "my-paper")
    flags = [a for a in arguments if a.startswith("-")]
    result = run_script(tmp_path, "benchmr", *flags, "planner=my_rrt", "steer=dubins", "env=random_outdoor",
                        "robot=point", "time_limit=5", *(a for a in arguments if a not in flags), cwd=folder)
    records = list((folder / "out").rglob("record.json"))
    assert records, result.stdout + result.stderr
    for record in map(json.loads, (r.read_text() for r in records)):
        assert record["status"] in ("solved", "approximate", "failed"), record["message"]  # not "No module named"
    assert len(records) == (2 if "-m" in arguments else 1)


def test_benchmr_check_finds_a_paper_folders_package(tmp_path: Path) -> None:
    folder = paper_folder(tmp_path / "my-paper")
    result = run_script(tmp_path, "benchmr-check", "planner=my_rrt", "steer=dubins", cwd=folder)
    assert "No module named" not in result.stdout + result.stderr
    assert result.returncode == 0, result.stdout + result.stderr
