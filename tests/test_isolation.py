"""A crash, an abort, a hang or an exception in the planning child becomes an outcome, never a dead caller."""

from __future__ import annotations

import ctypes
import os
import time
from pathlib import Path

import numpy as np

from benchmr.isolation import run_isolated


def test_value_comes_back() -> None:
    outcome = run_isolated(lambda: {"path": np.arange(6.0).reshape(2, 3)}, hard_limit_s=10)
    assert outcome.status == "ok"
    assert outcome.value is not None
    np.testing.assert_array_equal(outcome.value["path"], np.arange(6.0).reshape(2, 3))


def test_segfault_is_crashed() -> None:
    outcome = run_isolated(lambda: ctypes.string_at(0), hard_limit_s=10)
    assert outcome.status == "crashed"
    assert outcome.exitcode == -11
    assert "SIGSEGV" in outcome.message


def test_abort_is_crashed() -> None:
    outcome = run_isolated(os.abort, hard_limit_s=10)
    assert outcome.status == "crashed"
    assert "SIGABRT" in outcome.message


def test_hang_is_timeout_and_killed_on_time() -> None:
    started = time.perf_counter()
    outcome = run_isolated(lambda: time.sleep(60), hard_limit_s=0.5)
    assert outcome.status == "timeout"
    assert time.perf_counter() - started < 10


def test_exception_is_error_with_message() -> None:
    def boom() -> None:
        raise ValueError("no such corridor")

    outcome = run_isolated(boom, hard_limit_s=10)
    assert outcome.status == "error"
    assert "ValueError: no such corridor" in outcome.message


def test_unpicklable_result_is_error() -> None:
    outcome = run_isolated(lambda: (lambda: None), hard_limit_s=10)
    assert outcome.status == "error"
    assert "could not be sent back" in outcome.message


def test_memory_limit_ends_as_crashed() -> None:
    def hog() -> None:
        hoard = []
        while True:
            hoard.append(np.ones(2**24))

    outcome = run_isolated(hog, hard_limit_s=60, memory_limit=3 * 2**30)
    assert outcome.status == "crashed"
    assert "memory limit of 3.00 GiB" in outcome.message


def test_post_processing_has_its_own_limit() -> None:
    from benchmr.isolation import mark_planned

    def plan_then_work(work_s: float) -> str:
        mark_planned(0.01)
        time.sleep(work_s)
        return "done"

    outcome = run_isolated(lambda: plan_then_work(1.0), hard_limit_s=0.5, post_limit_s=10)
    assert outcome.status == "ok" and outcome.value == "done" and outcome.planned_s is not None
    outcome = run_isolated(lambda: plan_then_work(60), hard_limit_s=10, post_limit_s=0.3)
    assert outcome.status == "timeout" and outcome.stage == "post" and outcome.value == 0.01


def test_processes_the_child_started_end_with_it() -> None:
    import subprocess

    def spawn() -> int:
        return subprocess.Popen(["sleep", "600"]).pid

    outcome = run_isolated(spawn, hard_limit_s=10)
    assert outcome.status == "ok" and isinstance(outcome.value, int)
    for _ in range(50):
        status = f"/proc/{outcome.value}/status"
        if not os.path.exists(status) or "State:\tZ" in Path(status).read_text():
            break
        time.sleep(0.05)
    else:
        os.kill(outcome.value, 9)
        raise AssertionError("a process started in the child outlived it")
