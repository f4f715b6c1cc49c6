"""``benchmr-bench isolation``: the cost of one isolated call, a fork per call beside a reused runner.

Both are measured in this process after importing benchmr's run path (as a sweep worker has), so that the fork
copies a realistic page table; the CPU time counts the children's (their teardown included).
"""

from __future__ import annotations

import resource
import time
from collections.abc import Callable

import numpy as np

import benchmr.run  # noqa: F401 - the imports of a sweep worker, so that a fork copies what it would copy
from benchmr.isolation import Runner, run_isolated


def _poses(_: object = None) -> np.ndarray:
    return np.zeros((500, 3))


def _cpu_seconds() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _measure(call: Callable[[], object], attempts: int) -> tuple[float, float]:
    """(wall ms, CPU ms) per attempt."""
    call()
    cpu, started = _cpu_seconds(), time.perf_counter()
    for _ in range(attempts):
        call()
    return (time.perf_counter() - started) / attempts * 1e3, (_cpu_seconds() - cpu) / attempts * 1e3


def bench_isolation(attempts: int) -> None:
    fork_wall, fork_cpu = _measure(lambda: run_isolated(_poses, 10.0), attempts)
    with Runner() as runner:
        reuse_wall, reuse_cpu = _measure(lambda: runner.call(_poses, None, 10.0), attempts)
    print(f"isolated call returning 500 poses, {attempts} attempts:")
    print(f"  a fork per call (run_isolated):    {fork_wall:6.2f} ms wall, {fork_cpu:6.2f} ms CPU per call")
    print(f"  one reused child (Runner.call):    {reuse_wall:6.2f} ms wall, {reuse_cpu:6.2f} ms CPU per call")
