"""A run's identity and staleness: the chosen option's name is part of a run, and a record is only kept while
its config, benchmr's code, its data files and its plug-in modules stay what they were; a replaced record is moved
to ``superseded/``, never lost, and the report reads only the current ones."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import pytest
from sweep_runs import benchmr, environment, records_below, user_planner

from benchmr import inputs
from benchmr.records import legacy_run_id, run_id

FAST = ["env=random_outdoor", "env.width=20", "env.height=20", "env.obstacle_ratio=0.05", "robot=point",
        "steer=linear", "time_limit=0.1", "report.figures=[summary]", "hydra.launcher.n_jobs=2"]


def current(sweep: Path) -> dict[str, dict]:
    """The records the report reads (those outside ``superseded/``)."""
    return {name: record for name, record in records_below(sweep).items() if not name.startswith("superseded")}


def superseded(sweep: Path) -> dict[str, dict]:
    return {name: record for name, record in records_below(sweep).items() if name.startswith("superseded")}


def report_planners(sweep: Path) -> list[str]:
    with (sweep / "report" / "runs.csv").open() as file:
        return sorted(row["planner"] for row in csv.DictReader(file) if row["variant"] == "raw")


def test_two_options_of_the_same_config_are_two_runs_and_both_are_reported(tmp_path: Path) -> None:
    user_planner(tmp_path, "myrrt", "defaults:\n  - rrt\n")
    result = benchmr("-m", *FAST, "planner=rrt,myrrt", "control.seeds=[0,1]", "hydra.sweep.dir=sweep", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    records = current(tmp_path / "sweep")
    assert len(records) == 4
    ids = {(r["components"]["planner"]["name"], r["seed"]): r["run_id"] for r in records.values()}
    assert ids[("rrt", 0)] != ids[("myrrt", 0)] and ids[("rrt", 1)] != ids[("myrrt", 1)]
    assert records[next(iter(records))]["config"]["planner"] == records[sorted(records)[-1]]["config"]["planner"]
    assert report_planners(tmp_path / "sweep") == ["myrrt", "myrrt", "rrt", "rrt"]
    assert "second record" not in result.stderr


def _make_legacy(sweep: Path) -> None:
    """Turn a sweep into one that benchmr wrote before option names and inputs counted: records with the old id
    and no ``provenance.inputs``, markers without ``inputs`` and of another fingerprint (other config files)."""
    for path in sweep.rglob("record.json"):
        record = json.loads(path.read_text())
        record["run_id"] = legacy_run_id(record["config"])
        del record["provenance"]["inputs"]
        path.write_text(json.dumps(record))
    for marker in sweep.rglob(".benchmr-job.json"):
        data = json.loads(marker.read_text())
        del data["inputs"]
        data["fingerprint"] = "0123456789abcdef"
        marker.write_text(json.dumps(data))


def test_an_old_sweep_resumes_without_rerunning_and_reports_both_options(tmp_path: Path) -> None:
    user_planner(tmp_path, "myrrt", "defaults:\n  - rrt\n")
    arguments = ["-m", *FAST, "planner=rrt,myrrt", "control.seeds=[0,1]", "hydra.sweep.dir=sweep"]
    first = benchmr(*arguments, cwd=tmp_path)
    assert first.returncode == 0, first.stderr[-3000:]
    sweep = tmp_path / "sweep"
    _make_legacy(sweep)
    (sweep / "report" / "index.md").unlink()  # the report is drawn again from the old records
    before = {name: (sweep / name).read_bytes() for name in current(sweep)}
    again = benchmr(*arguments, cwd=tmp_path)
    assert again.returncode == 0, again.stderr[-3000:]
    assert again.stdout.count("record.json") == 0, again.stdout  # no run ran again
    assert {name: (sweep / name).read_bytes() for name in before} == before
    assert not superseded(sweep)
    assert report_planners(sweep) == ["myrrt", "myrrt", "rrt", "rrt"]
    third = benchmr(*arguments, cwd=tmp_path)  # the markers written on resume match
    assert "2 jobs, 2 already done, 0 to run" in third.stdout


MAP = ["type octile", "height 12", "width 12", "map"] + ["." * 12] * 12


def test_a_changed_map_reruns_its_runs_says_why_and_keeps_the_old_records(tmp_path: Path) -> None:
    (tmp_path / "room.map").write_text("\n".join(MAP) + "\n")
    arguments = ["-m", "env=moving_ai", "env.map=./room.map", "env.start=[1.5,1.5,0]", "env.goal=[10.5,10.5,0]",
                 "robot=point", "steer=linear", "planner=rrt", "time_limit=0.5", "control.seeds=[0,1]",
                 "report.figures=[summary]", "hydra.sweep.dir=sweep"]
    first = benchmr(*arguments, cwd=tmp_path)
    assert first.returncode == 0, first.stderr[-3000:]
    sweep = tmp_path / "sweep"
    old = current(sweep)
    assert len(old) == 2
    assert all("room.map" in r["provenance"]["inputs"]["files"] for r in old.values())
    unchanged = benchmr(*arguments, cwd=tmp_path)
    assert "1 jobs, 1 already done, 0 to run" in unchanged.stdout

    blocked = MAP[:4] + ["." * 12] * 5 + ["@" * 10 + ".."] + ["." * 12] * 6  # a wall across the straight line
    (tmp_path / "room.map").write_text("\n".join(blocked) + "\n")
    second = benchmr(*arguments, cwd=tmp_path)
    assert second.returncode == 0, second.stderr[-3000:]
    assert "1 jobs, 0 already done, 1 to run (1 whose inputs changed since they finished (room.map)" in second.stdout
    new = current(sweep)
    assert sorted(new) == sorted(old)
    assert all(new[name]["provenance"]["start_time"] != old[name]["provenance"]["start_time"] for name in old)
    kept = superseded(sweep)
    assert len(kept) == 2
    assert sorted(r["provenance"]["start_time"] for r in kept.values()) == \
        sorted(r["provenance"]["start_time"] for r in old.values())
    assert "2 records that this rerun replaced are kept in sweep/superseded/" in second.stdout
    reasons = next(sweep.glob("superseded/*/reasons.txt")).read_text()
    assert reasons.count("changed: room.map") == 2
    with (sweep / "report" / "runs.csv").open() as file:
        assert len([row for row in csv.DictReader(file) if row["variant"] == "raw"]) == 2


def test_a_changed_plugin_module_or_benchmr_code_reruns_its_runs(tmp_path: Path) -> None:
    module = "from fakes import ArcPlanner\n\n\nclass Mine(ArcPlanner):\n    pass\n"
    (tmp_path / "mine.py").write_text(module)
    user_planner(tmp_path, "mine", "_target_: mine.Mine\n")
    env = environment()
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env["PYTHONPATH"]])
    arguments = ["-m", *FAST, "planner=mine", "control.seeds=[0,1]", "hydra.sweep.dir=sweep"]
    first = benchmr(*arguments, cwd=tmp_path, env=env)
    assert first.returncode == 0, first.stderr[-3000:]
    sweep = tmp_path / "sweep"
    assert all("mine.py" in r["provenance"]["inputs"]["files"] for r in current(sweep).values())

    (tmp_path / "mine.py").write_text(module + "# a fix\n")
    second = benchmr(*arguments, cwd=tmp_path, env=env)
    assert second.returncode == 0, second.stderr[-3000:]
    assert "(1 whose inputs changed since they finished (mine.py)" in second.stdout
    assert len(superseded(sweep)) == 2

    # records and marker written by another version of benchmr's code (a metric formula changed)
    written = [sweep / name for name in current(sweep)] + list(sweep.rglob(".benchmr-job.json"))
    assert len(written) == 3
    for path in written:
        path.write_text(path.read_text().replace(inputs.code_digest(), "0000000000000000"))
    third = benchmr(*arguments, cwd=tmp_path, env=env)
    assert third.returncode == 0, third.stderr[-3000:]
    assert "(1 whose inputs changed since they finished (benchmr's code)" in third.stdout
    assert len(superseded(sweep)) == 4
    assert "changed: benchmr's code" in "".join(p.read_text() for p in sweep.glob("superseded/*/reasons.txt"))


def test_a_version_bump_reruns_and_keeps_the_earlier_version_aside(tmp_path: Path) -> None:
    (tmp_path / "sweeps").mkdir()
    experiment = ("# @package _global_\nexperiment:\n  name: mine\n  version: 1\ncontrol:\n  seeds: [0, 1]\n"
                  "hydra:\n  sweeper:\n    params:\n      planner: rrt\n")
    (tmp_path / "sweeps" / "mine.yaml").write_text(experiment)
    arguments = ["-m", "+sweep=mine", *FAST, "hydra.sweep.dir=sweep"]
    first = benchmr(*arguments, cwd=tmp_path)
    assert first.returncode == 0, first.stderr[-3000:]
    (tmp_path / "sweeps" / "mine.yaml").write_text(experiment.replace("version: 1", "version: 2"))
    second = benchmr(*arguments, cwd=tmp_path)
    assert second.returncode == 0, second.stderr[-3000:]
    assert "sweeps/mine.yaml" in second.stdout.splitlines()[0]
    assert {r["config"]["experiment"]["version"] for r in current(tmp_path / "sweep").values()} == {2}
    assert {r["config"]["experiment"]["version"] for r in superseded(tmp_path / "sweep").values()} == {1}
    assert len(superseded(tmp_path / "sweep")) == 2


def test_run_inputs_name_the_data_files_and_plugin_modules_a_config_reads(tmp_path: Path,
                                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "plugin_for_inputs.py").write_text("class P:\n    pass\n")
    (tmp_path / "my.map").write_text("type octile\n")
    (tmp_path / "my.map.scen").write_text("version 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    config = {"env": {"_target_": "benchmr.environments.moving_ai.MovingAiGrid", "map": "./my.map"},
              "robot": {"footprint": "car.svg", "name": "car"},
              "planner": {"_target_": "plugin_for_inputs.P", "primitives": "unicycle_0.25.mprim", "name": "rrt"}}
    found = inputs.run_inputs(config)
    assert found["benchmr"] == inputs.code_digest()
    assert sorted(found["files"]) == ["benchmr:data/polygon_mazes/car.svg",
                                      "benchmr:data/sbpl_mprim/unicycle_0.25.mprim", "my.map", "my.map.scen",
                                      "plugin_for_inputs.py"]
    assert inputs.labelled_path("my.map") == tmp_path / "my.map"
    # a change of content is seen (its size and modification time change), an unchanged file is not hashed again
    (tmp_path / "my.map").write_text("type octile\nheight 1\n")
    again = inputs.run_inputs(config)
    assert inputs.changed_inputs(found, again) == ["my.map"]
    assert inputs.changed_inputs(found, {**found, "benchmr": "x"}) == ["benchmr's code"]
    (tmp_path / "my.map").unlink()
    assert inputs.current_digests({"my.map": "?"}) == {"my.map": inputs.MISSING}


def test_the_option_names_are_part_of_the_run_id() -> None:
    config = {"seed": 1, "planner": {"_target_": "benchmr.planners.ompl.RRT", "range": 0}}
    assert run_id(config, {"planner": "rrt"}) != run_id(config, {"planner": "myrrt"})
    assert run_id(config, {"planner": "rrt"}) == run_id(dict(config), {"planner": "rrt"})
    assert legacy_run_id(config) == run_id(config) != run_id(config, {"planner": "rrt"})
