"""Run one attempt in a forked child process under a hard wall-clock limit and a memory limit.

A segfault, an abort, a hang, an exception or a memory hog in the child becomes an :class:`Isolated` outcome
with status ``crashed``, ``timeout`` or ``error``; the caller never goes down with it. The child inherits the
parent's memory (fork), so what the parent built is not copied or pickled; only the result travels back, pickled
through a pipe, and must therefore be plain data (numpy arrays, dicts, dataclasses of those).

The child leads its own process group: whatever it starts (a planner's helper process) is killed with it, at the
limit and after every attempt. Two limits apply: ``hard_limit_s`` from the fork until the target calls
:func:`mark_planned` (the part the planner is responsible for), then ``post_limit_s`` for the rest (smoothing,
evaluation), so that slow post-processing never turns into a planner ``timeout``.
"""

from __future__ import annotations

import contextlib
import ctypes
import faulthandler
import functools
import gc
import os
import pickle
import resource
import select
import signal
import struct
import tempfile
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from typing import BinaryIO, Generic, Literal, TypeVar, cast

T = TypeVar("T")

IsolatedStatus = Literal["ok", "crashed", "timeout", "error"]

_HEADER = struct.Struct("!cQ")  # message kind (b"p" planned, b"r" result) and payload length
_PR_SET_PDEATHSIG = 1
_channel: int | None = None  # the child's write end of the pipe (None in the parent)


@functools.cache
def _libc() -> ctypes.CDLL:
    """The C library (for ``prctl``), loaded once in the parent: not again in every child."""
    return ctypes.CDLL(None, use_errno=True)


class ExpectedError(Exception):
    """An error whose message is the whole story (a configuration problem): recorded without a traceback."""


@dataclass
class Isolated(Generic[T]):
    """The outcome of :func:`run_isolated`.

    Attributes:
        status: ``ok`` (``value`` holds the result), ``error`` (the target raised), ``crashed`` (the child died
            from a signal, exited without a result or hit the memory limit) or ``timeout`` (killed at a limit).
        value: the target's return value when ``status == "ok"``.
        message: what went wrong, for the record.
        exitcode: the child's exit code (negative: the signal that ended it), when known.
        wall_time_s: wall-clock time from the fork to the result or the kill (s).
        planned_s: time from the fork to :func:`mark_planned` (s), ``None`` if the target never called it.
        stage: ``"plan"`` or ``"post"``: which limit applied when the attempt ended.
    """

    status: IsolatedStatus
    value: T | None = None
    message: str = ""
    exitcode: int | None = None
    wall_time_s: float = 0.0
    planned_s: float | None = None
    stage: str = "plan"


def mark_planned(detail: object = None) -> None:
    """Tell the parent (from the child) that planning ended: the post-processing limit applies from now on."""
    if _channel is not None:
        _send(_channel, b"p", pickle.dumps(detail))


def _send(descriptor: int, kind: bytes, payload: bytes) -> None:
    data = memoryview(_HEADER.pack(kind, len(payload)) + payload)
    while data:
        written = os.write(descriptor, data)
        data = data[written:]


def _child(target: Callable[[], object], descriptor: int, crash_log: BinaryIO, memory_limit: int | None) -> None:
    global _channel
    _channel = descriptor
    # The parent's objects stay out of the child's garbage collections: a collection writes to every object it
    # visits, which would copy the parent's whole heap into the child page by page (copy-on-write).
    gc.freeze()
    try:
        os.setpgid(0, 0)
        with contextlib.suppress(OSError, AttributeError):  # die with the parent, however it ends (Linux)
            _libc().prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        for number in (signal.SIGINT, signal.SIGTERM, signal.SIGCONT):
            signal.signal(number, signal.SIG_DFL)
        # A cluster job's requeue signal (submitit: USR2, or USR1) reaches every process of the job; the job's
        # own process requeues it (and kills this run, which runs again after the requeue). Handlers inherited
        # from it would make this child write the job's checkpoint as well.
        for number in (signal.SIGUSR1, signal.SIGUSR2):
            signal.signal(number, signal.SIG_IGN)
        if memory_limit is not None:
            resource.setrlimit(resource.RLIMIT_AS, (memory_limit, memory_limit))
        faulthandler.enable(file=crash_log, all_threads=False)
        outcome: tuple[str, object] = ("ok", target())
    except MemoryError:
        outcome = ("memory", "MemoryError")
    except ExpectedError as exc:
        outcome = ("error", str(exc))
    except BaseException as exc:  # report every failure, including SystemExit and KeyboardInterrupt
        outcome = ("error", f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=12)}")
    try:
        payload = pickle.dumps(outcome, protocol=pickle.HIGHEST_PROTOCOL)
    except MemoryError:
        payload = pickle.dumps(("memory", "MemoryError while sending the result"))
    except Exception as exc:
        payload = pickle.dumps(("error", f"the result could not be sent back: {type(exc).__name__}: {exc}"))
    with contextlib.suppress(OSError):
        _send(descriptor, b"r", payload)
    # Leave at once: skip interpreter teardown (OMPL's nanobind objects may print leak reports or crash there).
    os._exit(0)


