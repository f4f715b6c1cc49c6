"""benchmr.check: every shipped component passes its contract, and broken components fail it."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from conftest import Composer

from benchmr.check import Finding, check_environment, check_objective, check_planner, check_steer, main
from benchmr.collision.base import CollisionKernel
from benchmr.components import CONF_DIR, build
from benchmr.environments.grid import GridEnvironment
from benchmr.planners.base import Planner, PlanResult, Problem
from benchmr.robots import point_robot
from benchmr.steering.linear import LinearSteer


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


def failures(findings: list[Finding]) -> list[str]:
    assert findings
    return [f.line() for f in findings if not f.passed]


@pytest.mark.parametrize("name", options("steer"))
def test_every_shipped_steer_function_passes(compose_run: Composer, name: str) -> None:
    cfg, _choices = compose_run(f"steer={name}", "robot=car")
    assert failures(check_steer(build(cfg.steer, "steer", name), pairs=60, rotation_radius=2.3)) == []


ENVIRONMENTS = [(name, "warehouse_robot" if name.startswith("warehouse") else "point") for name in options("env")]
ENVIRONMENTS += [("random_indoor", "car"), ("parking1", "car"), ("berlin_0_256", "car")]


@pytest.mark.parametrize(("name", "robot"), ENVIRONMENTS)
def test_every_shipped_environment_passes(compose_run: Composer, name: str, robot: str) -> None:
    cfg, _choices = compose_run(f"env={name}", f"robot={robot}")
    environment = build(cfg.env, "env", name)
    assert failures(check_environment(environment, build(cfg.robot, "robot", robot), samples=400)) == []


@pytest.mark.parametrize("name", options("planner"))
def test_every_shipped_planner_passes(compose_run: Composer, name: str) -> None:
    cfg, _choices = compose_run(f"planner={name}")
    planner = build(cfg.planner, "planner", name)
    assert failures(check_planner(planner, LinearSteer(), time_limit=0.3)) == []


@pytest.mark.parametrize("name", [n for n in options("smoother") if n != "none"])
def test_every_shipped_smoother_passes(compose_run: Composer, name: str) -> None:
    cfg, _choices = compose_run("planner=rrt_connect", f"smoother={name}")
    planner = build(cfg.planner, "planner", "rrt_connect")
    smoother = build(cfg.smoother, "smoother", name)
    assert failures(check_planner(planner, LinearSteer(), time_limit=0.3, smoother=smoother)) == []


@pytest.mark.parametrize("name", options("objective"))
def test_every_shipped_objective_passes(compose_run: Composer, name: str) -> None:
    cfg, _ = compose_run(f"objective={name}")
    assert failures(check_objective(build(cfg.objective, "objective", name))) == []


class ShortLinear(LinearSteer):
    """Stops its curve 5 cm short of the goal and under-reports its distance."""

    name = "short_linear"

    def curve(self, a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float = 0.0) -> np.ndarray:
        poses = super().curve(a, b, max_step, rotation_radius)
        poses[-1, 0] -= 0.05
        return poses

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        return 0.5 * super().distance(a, b)


def test_a_broken_steer_function_fails() -> None:
    failed = failures(check_steer(ShortLinear(), pairs=20))
    assert any("starts and ends exactly" in line for line in failed)
    assert any("equals the length of its own curve" in line for line in failed)


class Teleporting(Planner):
    """Returns a path that does not start at the start pose, with a negative count."""

    name = "teleporting"

    def solve(self, problem: Problem) -> PlanResult:
        from benchmr.core.path import WaypointPath

        return PlanResult("exact", WaypointPath(np.array([[10.0, 10.0, 0.0], list(problem.scenario.goal)])),
                          planning_time_s=0.0, nodes=-3)


def test_a_misbehaving_planner_fails() -> None:
    failed = failures(check_planner(Teleporting(), LinearSteer(), time_limit=0.2))
    assert any("starts at the start pose" in line for line in failed)
    assert any("counts are None or integers >= 0" in line for line in failed)


def test_a_planner_over_its_time_limit_fails() -> None:
    class Sleeper(Planner):
        name = "sleeper"

        def solve(self, problem: Problem) -> PlanResult:
            time.sleep(3 * problem.time_limit)
            return PlanResult("failed", planning_time_s=3 * problem.time_limit)

    failed = failures(check_planner(Sleeper(), LinearSteer(), time_limit=0.2))
    assert any("respects the time limit" in line for line in failed)


class LyingKernelGrid(GridEnvironment):
    """A grid whose compiled kernel says every pose is free."""

    def collision_checker(self, robot):  # type: ignore[no-untyped-def]
        checker = super().collision_checker(robot)
        honest = checker.kernel

        def lying(margin: float = 0.0) -> CollisionKernel:
            kernel = honest(margin)
            return CollisionKernel(_always_free, kernel.poses_free, kernel.args)

        checker.kernel = lying  # type: ignore[method-assign]
        return checker


def _always_free(x: float, y: float, yaw: float, model: np.ndarray, margin: float) -> bool:
    return True


def test_an_environment_whose_kernel_disagrees_fails() -> None:
    occupied = np.zeros((10, 10), dtype=bool)
    occupied[3:7, 3:7] = True
    grid = LyingKernelGrid(occupied, start=[1.5, 1.5, 0.0], goal=[8.5, 8.5, 0.0])
    failed = failures(check_environment(grid, point_robot(), samples=200))
    assert any("compiled kernel agrees" in line for line in failed)


def test_the_command_prints_one_line_per_check_and_a_total(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["steer=linear", "objective=path_length"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-1].endswith("passed, 0 failed") and all(line.startswith("PASS") for line in out[:-1])
    assert main(["steer=no_such_steer"]) == 2
    assert "no_such_steer" in capsys.readouterr().err


def test_paths_are_absolute() -> None:
    assert Path(CONF_DIR).is_absolute()
