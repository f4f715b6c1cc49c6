"""A clock for compiled code: numba has none, so native planners read the CPU's time-stamp counter (LLVM's
``readcyclecounter``) and convert ticks to seconds with a rate calibrated against ``time.perf_counter``.

The counter ticks at a constant rate on CPUs with an invariant TSC (``constant_tsc`` and ``nonstop_tsc`` in
/proc/cpuinfo, true of the Xeons this project runs on); :func:`calibrate` measures the rate over 20 ms and
:func:`read_overhead_s` what one reading costs (about 20-40 ns measured here), so that times built from it can be
judged. Times measured this way are wall-clock intervals inside one compiled call, on one core.
"""

from __future__ import annotations

import time

from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic


@intrinsic  # type: ignore[misc]
def _read_counter(typingctx):  # type: ignore[no-untyped-def]
    signature = types.int64()

    def codegen(context, builder, sig, args):  # type: ignore[no-untyped-def]
        function = builder.module.declare_intrinsic("llvm.readcyclecounter", fnty=ir.FunctionType(ir.IntType(64), []))
        return builder.call(function, [])

    return signature, codegen


@njit(cache=True)
def ticks() -> int:
    """The time-stamp counter now (ticks)."""
    return _read_counter()  # type: ignore[call-arg, no-any-return]


@njit(cache=True)
def _readings(count: int) -> int:
    started: int = _read_counter()  # type: ignore[call-arg]
    for _ in range(count):
        _read_counter()  # type: ignore[call-arg]
    return _read_counter() - started  # type: ignore[call-arg, no-any-return]


_rate: float | None = None


def calibrate(duration_s: float = 0.02) -> float:
    """Ticks per second, measured against ``time.perf_counter`` over ``duration_s`` (once per process)."""
    global _rate
    if _rate is None:
        ticks()
        first_ticks, first_time = ticks(), time.perf_counter()
        time.sleep(duration_s)
        last_ticks, last_time = ticks(), time.perf_counter()
        _rate = (last_ticks - first_ticks) / (last_time - first_time)
    return _rate


def read_overhead_s(count: int = 100_000) -> float:
    """The cost (s) of one reading of the counter from compiled code, measured."""
    _readings(10)
    return _readings(count) / count / calibrate()
