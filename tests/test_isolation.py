"""A crash, an abort, a hang or an exception in the planning child becomes an outcome, never a dead caller."""

from __future__ import annotations

import ctypes
import os
import time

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
