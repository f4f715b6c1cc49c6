"""``benchmr-bench steer``: steer calls per second of every steer function of benchmr's own, on random pose pairs
in a 50 m × 50 m area with κ = σ = 0.2 (radius 5 m for Dubins and Reeds-Shepp), side by side with OMPL's Dubins and
Reeds-Shepp measured in the same run and with the C++ references of the steering-notes.

For benchmr's functions: ``distance`` in a compiled loop (what the native planners pay), the whole curve sampled
every 0.1 m in a compiled loop (one motion check's steering), and ``distance`` called from Python (what OMPL's
bridge pays). OMPL's rates are ``distance`` through the wheel, so they include the binding's cost of a call (its
``SE2StateSpace`` in the same loop shows that cost).
"""

from __future__ import annotations

import time
from typing import Any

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
#: calls per second of the C++ libraries on this kind of machine (steering-notes.md)
REFERENCES = {"cc_dubins": 7.4e5, "hc_reeds_shepp": 4.4e4, "cc_reeds_shepp": 4.7e4, "posq": 2.8e4,
              "ompl reeds_shepp": 2.7e5, "ompl dubins": 2.2e6}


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


def _timed(function: Any, *args: Any) -> tuple[float, Any]:
    started = time.perf_counter()
    value = function(*args)
    return time.perf_counter() - started, value


def bench_steer(count: int) -> None:
    generator = np.random.default_rng(0)
    starts = np.column_stack([generator.uniform(0, AREA, (count, 2)), generator.uniform(-np.pi, np.pi, count)])
    goals = np.column_stack([generator.uniform(0, AREA, (count, 2)), generator.uniform(-np.pi, np.pi, count)])
    steers: list[CompiledSteer] = [
        CCDubinsSteer(kappa=KAPPA, sigma=SIGMA), CCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA),
        HCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA), PosqSteer(), DubinsSteer(1 / KAPPA), ReedsSheppSteer(1 / KAPPA),
        LinearSteer()]
    python_count = min(count, 20_000)
    print(f"steer calls per second, {count} random pose pairs in {AREA:g} x {AREA:g} m, kappa = sigma = {KAPPA} "
          f"(Dubins/Reeds-Shepp: r = {1 / KAPPA:g} m); from Python: the first {python_count}")
    print(f"  {'steer function':<22}{'distance, compiled':>20}{'curve @0.1 m, compiled':>25}"
          f"{'distance from Python':>23}{'C++ reference':>16}")
    for steer in steers:
        kernel = steer.kernel()
        _distances(kernel.distance, starts[:2], goals[:2], kernel.params)
        _curves(kernel.sample, starts[:2], goals[:2], 0.1, kernel.params)
        steer.distance(starts[0], goals[0])
        compiled, _ = _timed(_distances, kernel.distance, starts, goals, kernel.params)
        curves, poses = _timed(_curves, kernel.sample, starts, goals, 0.1, kernel.params)
        python, _ = _timed(lambda s=steer: [s.distance(a, b) for a, b in zip(starts[:python_count],  # type: ignore[misc]
                                                                           goals[:python_count], strict=True)])
        reference = REFERENCES.get(steer.name)
        print(f"  {steer.name:<22}{count / compiled:>18.3g}/s{count / curves:>20.3g}/s "
              f"({poses / count:.0f} poses){python_count / python:>16.3g}/s"
              f"{'' if reference is None else f'{reference:>14.3g}/s':>16}")
    cfg, _choices = compose_run(["planner=rrt_star"])
    backend = build(cfg.planner, "planner", "rrt_star").backend
    measure = getattr(backend, "measure", None)
    if measure is None:
        print("  OMPL: the planner's backend has no measurements")
        return
    rates = measure().steer_rates(starts, goals, 1 / KAPPA)
    for name, value in rates.items():
        reference = REFERENCES.get(f"ompl {name}")
        print(f"  {'ompl ' + name:<22}{'':>20}{'':>25}{value:>21.3g}/s"
              f"{'' if reference is None else f'{reference:>14.3g}/s':>16}")
