"""``benchmr-bench propagation``: propagation steps per second of each forward-propagation model.

For ``steer=kinematic_car`` and ``steer=kinematic_single_track`` on the composed scenario (default random_indoor
with the car), one propagation step being ``propagation_step_size`` = 0.1 s of a random control (RK4 at the
model's integration step, 0.01 s: 10 RK4 steps):

* ``compiled RK4``: steps integrated in a compiled loop, no collision test (the model's own cost);
* ``checked, compiled``: steps of :func:`propagate_while_valid` called from compiled code, each tested for
  collision along the integrated states at the motion check step (what ``fp_sst`` pays per step);
* ``checked, from Python``: the same call made from Python once per step (what OMPL's Python propagator pays for
  ``fp_rrt``, ``fp_est`` and ``fp_kpiece``, before OMPL's own trampoline);
* reference, same run: the kinematic car's RK4 step written in plain Python (math module), one call per step.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np
from numba import njit

from benchmr.bench.common import compose_run, random_poses
from benchmr.components import build
from benchmr.dynamics.equations import bound
from benchmr.dynamics.integrate import rk4_step, step_count
from benchmr.dynamics.steer import PropagationSteer
from benchmr.planners.propagation import COUNT_SLOTS, specialized
from benchmr.run import compose_scenario

MODELS = ("kinematic_car", "kinematic_single_track")
PROPAGATION_STEP = 0.1  # s, Bench-MR's propagation step size


@njit(cache=True)
def _integrate_steps(kind: int, params: np.ndarray, integration_step: float, states: np.ndarray,
                     controls: np.ndarray, propagation_step: float) -> float:
    """One propagation step from each state under its control; returns a checksum (keeps the work)."""
    sub = step_count(propagation_step, integration_step)
    dt = propagation_step / sub
    total = 0.0
    for i in range(states.shape[0]):
        current = states[i].copy()
        for _ in range(sub):
            current = rk4_step(kind, current, controls[i], dt, params)
            bound(kind, current, params)
        total += current[0]
    return total


def _python_car_step(x: float, y: float, yaw: float, v: float, delta: float, wheelbase: float) -> tuple:
    """The kinematic car's propagation step in plain Python (the reference)."""
    dt = PROPAGATION_STEP / 10

    def f(yaw_: float) -> tuple[float, float, float]:
        return v * math.cos(yaw_), v * math.sin(yaw_), v * math.tan(delta) / wheelbase

    for _ in range(10):
        a = f(yaw)
        b = f(yaw + 0.5 * dt * a[2])
        c = f(yaw + 0.5 * dt * b[2])
        d = f(yaw + dt * c[2])
        x += dt / 6 * (a[0] + 2 * b[0] + 2 * c[0] + d[0])
        y += dt / 6 * (a[1] + 2 * b[1] + 2 * c[1] + d[1])
        yaw = (yaw + dt / 6 * (a[2] + 2 * b[2] + 2 * c[2] + d[2]) + math.pi) % (2 * math.pi) - math.pi
    return x, y, yaw


def bench_propagation(overrides: Sequence[str], count: int) -> None:
    count = max(1000, min(count, 200_000))
    for name in MODELS:
        cfg, choices = compose_run([f"steer={name}", *[o for o in overrides if not o.startswith("steer=")]])
        scenario = compose_scenario(cfg, choices)
        steer = build(cfg.steer, "steer", name)
        assert isinstance(steer, PropagationSteer)
        model = steer.model
        kernel = model.kernel()
        collision = scenario.collision_checker.kernel()
        core = specialized(collision.pose_free)
        rng = np.random.default_rng(0)
        poses = random_poses(scenario, count, seed=0)
        free = scenario.collision_checker.are_free(poses)
        states = np.zeros((int(free.sum()), model.state_dim))
        states[:, :3] = poses[free]
        controls = rng.uniform(model.control_low, model.control_high, (len(states), model.control_dim))
        step = scenario.environment.motion_check_step
        radius = scenario.robot.circumscribed_radius
        _integrate_steps(kernel.kind, kernel.params, kernel.integration_step, states[:2], controls[:2],
                         PROPAGATION_STEP)
        started = time.perf_counter()
        _integrate_steps(kernel.kind, kernel.params, kernel.integration_step, states, controls, PROPAGATION_STEP)
        compiled = len(states) / (time.perf_counter() - started)
        counts = np.zeros(COUNT_SLOTS, dtype=np.int64)
        core.checked_steps(kernel.kind, kernel.params, kernel.integration_step, states[:2], controls[:2],
                           PROPAGATION_STEP, collision.args, step, radius, counts)
        started = time.perf_counter()
        tested = core.checked_steps(kernel.kind, kernel.params, kernel.integration_step, states, controls,
                                    PROPAGATION_STEP, collision.args, step, radius, counts)
        checked = len(states) / (time.perf_counter() - started)
        calls = min(len(states), 20_000)
        core.propagate_while_valid(kernel.kind, kernel.params, kernel.integration_step, states[0], controls[0], 1,
                                   PROPAGATION_STEP, collision.args, step, radius, counts)
        started = time.perf_counter()
        for i in range(calls):
            core.propagate_while_valid(kernel.kind, kernel.params, kernel.integration_step, states[i], controls[i], 1,
                                       PROPAGATION_STEP, collision.args, step, radius, counts)
        from_python = calls / (time.perf_counter() - started)
        print(f"{name} ({model.state_dim} states, L = {model.wheelbase:g} m, RK4 step {model.integration_step:g} s), "
              f"{choices['robot']} in {choices['env']}, {len(states)} free start poses, step {PROPAGATION_STEP} s:")
        print(f"  compiled RK4:          {compiled / 1e3:9.1f} k propagation steps/s")
        print(f"  checked, compiled:     {checked / 1e3:9.1f} k steps/s ({tested / len(states):.1f} poses tested "
              f"a step at {step:g} m)")
        print(f"  checked, from Python:  {from_python / 1e3:9.1f} k steps/s")
    wheelbase = 1.1
    poses = random_poses(scenario, 20_000, seed=1)
    started = time.perf_counter()
    for x, y, yaw in poses:
        _python_car_step(x, y, yaw, 1.0, 0.3, wheelbase)
    print(f"reference, same run: the kinematic car's RK4 step in plain Python: "
          f"{len(poses) / (time.perf_counter() - started) / 1e3:.1f} k steps/s")
