"""The reusable runner: one child for many calls, each under the limits of a fork; replaced whenever a call
crashed, hung, failed, left a process or a thread behind, grew too much, or asks for another memory limit."""

from __future__ import annotations

import ctypes
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from benchmr.isolation import Runner, mark_planned


def pid(_: object) -> int:
    return os.getpid()


def square(value: float) -> float:
    return value * value


def segfault(_: object) -> None:
    ctypes.string_at(0)


def sleep(seconds: float) -> float:
    time.sleep(seconds)
    return seconds


def explode(_: object) -> None:
    raise RuntimeError("planner exploded")


def spawn(pid_file: str) -> int:
    helper = subprocess.Popen(["sleep", "600"])
    Path(pid_file).write_text(str(helper.pid))
    return helper.pid


def daemonise(pid_file: str) -> str:
    """Leave a grandchild behind whose parent has exited (a daemon's double fork)."""
    if os.fork() == 0:
        helper = subprocess.Popen(["sleep", "600"])
        Path(pid_file).write_text(str(helper.pid))
        os._exit(0)
    time.sleep(0.3)
    return "forked"


def start_thread(_: object) -> str:
    threading.Thread(target=time.sleep, args=(600,), daemon=True).start()
    return "started"


def allocate(megabytes: int) -> int:
    global _kept
    _kept = np.ones(megabytes * 2**20 // 8)  # kept alive: the child's resident memory grows
    return megabytes


def planned_then_slow(seconds: float) -> None:
    mark_planned(0.01)
    time.sleep(seconds)


_kept: np.ndarray | None = None


def gone(helper: int) -> bool:
    for _ in range(60):  # SIGKILLed; gone once reaped
        status = Path(f"/proc/{helper}/status")
        if not status.exists() or "State:\tZ" in status.read_text():
            return True
        time.sleep(0.05)
    os.kill(helper, 9)
    return False


def test_calls_share_one_child_and_return_their_values() -> None:
    with Runner() as runner:
        first = runner.call(pid, None, 10)
        assert first.status == "ok" and first.value != os.getpid()
        assert [runner.call(square, float(v), 10).value for v in range(50)] == [float(v * v) for v in range(50)]
        assert runner.call(pid, None, 10).value == first.value and runner.started == 1


@pytest.mark.parametrize(("function", "argument", "status", "words"), [
    (segfault, None, "crashed", "SIGSEGV"),
    (sleep, 60.0, "timeout", "hard limit of 0.50 s"),
    (explode, None, "error", "planner exploded"),
])
def test_a_failed_call_ends_as_its_outcome_and_the_next_call_gets_a_new_child(function, argument, status,  # type: ignore[no-untyped-def]
                                                                               words) -> None:
    with Runner() as runner:
        before = runner.call(pid, None, 10).value
        outcome = runner.call(function, argument, 0.5)
        assert outcome.status == status and words in outcome.message
        after = runner.call(pid, None, 10)
        assert after.status == "ok" and after.value != before and runner.started == 2
        assert not Path(f"/proc/{before}").exists() or "State:\tZ" in Path(f"/proc/{before}/status").read_text()


def test_the_post_processing_limit_applies_after_mark_planned() -> None:
    with Runner() as runner:
        outcome = runner.call(planned_then_slow, 60.0, 10, post_limit_s=0.3)
        assert outcome.status == "timeout" and outcome.stage == "post" and outcome.value == 0.01


@pytest.mark.parametrize("leave", [spawn, daemonise])
def test_a_call_that_leaves_a_process_running_gets_it_killed_and_a_new_child(tmp_path: Path, leave) -> None:  # type: ignore[no-untyped-def]
    pid_file = tmp_path / "helper.pid"
    with Runner() as runner:
        before = runner.call(pid, None, 10).value
        assert runner.call(leave, str(pid_file), 10).status == "ok"  # the call itself went well
        assert gone(int(pid_file.read_text())), "the helper survived its run"
        assert runner.call(pid, None, 10).value != before


def test_a_call_that_leaves_a_thread_running_gets_a_new_child() -> None:
    with Runner() as runner:
        before = runner.call(pid, None, 10).value
        assert runner.call(start_thread, None, 10).value == "started"
        assert runner.call(pid, None, 10).value != before


def test_the_child_is_replaced_when_it_grew_or_after_max_calls() -> None:
    with Runner(growth_limit=64 * 2**20) as runner:
        before = runner.call(pid, None, 10).value
        assert runner.call(allocate, 16, 10).value == 16
        assert runner.call(pid, None, 10).value == before  # 16 MiB more: kept
        assert runner.call(allocate, 128, 10).value == 128
        assert runner.call(pid, None, 10).value != before  # 128 MiB more: replaced
    with Runner(max_calls=3) as runner:
        pids = [runner.call(pid, None, 10).value for _ in range(7)]
        assert len(set(pids)) == 3 and pids[0] == pids[2] != pids[3]


def test_the_memory_limit_applies_and_another_limit_gets_a_new_child() -> None:
    with Runner() as runner:
        limited = runner.call(pid, None, 10, memory_limit=3 * 2**30).value
        hog = runner.call(allocate, 4096, 60, memory_limit=3 * 2**30)
        assert hog.status == "crashed" and "memory limit" in hog.message and "3.00 GiB" in hog.message
        assert runner.call(pid, None, 10, memory_limit=3 * 2**30).value != limited
        again = runner.call(pid, None, 10, memory_limit=3 * 2**30).value
        assert runner.call(pid, None, 10, memory_limit=None).value != again


def test_a_child_killed_between_calls_is_replaced() -> None:
    with Runner() as runner:
        before = runner.call(pid, None, 10).value
        os.kill(before, 9)
        time.sleep(0.1)
        after = runner.call(pid, None, 10)
        assert after.status == "ok" and after.value != before


def test_close_ends_the_child() -> None:
    runner = Runner()
    child = runner.call(pid, None, 10).value
    runner.close()
    assert not runner.alive and gone(child)
