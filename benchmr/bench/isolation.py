"""``benchmr-bench isolation``: the cost of one forked planning child."""

from __future__ import annotations

import time

import numpy as np

from benchmr.isolation import run_isolated


def bench_isolation(attempts: int) -> None:
    run_isolated(lambda: None, 10.0)
    started = time.perf_counter()
    for _ in range(attempts):
        run_isolated(lambda: np.zeros((500, 3)), 10.0)
    per_attempt = (time.perf_counter() - started) / attempts
    print(f"forked planning child: {per_attempt * 1e3:.2f} ms per attempt (fork, pipe, result of 500 poses, reap),"
          f" {attempts} attempts")
