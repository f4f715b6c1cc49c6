"""Run one planning attempt in a forked child process under a hard wall-clock limit.

A segfault, an abort, a hang or an exception in the child becomes an :class:`Isolated` outcome with status
``crashed``, ``timeout`` or ``error``; the caller never goes down with it. The child inherits the parent's memory
(fork), so the scenario built in the parent is not copied or pickled; only the result travels back, pickled
through a pipe, and must therefore be plain data (numpy arrays, dicts, dataclasses of those).
"""

from __future__ import annotations

import contextlib
import faulthandler
import multiprocessing
import os
import pickle
import signal
import tempfile
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from typing import BinaryIO, Generic, Literal, TypeVar

T = TypeVar("T")

IsolatedStatus = Literal["ok", "crashed", "timeout", "error"]


@dataclass
class Isolated(Generic[T]):
    """The outcome of :func:`run_isolated`.

    Attributes:
        status: ``ok`` (``value`` holds the result), ``error`` (the target raised), ``crashed`` (the child died
            from a signal or exited without a result) or ``timeout`` (killed at the hard limit).
        value: the target's return value when ``status == "ok"``.
        message: what went wrong, for the record.
        exitcode: the child's exit code (negative: the signal that ended it), when known.
        wall_time_s: wall-clock time from the fork to the result or the kill (s).
    """

    status: IsolatedStatus
    value: T | None = None
    message: str = ""
    exitcode: int | None = None
    wall_time_s: float = 0.0


def _child(target: Callable[[], object], connection: multiprocessing.connection.Connection,
           crash_log: BinaryIO) -> None:
    # A fatal signal writes the Python stack into crash_log (read by the parent), not onto the terminal.
    faulthandler.enable(file=crash_log, all_threads=False)
    try:
        outcome: tuple[str, object] = ("ok", target())
    except BaseException as exc:  # report every failure, including SystemExit and KeyboardInterrupt
        outcome = ("error", f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=12)}")
    try:
        payload = pickle.dumps(outcome, protocol=pickle.HIGHEST_PROTOCOL)
    except Exception as exc:
        payload = pickle.dumps(("error", f"the result could not be sent back: {type(exc).__name__}: {exc}"))
    connection.send_bytes(payload)
    connection.close()
    # Leave at once: skip interpreter teardown (OMPL's nanobind objects may print leak reports or crash there).
    os._exit(0)


def run_isolated(target: Callable[[], T], hard_limit_s: float) -> Isolated[T]:
    """Call ``target()`` in a forked child and wait at most ``hard_limit_s`` seconds for its result."""
    context = multiprocessing.get_context("fork")
    with tempfile.TemporaryFile() as crash_log:
        receiver, sender = context.Pipe(duplex=False)
        started = time.perf_counter()
        process = context.Process(target=_child, args=(target, sender, crash_log), daemon=True)
        process.start()
        sender.close()
        payload, timed_out = _wait(process, receiver, hard_limit_s)
        elapsed = time.perf_counter() - started
        exitcode = process.exitcode
        if timed_out:
            return Isolated("timeout", message=f"no result within the hard limit of {hard_limit_s:.2f} s; killed",
                            exitcode=exitcode, wall_time_s=elapsed)
        if payload is None:
            crash_log.seek(0)
            stack = crash_log.read().decode(errors="replace").strip()
            message = _describe_exit(exitcode) + (f"\n{stack}" if stack else "")
            return Isolated("crashed", message=message, exitcode=exitcode, wall_time_s=elapsed)
    kind, value = pickle.loads(payload)
    if kind == "error":
        return Isolated("error", message=str(value), exitcode=exitcode, wall_time_s=elapsed)
    return Isolated("ok", value=value, exitcode=exitcode, wall_time_s=elapsed)  # type: ignore[arg-type]


def _wait(process: multiprocessing.process.BaseProcess, receiver: multiprocessing.connection.Connection,
          hard_limit_s: float) -> tuple[bytes | None, bool]:
    """The child's pickled result (``None`` if it died first) and whether the hard limit ran out; reaps it."""
    payload: bytes | None = None
    timed_out = False
    try:
        if receiver.poll(hard_limit_s):
            try:
                payload = receiver.recv_bytes()
            except EOFError:
                payload = None
        else:
            timed_out = True
    finally:
        receiver.close()
        if timed_out or payload is None:
            _kill(process)
        process.join(timeout=5.0)
        if process.is_alive():
            _kill(process)
            process.join()
    return payload, timed_out


def _kill(process: multiprocessing.process.BaseProcess) -> None:
    if process.pid is not None and process.is_alive():
        with contextlib.suppress(ProcessLookupError):
            os.kill(process.pid, signal.SIGKILL)


def _describe_exit(exitcode: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        return f"the planning process died from {name} (exit code {exitcode})"
    return f"the planning process exited with code {exitcode} without a result"
