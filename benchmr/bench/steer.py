"""``benchmr-bench steer``: how fast every steer function of benchmr's own answers, on random pose pairs in a
50 m × 50 m area with κ = σ = 0.2 (radius 5 m for Dubins and Reeds-Shepp), against the ``ompl`` wheel's Dubins and
Reeds-Shepp measured in the same run, beside issue 22's goals.

Each function is timed by CPU time (this process's) and wall-clock time: ``distance`` in a compiled loop (what the
native planners pay), the whole curve sampled every 0.1 m in a compiled loop (one motion check's steering), and
``distance`` called from Python (what OMPL's bridge pays). The wheel's rates are ``distance`` called from Python
(its ``SE2StateSpace`` in the same loop shows the binding's cost of a call) and its curve sampled every 0.1 m by
``interpolate`` at each fraction (on the first 1 % of the pairs). The measurements run in ``ROUNDS`` interleaved
rounds (every function once per round), so that a burst of load on the machine hits every function alike; the
ratios to the wheel are CPU-time ratios of the same round, printed as their range over the rounds, and a goal is
met when the rounds' median ratio reaches it.
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from benchmr.bench.common import compose_run
from benchmr.components import build
from benchmr.steering.base import CompiledSteer
from benchmr.steering.cc_dubins import CCDubinsSteer
from benchmr.steering.cc_reeds_shepp import CCReedsSheppSteer
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.hc_reeds_shepp import HCReedsSheppSteer
from benchmr.steering.linear import LinearSteer
from benchmr.steering.posq import PosqSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

KAPPA = SIGMA = 0.2
AREA = 50.0
#: m: the spacing of a sampled curve
STEP = 0.1
#: interleaved rounds (at least 3)
ROUNDS = 3
#: pairs timed from Python (at most)
PYTHON_PAIRS = 20_000


class Goal(NamedTuple):
    """Issue 22's goal for one steer function: its rate ≥ ``ratio`` × the wheel's ``reference`` rate."""

    steer: str
    reference: str
    ratio: float


GOALS = (Goal("cc_dubins", "dubins", 0.47), Goal("cc_reeds_shepp", "reeds_shepp", 0.14),
         Goal("hc_reeds_shepp", "reeds_shepp", 0.12), Goal("posq", "reeds_shepp", 0.077),
         Goal("reeds_shepp", "reeds_shepp", 4.0), Goal("dubins", "dubins", 1.0))


class Times(NamedTuple):
    """CPU and wall-clock seconds of one loop of ``calls`` calls that made ``poses`` poses."""

    calls: int
    cpu_s: float
    wall_s: float
    poses: int = 0

    @property
    def cpu_rate(self) -> float:
        """Calls per CPU second."""
        return self.calls / self.cpu_s if self.cpu_s > 0 else float("inf")

    @property
    def wall_rate(self) -> float:
        """Calls per wall-clock second."""
        return self.calls / self.wall_s if self.wall_s > 0 else float("inf")


@njit
def _distances(distance: Any, starts: np.ndarray, goals: np.ndarray, params: np.ndarray) -> float:
    total = 0.0
    for i in range(starts.shape[0]):
        total += distance(starts[i], goals[i], params)
    return total


@njit
def _curves(sample: Any, starts: np.ndarray, goals: np.ndarray, step: float, params: np.ndarray) -> int:
    poses = 0
    for i in range(starts.shape[0]):
        poses += sample(starts[i], goals[i], step, 0.0, params).shape[0]
    return poses


def _timed(function: Callable[[], Any], calls: int, poses: bool = False) -> Times:
    cpu, wall = time.process_time(), time.perf_counter()
    value = function()
    return Times(calls, time.process_time() - cpu, time.perf_counter() - wall, int(value) if poses else 0)


def _load() -> str:
    return " ".join(f"{value:.2f}" for value in os.getloadavg())


def _pairs(count: int) -> tuple[np.ndarray, np.ndarray]:
    """``count`` random start and goal poses in the area (numpy ``default_rng(0)``, yaw in [-pi, pi))."""
    generator = np.random.default_rng(0)
    starts = np.column_stack([generator.uniform(0, AREA, (count, 2)), generator.uniform(-np.pi, np.pi, count)])
    goals = np.column_stack([generator.uniform(0, AREA, (count, 2)), generator.uniform(-np.pi, np.pi, count)])
    return starts, goals


def _round(steer: CompiledSteer, starts: np.ndarray, goals: np.ndarray, python_count: int) -> tuple[Times, ...]:
    """One round of one steer function: (distance compiled, curve compiled, distance from Python)."""
    kernel = steer.kernel()
    count = len(starts)
    distance = _timed(lambda: _distances(kernel.distance, starts, goals, kernel.params), count)
    curve = _timed(lambda: _curves(kernel.sample, starts, goals, STEP, kernel.params), count, poses=True)
    python = _timed(lambda: [steer.distance(a, b) for a, b in zip(starts[:python_count], goals[:python_count],
                                                                 strict=True)], python_count)
    return distance, curve, python


def _rates(times: list[Times]) -> str:
    """The median CPU-time and wall-clock rates of a loop's rounds."""
    cpu = statistics.median(t.cpu_rate for t in times)
    wall = statistics.median(t.wall_rate for t in times)
    return f"{cpu:>10.3g}/s {wall:>9.3g}/s"


