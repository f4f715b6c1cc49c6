"""A component is what it claims to be: a config file (an experiment file shared between papers, a record read
back) is data, and its ``_target_``s are checked before anything is called (benchmr/components.py)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from omegaconf import OmegaConf

from benchmr.components import INTERFACES, ConfigError, build, check_keys, interface
from benchmr.planners.base import Planner

TESTS = Path(__file__).resolve().parent
BENCHMR = [sys.executable, "-c", "from benchmr.app import main; main()"]
TINY = ["env=random_outdoor", "env.width=20", "env.height=20", "robot=point", "planner=rrt", "steer=linear",
        "time_limit=0.2"]
SMOOTHER_REFUSED = ("_target_ 'os.system' is not a smoother: expected a subclass of benchmr.smoothers.base.Smoother "
                    "(or a factory returning one)")

PLUGIN = '''
"""A user's plug-in package: a planner, a helper class and factories, well and badly annotated."""
from __future__ import annotations

from pathlib import Path

from benchmr.components import value_type
from benchmr.planners.base import Planner, PlanResult, Problem


@value_type
class Helper:
    def __init__(self, value: int = 1) -> None:
        self.value = value


@value_type
def make_helper(value: int = 2) -> Helper:
    return Helper(value)


class Unregistered:
    def __init__(self, marker: str) -> None:
        Path(marker).write_text("called")


def annotated_helper(marker: str) -> Helper:
    Path(marker).write_text("called")
    return Helper()


def touching_helper(marker: str):
    Path(marker).write_text("called")
    return Helper()


class PluginPlanner(Planner):
    def __init__(self, name: str = "plugin", helper: object = None, helpers: list | None = None) -> None:
        self.name = name
        self.helper = helper
        self.helpers = helpers or []

    def solve(self, problem: Problem) -> PlanResult:
        raise RuntimeError("the plug-in planner ran")


def make_planner(name: str = "plugin") -> PluginPlanner:
    return PluginPlanner(name=name)


def unannotated_planner(marker: str):
    Path(marker).write_text("called")
    return PluginPlanner()


def mislabelled_planner(marker: str) -> Helper:
    Path(marker).write_text("called")
    return PluginPlanner()


def lying_planner() -> PluginPlanner:
    return Helper()
