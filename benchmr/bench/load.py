"""``benchmr-bench load``: environment load and distance-field time."""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from benchmr.bench.common import compose_run
from benchmr.run import compose_scenario


def bench_load(overrides: Sequence[str]) -> None:
    cfg, choices = compose_run(overrides)
    started = time.perf_counter()
    scenario = compose_scenario(cfg, choices)
    loaded = time.perf_counter()
    scenario.environment.clearance(np.array([[scenario.start.x, scenario.start.y]]))
    distance = time.perf_counter()
    print(f"{choices['env']}: load {loaded - started:.3f} s, distance field {distance - loaded:.3f} s, "
          f"total {distance - started:.3f} s")