def bench_steer(count: int) -> None:
    starts, goals = _pairs(count)
    steers: list[CompiledSteer] = [
        CCDubinsSteer(kappa=KAPPA, sigma=SIGMA), CCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA),
        HCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA), PosqSteer(), DubinsSteer(1 / KAPPA), ReedsSheppSteer(1 / KAPPA),
        LinearSteer()]
    python_count = min(count, PYTHON_PAIRS)
    curve_count = max(1, count // 100)
    cfg, _choices = compose_run(["planner=rrt_star"])
    measure = getattr(build(cfg.planner, "planner", "rrt_star").backend, "measure", None)
    print(f"steer calls per second, {count} random pose pairs in {AREA:g} x {AREA:g} m, kappa = sigma = {KAPPA} "
          f"(Dubins/Reeds-Shepp: r = {1 / KAPPA:g} m), curves sampled every {STEP:g} m; from Python: the first "
          f"{python_count}; the wheel's curves: the first {curve_count}; median of {ROUNDS} interleaved rounds")
    print(f"load average (1, 5, 15 min) before: {_load()}")
    for steer in steers:  # compile every kernel before the clocks start
        kernel = steer.kernel()
        _distances(kernel.distance, starts[:2], goals[:2], kernel.params)
        _curves(kernel.sample, starts[:2], goals[:2], STEP, kernel.params)
    ours: dict[str, list[tuple[Times, ...]]] = {steer.name: [] for steer in steers}
    wheel: dict[str, list[tuple[Times, Times | None]]] = {}
    for _ in range(ROUNDS):
        for steer in steers:
            ours[steer.name].append(_round(steer, starts, goals, python_count))
        if measure is not None:
            for name, (distance, curve) in measure().steer_times(starts, goals, 1 / KAPPA, curve_count, STEP).items():
                wheel.setdefault(name, []).append((Times(*distance), None if curve is None else Times(*curve)))
    print(f"load average (1, 5, 15 min) after: {_load()}")
    print(f"  {'steer function':<24}{'distance, compiled: CPU, wall':>31}{'curve, compiled: CPU, wall':>42}"
          f"{'distance from Python: CPU':>28}")
    for name, rounds in ours.items():
        poses = rounds[0][1].poses / count
        print(f"  {name:<24}{_rates([r[0] for r in rounds]):>31}{_rates([r[1] for r in rounds]):>29} "
              f"({poses:>3.0f} poses){statistics.median(r[2].cpu_rate for r in rounds):>26.3g}/s")
    if not wheel:
        print("  ompl: the planner's backend has no measurements")
        return
    for name, theirs in wheel.items():
        sampled = [r[1] for r in theirs if r[1] is not None]
        curve = "" if not sampled else f"{_rates(sampled)} ({sampled[0].poses / sampled[0].calls:>3.0f} poses)"
        print(f"  {'ompl wheel ' + name:<24}{'':>31}{curve:>41}{_rates([r[0] for r in theirs]):>28}")
    _print_goals(ours, wheel)


def _print_goals(ours: dict[str, list[tuple[Times, ...]]], wheel: dict[str, list[tuple[Times, Times | None]]]) -> None:
    """Each goal's CPU-time ratios, round by round, for the distance and the sampled curve."""
    print("goals (issue 22), CPU-time ratio to the wheel's function in the same round: range over the rounds, median")
    for goal in GOALS:
        cells = []
        for what in (0, 1):
            ratios = []
            for mine, theirs in zip(ours[goal.steer], wheel[goal.reference], strict=True):
                reference = theirs[what]
                if reference is not None:
                    ratios.append(mine[what].cpu_rate / reference.cpu_rate)
            median = statistics.median(ratios)
            mark = "pass" if median >= goal.ratio else "short"
            cells.append(f"{'distance' if what == 0 else 'curve'} {min(ratios):.3g}-{max(ratios):.3g}, "
                         f"median {median:.3g} {mark}")
        print(f"  {goal.steer:<16}>= {goal.ratio:<5g} x wheel {goal.reference:<12}  {cells[0]:<40}  {cells[1]}")