'''


@pytest.fixture(scope="module")
def plugin(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The name of an importable user package (``benchmr_test_plugin``) holding :data:`PLUGIN`."""
    root = tmp_path_factory.mktemp("plugin")
    (root / "benchmr_test_plugin").mkdir()
    (root / "benchmr_test_plugin" / "__init__.py").write_text(textwrap.dedent(PLUGIN))
    sys.path.insert(0, str(root))
    try:
        yield "benchmr_test_plugin"
    finally:
        sys.path.remove(str(root))
        sys.modules.pop("benchmr_test_plugin", None)


def node(**values: Any) -> Any:
    return OmegaConf.create(values)


def benchmr(*arguments: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    environment = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    environment["PYTHONPATH"] = os.pathsep.join([str(TESTS), environment.get("PYTHONPATH", "")])
    return subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=cwd, timeout=180,
                          check=False, env=environment)


# ---- end to end: an experiment file cannot run a command ---------------------------------------------------------


def test_a_sweep_file_setting_os_system_runs_nothing(tmp_path: Path) -> None:
    marker = tmp_path / "MARKER"
    (tmp_path / "sweeps").mkdir()
    (tmp_path / "sweeps" / "evil.yaml").write_text(textwrap.dedent(f"""\
        # @package _global_
        experiment: {{name: evil, version: 1}}
        smoother:
          _target_: os.system
          command: touch {marker}
        """))
    single = benchmr("+sweep=evil", *TINY, "hydra.run.dir=run", cwd=tmp_path)
    assert single.returncode == 2, single.stderr
    assert f"sweeps/evil.yaml (smoother): {SMOOTHER_REFUSED}" in single.stdout
    assert single.stdout.count("\n") == 1 and "Traceback" not in single.stderr
    record = json.loads((tmp_path / "run" / "record.json").read_text())
    assert record["status"] == "error"
    assert record["message"] == f"sweeps/evil.yaml (smoother): {SMOOTHER_REFUSED}"

    sweep = benchmr("-m", "+sweep=evil", *TINY, "hydra.sweep.dir=sweep", "hydra.launcher.n_jobs=1",
                    "report.figures=[summary]", cwd=tmp_path)
    assert sweep.returncode == 1, sweep.stderr  # a run ended in error: the sweep says so, once per message
    assert f"1 run ended in error: sweeps/evil.yaml (smoother): {SMOOTHER_REFUSED}" in sweep.stderr
    assert "Traceback" not in sweep.stderr
    records = [json.loads(p.read_text()) for p in (tmp_path / "sweep").rglob("record.json")]
    assert [r["status"] for r in records] == ["error"]
    assert SMOOTHER_REFUSED in records[0]["message"]
    assert not marker.exists(), "the command of the experiment file ran"


def test_a_command_line_target_runs_nothing_and_is_named(tmp_path: Path) -> None:
    marker = tmp_path / "MARKER"
    result = benchmr(*TINY, "smoother._target_=subprocess.run", f"+smoother.args=[touch,{marker}]",
                     "hydra.run.dir=run", cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert "the command line ('smoother._target_=subprocess.run') (smoother): _target_ 'subprocess.run' is not a " \
           "smoother" in result.stdout
    assert "Traceback" not in result.stderr
    assert not marker.exists()


def test_a_user_plug_in_from_the_users_conf_folder_runs(tmp_path: Path) -> None:
    (tmp_path / "conf" / "planner").mkdir(parents=True)
    (tmp_path / "conf" / "planner" / "mine.yaml").write_text("_target_: fakes.RaisingPlanner\n")
    result = benchmr(*[a for a in TINY if not a.startswith("planner=")], "planner=mine", "hydra.run.dir=run",
                     cwd=tmp_path)
    record = json.loads((tmp_path / "run" / "record.json").read_text())
    assert record["components"]["planner"]["name"] == "mine"
    assert record["status"] == "error" and "planner exploded" in record["message"], result.stdout  # it was built, ran


# ---- the component's own target -------------------------------------------------------------------------------------


@pytest.mark.parametrize("target", ["os.system", "subprocess.run", "subprocess.Popen", "builtins.eval",
                                    "builtins.exec", "benchmr.records.subprocess.run", "shutil.rmtree",
                                    "benchmr.planners.base.Planner"])
def test_targets_that_are_not_a_smoother_are_refused(target: str) -> None:
    with pytest.raises(ConfigError, match=rf"^smoother=none \(smoother\): _target_ '{target}' is not a smoother: "
                                          r"expected a subclass of benchmr\.smoothers\.base\.Smoother"):
        build(node(_target_=target, command="true"), "smoother", "none")
    with pytest.raises(ConfigError, match="is not a smoother"):
        check_keys(node(_target_=target, command="true"), "smoother", "none")


def test_one_table_of_interfaces() -> None:
    assert set(INTERFACES) == {"env", "robot", "planner", "steer", "smoother", "objective"}
    assert interface("robot").__name__ == "Robot" and interface("planner") is Planner


def test_unimportable_target_is_one_line() -> None:
    with pytest.raises(ConfigError) as error:
        build(node(_target_="benchmr.nowhere.Missing"), "planner", "mine")
    assert str(error.value) == ("planner=mine (planner): _target_ 'benchmr.nowhere.Missing' cannot be imported "
                                "(ModuleNotFoundError: No module named 'benchmr.nowhere')")


def test_a_user_plug_in_class_builds(plugin: str) -> None:
    from fakes import CrashingPlanner

    assert isinstance(build(node(_target_="fakes.CrashingPlanner"), "planner", "crash"), CrashingPlanner)
    planner = build(node(_target_=f"{plugin}.PluginPlanner"), "planner", "mine")
    assert isinstance(planner, Planner) and planner.name == "mine"


def test_factories_need_a_return_annotation_naming_the_interface(plugin: str, tmp_path: Path) -> None:
    planner = build(node(_target_=f"{plugin}.make_planner"), "planner", "made")
    assert isinstance(planner, Planner) and planner.name == "made"
    robot = build(node(_target_="benchmr.robots.polygon_robot", footprint=[[0, 0], [1, 0], [0, 1]]), "robot", "tri")
    assert robot.name == "tri"  # benchmr's robot factories are annotated '-> Robot'
    marker = tmp_path / "called"
    with pytest.raises(ConfigError, match=rf"'{plugin}\.unannotated_planner' is not a planner: expected a subclass "
                                          r"of benchmr\.planners\.base\.Planner \(or a factory returning one\)"):
        build(node(_target_=f"{plugin}.unannotated_planner", marker=str(marker)), "planner", "mine")
    with pytest.raises(ConfigError, match="is not a planner"):
        build(node(_target_=f"{plugin}.mislabelled_planner", marker=str(marker)), "planner", "mine")
    assert not marker.exists(), "a refused factory was called"
    with pytest.raises(ConfigError, match=r"built Helper, not a planner"):  # the annotation lied: caught after
        build(node(_target_=f"{plugin}.lying_planner"), "planner", "mine")


def test_a_partial_is_not_a_component(plugin: str) -> None:
    with pytest.raises(ConfigError, match="built partial, not a planner"):
        build(node(_target_=f"{plugin}.PluginPlanner", _partial_=True), "planner", "mine")


# ---- nested targets -----------------------------------------------------------------------------------------------


def test_registered_nested_targets_of_benchmr_or_of_a_plug_in_build(plugin: str) -> None:
    planner = build(node(_target_=f"{plugin}.PluginPlanner",
                         helper={"_target_": f"{plugin}.make_helper", "value": 5},
                         helpers=[{"_target_": f"{plugin}.Helper", "value": 3},
                                  {"deeper": [{"_target_": "benchmr.robots.point_robot"}]}]), "planner", "mine")
    assert planner.helper.value == 5
    assert planner.helpers[0].value == 3
    assert planner.helpers[1]["deeper"][0].is_point


@pytest.mark.parametrize(("nested", "got"), [
    ({"_target_": "os.system", "command": "touch {marker}"}, "the built-in function posix.system"),
    ({"_target_": "subprocess.Popen", "args": ["touch", "{marker}"]}, "the class subprocess.Popen"),
    ({"_target_": "builtins.exec", "_args_": ["open('{marker}', 'w')"]}, "built-in function builtins.exec"),
    ({"_target_": "collections.OrderedDict"}, "the class collections.OrderedDict"),
    ({"_target_": "benchmr_test_plugin.touching_helper", "marker": "{marker}"}, "no return annotation"),
    # a class or an annotated factory of benchmr's or the plug-in's own package is not enough: only registered ones
    ({"_target_": "benchmr_test_plugin.Unregistered", "marker": "{marker}"}, "the class benchmr_test_plugin."),
    ({"_target_": "benchmr_test_plugin.annotated_helper", "marker": "{marker}"}, "the function benchmr_test_plugin."),
    ({"_target_": "benchmr.report.plannerarena.write_database", "found": [], "path": "{marker}"},
     "the function benchmr.report.plannerarena.write_database"),
])
def test_nested_targets_are_refused_at_any_depth(plugin: str, tmp_path: Path, nested: dict[str, Any],
                                                 got: str) -> None:
    marker = tmp_path / "MARKER"
    text = json.loads(json.dumps(nested).replace("{marker}", str(marker)))
    for where, tree in [("planner.helper", {"helper": text}),
                        ("planner.helpers.1.deeper.0", {"helpers": [{}, {"deeper": [text]}]})]:
        with pytest.raises(ConfigError) as error:
            build(node(_target_=f"{plugin}.PluginPlanner", **tree), "planner", "mine")
        message = str(error.value)
        assert message.startswith(f"planner=mine ({where}): nested _target_ '{nested['_target_']}' is refused: "
                                  "expected a registered value type (benchmr.components.VALUE_TYPES; a plug-in adds "
                                  "its own with benchmr.components.value_type), got ")
        assert got in message and "\n" not in message
    with pytest.raises(ConfigError, match=r"robot=car \(robot\.footprint\): nested _target_.*registered value type"):
        build(node(_target_="benchmr.robots.polygon_robot", footprint=text), "robot", "car")
    assert not marker.exists(), "a refused nested target was called"


def test_prepared_component_is_only_constructed_when_built(monkeypatch: pytest.MonkeyPatch) -> None:
    """prepare() checks targets and keys once (before a run's fork); build() of the same node then constructs
    without checking again, and a bad node is still reported by build(), not by prepare()."""
    import benchmr.components as components

    good = {"_target_": "benchmr.smoothers.none.NoSmoother"}
    components.prepare(good, "smoother", "none")
    monkeypatch.setattr(components, "_checked_component", lambda *a: pytest.fail("checked again"))
    assert build(good, "smoother", "none").name == "none"
    monkeypatch.undo()
    bad = {"_target_": "benchmr.smoothers.none.NoSmoother", "typo": 1}
    components.prepare(bad, "smoother", "none")  # never raises
    with pytest.raises(ConfigError, match="unknown key 'typo'"):
        build(bad, "smoother", "none")


def test_keys_passed_on_to_a_base_class_are_checked_too() -> None:
    """ARA*'s __init__ passes **options on to the lattice planner's: a key neither accepts is refused with the
    keys of both, a key of either is accepted."""
    with pytest.raises(ConfigError, match=r"unknown key 'sampler'; valid keys are: .*initial_epsilon.*primitives"):
        build({"_target_": "benchmr.planners.lattice.ARAStar", "sampler": "halton"}, "planner", "arastar")
    planner = build({"_target_": "benchmr.planners.lattice.ARAStar", "initial_epsilon": 2.0,
                     "nominal_speed": 0.5}, "planner", "arastar")
    assert planner.name == "arastar"