def run_isolated(target: Callable[[], T], hard_limit_s: float, post_limit_s: float | None = None,
                 memory_limit: int | None = None) -> Isolated[T]:
    """Call ``target()`` in a forked child; wait at most ``hard_limit_s`` seconds until it calls
    :func:`mark_planned` (or returns), then at most ``post_limit_s`` more (default: ``hard_limit_s``).

    ``memory_limit`` caps the child's address space (bytes); reaching it ends as ``crashed``, "memory limit".
    """
    post = hard_limit_s if post_limit_s is None else post_limit_s
    with contextlib.suppress(OSError, AttributeError):
        _libc()
    with tempfile.TemporaryFile() as crash_log:
        receiver, sender = os.pipe()
        started = time.perf_counter()
        pid = os.fork()
        if pid == 0:  # the child: never returns
            os.close(receiver)
            try:
                _child(target, sender, crash_log, memory_limit)
            finally:
                os._exit(1)
        os.close(sender)
        with contextlib.suppress(OSError):  # also here, so that no helper it starts escapes the group
            os.setpgid(pid, pid)
        try:
            messages, ended = _wait(receiver, started, hard_limit_s, post)
        finally:
            os.close(receiver)
            _kill_group(pid)
        elapsed = time.perf_counter() - started
        # A child that sent its result is reaped later (its exit unmaps a large address space: ms a run)
        exitcode = None
        if ended == "result":
            _reap_later(pid)
        else:
            exitcode = _exitcode(_reap(pid))
        planned_s, planned_detail = messages.get(b"p", (None, None))
        stage = "post" if planned_s is not None else "plan"
        if ended == "timeout":
            limit = post if stage == "post" else hard_limit_s
            what = "after planning, no result" if stage == "post" else "no result"
            return Isolated("timeout", value=planned_detail, message=f"{what} within the hard limit of "  # type: ignore[arg-type]
                            f"{limit:.2f} s; killed", exitcode=exitcode, wall_time_s=elapsed,
                            planned_s=planned_s, stage=stage)
        if b"r" not in messages:
            crash_log.seek(0)
            stack = crash_log.read().decode(errors="replace").strip()
            message = _describe_exit(exitcode, memory_limit) + (f"\n{stack}" if stack else "")
            return Isolated("crashed", value=planned_detail, message=message, exitcode=exitcode,  # type: ignore[arg-type]
                            wall_time_s=elapsed, planned_s=planned_s, stage=stage)
    kind, value = pickle.loads(cast(bytes, messages[b"r"][1]))
    if kind == "memory":
        size = "" if memory_limit is None else f" of {memory_limit / 2**30:.2f} GiB"
        return Isolated("crashed", value=planned_detail,  # type: ignore[arg-type]
                        message=f"the run reached the memory limit{size} (isolation.memory_limit): {value}",
                        exitcode=exitcode, wall_time_s=elapsed, planned_s=planned_s, stage=stage)
    if kind == "error":
        return Isolated("error", value=planned_detail, message=str(value), exitcode=exitcode,  # type: ignore[arg-type]
                        wall_time_s=elapsed, planned_s=planned_s, stage=stage)
    return Isolated("ok", value=value, exitcode=exitcode, wall_time_s=elapsed,  # type: ignore[arg-type]
                    planned_s=planned_s, stage=stage)


def _wait(receiver: int, started: float, hard_limit_s: float,
          post_limit_s: float) -> tuple[dict[bytes, tuple[float, object]], str]:
    """Read the child's messages until its result, its death (``"eof"``) or a limit (``"timeout"``).

    Returns ``{kind: (seconds since the fork, payload)}``: ``b"p"`` holds the unpickled :func:`mark_planned`
    detail, ``b"r"`` the result's pickled bytes.
    """
    messages: dict[bytes, tuple[float, object]] = {}
    buffer = bytearray()
    deadline = started + hard_limit_s
    while True:
        remaining = deadline - time.perf_counter()
        if remaining <= 0:
            return messages, "timeout"
        ready, _, _ = select.select([receiver], [], [], remaining)
        if not ready:
            continue
        chunk = os.read(receiver, 1 << 20)
        if not chunk:
            return messages, "eof"
        buffer += chunk
        while len(buffer) >= _HEADER.size:
            kind, length = _HEADER.unpack_from(buffer)
            if len(buffer) < _HEADER.size + length:
                break
            payload = bytes(buffer[_HEADER.size : _HEADER.size + length])
            del buffer[: _HEADER.size + length]
            now = time.perf_counter() - started
            if kind == b"r":
                messages[b"r"] = (now, payload)
                return messages, "result"
            try:
                detail = pickle.loads(payload)
            except Exception:
                detail = None
            messages[b"p"] = (now, detail)
            deadline = time.perf_counter() + post_limit_s


def _kill_group(pid: int) -> None:
    """SIGKILL the child's process group: the child and everything it started (a no-op once all have ended)."""
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pid, signal.SIGKILL)
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.kill(pid, signal.SIGKILL)


_unreaped: list[int] = []


def _reap_later(pid: int) -> None:
    """Reap ``pid`` now if it has exited, else at a later call (no zombie outlives the next attempt)."""
    _unreaped.append(pid)
    for waiting in list(_unreaped):
        try:
            done, _ = os.waitpid(waiting, os.WNOHANG)
        except ChildProcessError:
            done = waiting
        if done:
            _unreaped.remove(waiting)


def _reap(pid: int) -> int | None:
    while True:
        try:
            return os.waitpid(pid, 0)[1]
        except InterruptedError:
            continue
        except ChildProcessError:
            return None


def _exitcode(status: int | None) -> int | None:
    if status is None:
        return None
    if os.WIFSIGNALED(status):
        return -os.WTERMSIG(status)
    return os.WEXITSTATUS(status) if os.WIFEXITED(status) else None


def _describe_exit(exitcode: int | None, memory_limit: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        message = f"the planning process died from {name} (exit code {exitcode})"
        if memory_limit is not None and name in ("SIGABRT", "SIGKILL"):
            message += f"; it may have reached the memory limit of {memory_limit / 2**30:.2f} GiB"
        return message
    return f"the planning process exited with code {exitcode} without a result"
