"""Solve an OMPL planner with Python's lock (the GIL) released, so that PRM and PRM* work with Python callbacks.

The wheel's ``solve`` keeps the GIL for the whole call. PRM and PRM* check for a solution in a second C++
thread that calls the objective while it holds the roadmap's mutex; a Python objective there waits for the GIL,
which the main thread holds while it waits for that mutex: a deadlock (ompl-wheel-notes §4). Calling the C++
``ompl::base::Planner::solve(double)`` through :mod:`ctypes` releases the GIL for the call; every Python callback
(validity test, motion check, objective, sampler) then takes the GIL for its own duration only, as nanobind's
trampolines do, and the two threads interleave. The planner's C++ address is read from its nanobind instance and
verified (the planner's name read through the C++ pointer must equal ``getName()``) before anything is called.

A Python exception in a callback of the second thread still aborts the process (``std::terminate``): the run's
isolation turns that into a ``crashed`` record, never a hang. Call only inside the run's child process.
"""

from __future__ import annotations

import ctypes
from functools import cache
from pathlib import Path
from typing import Any

#: offsets in a nanobind instance: ``PyObject_HEAD`` (16 bytes), then ``int32 offset`` and the state bits
_OFFSET_AT = 16
_BITS_AT = 20
_DIRECT_BIT = 1 << 2


@cache
def _library() -> Any:
    import ompl

    library = ctypes.CDLL(str(Path(ompl.__file__).with_name("libompl.so")))
    get_name = library._ZNK4ompl4base7Planner7getNameEv  # const std::string& Planner::getName() const
    get_name.restype = ctypes.c_void_p
    get_name.argtypes = [ctypes.c_void_p]
    solve = library._ZN4ompl4base7Planner5solveEd  # PlannerStatus Planner::solve(double), a 4-byte enum
    solve.restype = ctypes.c_int
    solve.argtypes = [ctypes.c_void_p, ctypes.c_double]
    return library


def cpp_address(instance: Any) -> int:
    """The address of the C++ object behind a nanobind ``instance`` (inline or by pointer)."""
    base = id(instance)
    offset = ctypes.c_int32.from_address(base + _OFFSET_AT).value
    bits = ctypes.c_uint32.from_address(base + _BITS_AT).value
    if bits & _DIRECT_BIT:
        return base + offset
    pointer = ctypes.c_void_p.from_address(base + offset).value
    if not pointer:
        raise RuntimeError("release: the nanobind instance holds no C++ object")
    return int(pointer)


def _planner_address(planner: Any) -> int:
    address = cpp_address(planner)
    # a const std::string& of the pre-C++11 ABI the wheel is built with: one pointer to NUL-terminated data
    text = _library()._ZNK4ompl4base7Planner7getNameEv(address)
    data = ctypes.c_void_p.from_address(text).value if text else None
    name = planner.getName()
    if not data or ctypes.string_at(data, len(name) + 1) != name.encode() + b"\0":
        raise RuntimeError(f"release: cannot locate the C++ planner {name!r} behind its Python object "
                           "(an unexpected nanobind layout); refusing to call it")
    return address


def solve_without_gil(planner: Any, time_limit: float) -> int:
    """``planner.solve(time_limit)`` (s) in C++ with the GIL released; OMPL's status code (6: exact solution).

    OMPL's own timed termination condition stops it (checked in its own thread for limits of 1 s and more).
    """
    address = _planner_address(planner)
    return int(_library()._ZN4ompl4base7Planner5solveEd(address, float(time_limit)))


#: OMPL's ``PlannerStatus::StatusType`` names by code
STATUS_NAMES = ("Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
                "Approximate solution", "Exact solution", "Crash", "Abort", "Infeasible")
