"""Run one attempt in a forked child process under a hard wall-clock limit and a memory limit.

A segfault, an abort, a hang, an exception or a memory hog in the child becomes an :class:`Isolated` outcome
with status ``crashed``, ``timeout`` or ``error``; the caller never goes down with it. The child inherits the
parent's memory (fork), so what the parent built is not copied or pickled; only the result travels back, pickled
through a pipe, and must therefore be plain data (numpy arrays, dicts, dataclasses of those).

The child leads its own process group: whatever it starts (a planner's helper process) is killed with it, at the
limit and after every attempt. The child is also a subreaper: a helper that leaves the group (``setsid``, a
daemon's double fork) stays below it and is killed when the call ends: by the child itself before it answers, by
this process at a limit, and after a crash by this process too, which is made a subreaper on its first call so
that a dead child's orphans come to it (its children started since the child was, other than benchmr's own, are
killed and reaped). The memory limit never exceeds the hard limit this process inherited (``ulimit -v``).

Two limits apply: ``hard_limit_s`` from the fork until the target calls
:func:`mark_planned` (the part the planner is responsible for), then ``post_limit_s`` for the rest (smoothing,
evaluation), so that slow post-processing never turns into a planner ``timeout``.

:class:`Runner` keeps one such child for many calls, under the same limits, for work that leaves no state behind:
a fork per call costs its page-table copy, copy-on-write faults on every page either process then writes, and
the teardown of the child's address space (measured in a sweep's ~200 MB worker: 14–20 ms of wall time a run).
The runner is replaced after any call that did not end ``ok``, that left a process or a thread running, or when
it grew.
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
from typing import Any, BinaryIO, Generic, Literal, TypeVar, cast

T = TypeVar("T")

IsolatedStatus = Literal["ok", "crashed", "timeout", "error"]

_HEADER = struct.Struct("!cQ")  # message kind (b"p" planned, b"r" result) and payload length
_PR_SET_PDEATHSIG = 1
_PR_SET_CHILD_SUBREAPER = 36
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
        wall_time_s: wall-clock time from the fork (a :class:`Runner`: the request) to the result or the kill (s).
        planned_s: time from the fork to :func:`mark_planned` (s), ``None`` if the target never called it.
        stage: ``"plan"`` or ``"post"``: which limit applied when the attempt ended.
        note: what the child last sent with :func:`send_note`, if anything.
    """

    status: IsolatedStatus
    value: T | None = None
    message: str = ""
    exitcode: int | None = None
    wall_time_s: float = 0.0
    planned_s: float | None = None
    stage: str = "plan"
    note: object = None


def send_note(detail: object) -> None:
    """Send the parent (from the child) something to keep however the call ends (:attr:`Isolated.note`)."""
    if _channel is not None:
        _send(_channel, b"n", pickle.dumps(detail))


def mark_planned(detail: object = None) -> None:
    """Tell the parent (from the child) that planning ended: the post-processing limit applies from now on."""
    if _channel is not None:
        _send(_channel, b"p", pickle.dumps(detail))


def _send(descriptor: int, kind: bytes, payload: bytes) -> None:
    data = memoryview(_HEADER.pack(kind, len(payload)) + payload)
    while data:
        written = os.write(descriptor, data)
        data = data[written:]


def _enter_child(descriptor: int, crash_log: BinaryIO, memory_limit: int | None) -> None:
    """Set up a freshly forked child: its own process group, death with the parent, default signals, limits."""
    global _channel
    _channel = descriptor
    # The parent's objects stay out of the child's garbage collections: a collection writes to every object it
    # visits, which would copy the parent's whole heap into the child page by page (copy-on-write).
    gc.freeze()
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
    with contextlib.suppress(OSError, AttributeError):  # what it starts stays below it, even after setsid
        _libc().prctl(_PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0)
    if memory_limit is not None:
        limit = capped_memory_limit(memory_limit)
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    faulthandler.enable(file=crash_log, all_threads=False)


def inherited_memory_limit() -> int | None:
    """The hard limit of address space (bytes) this process inherited (``ulimit -Hv``), None when unlimited: no
    child can be given more."""
    hard = resource.getrlimit(resource.RLIMIT_AS)[1]
    return None if hard == resource.RLIM_INFINITY or hard < 0 else int(hard)


def capped_memory_limit(limit: int) -> int:
    """``limit`` (bytes), or the inherited hard limit where that is smaller (:func:`inherited_memory_limit`)."""
    hard = inherited_memory_limit()
    return limit if hard is None else min(limit, hard)


def _outcome(target: Callable[[], object]) -> tuple[str, object]:
    """``target()`` as ``(kind, value)``: ``ok``, ``memory`` (MemoryError) or ``error`` (its message)."""
    try:
        return "ok", target()
    except MemoryError:
        return "memory", "MemoryError"
    except ExpectedError as exc:
        return "error", str(exc)
    except BaseException as exc:  # report every failure, including SystemExit and KeyboardInterrupt
        return "error", f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=12)}"


def _send_result(descriptor: int, outcome: tuple[str, object], reusable: bool) -> None:
    try:
        payload = pickle.dumps((*outcome, reusable), protocol=pickle.HIGHEST_PROTOCOL)
    except MemoryError:
        payload = pickle.dumps(("memory", "MemoryError while sending the result", False))
    except Exception as exc:
        payload = pickle.dumps(("error", f"the result could not be sent back: {type(exc).__name__}: {exc}", False))
    with contextlib.suppress(OSError):
        _send(descriptor, b"r", payload)


def _child(target: Callable[[], object], descriptor: int, crash_log: BinaryIO, memory_limit: int | None) -> None:
    try:
        _enter_child(descriptor, crash_log, memory_limit)
        outcome = _outcome(target)
    except BaseException as exc:
        outcome = ("error", f"the child could not be set up: {type(exc).__name__}: {exc}")
    with contextlib.suppress(Exception):
        end_own_descendants()  # before the result: the parent kills this process's group once it has it
    _send_result(descriptor, outcome, reusable=False)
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
    _adopt_orphans()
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
        ended = "eof"
        try:
            messages, ended = _wait(receiver, started, hard_limit_s, post)
        finally:
            os.close(receiver)
            born = None if ended == "result" else _start_time(pid)
            if born is not None:
                _kill_below(pid)  # a helper that left the group (setsid) is still below the child, a subreaper
            _kill_group(pid)
        elapsed = time.perf_counter() - started
        # A child that sent its result is reaped later (its exit unmaps a large address space: ms a run)
        exitcode = None
        if ended == "result":
            _reap_later(pid)
        else:
            exitcode = _exitcode(_reap(pid))
            if born is not None:
                _end_adopted(born)  # what a child that died orphaned came to this process (a subreaper)
        crash_log_text = "" if ended == "result" else _read_log(crash_log)
    return _interpret(messages, ended, exitcode, crash_log_text, elapsed, hard_limit_s, post, memory_limit)[0]


def _read_log(crash_log: BinaryIO) -> str:
    crash_log.seek(0)
    return crash_log.read().decode(errors="replace").strip()


def _interpret(messages: dict[bytes, tuple[float, object]], ended: str, exitcode: int | None, stack: str,
               elapsed: float, hard_limit_s: float, post_limit_s: float,
               memory_limit: int | None) -> tuple[Isolated[Any], bool]:
    """The :class:`Isolated` of one call from its messages and how it ended, and whether the child that ran it
    may run another call (a runner's child that ended ``ok`` and left nothing behind)."""
    planned_s, planned_detail = messages.get(b"p", (None, None))
    stage = "post" if planned_s is not None else "plan"
    note = messages.get(b"n", (None, None))[1]
    if ended == "timeout":
        limit = post_limit_s if stage == "post" else hard_limit_s
        what = "after planning, no result" if stage == "post" else "no result"
        message = f"{what} within the hard limit of {limit:.2f} s; killed"
        return Isolated("timeout", value=planned_detail, message=message, exitcode=exitcode, wall_time_s=elapsed,
                        planned_s=planned_s, stage=stage, note=note), False
    if b"r" not in messages:
        message = _describe_exit(exitcode, memory_limit) + (f"\n{stack}" if stack else "")
        return Isolated("crashed", value=planned_detail, message=message, exitcode=exitcode, wall_time_s=elapsed,
                        planned_s=planned_s, stage=stage, note=note), False
    kind, value, reusable = pickle.loads(cast(bytes, messages[b"r"][1]))
    if kind == "memory":
        size = "" if memory_limit is None else f" of {memory_limit / 2**30:.2f} GiB"
        return Isolated("crashed", value=planned_detail,
                        message=f"the run reached the memory limit{size} (isolation.memory_limit): {value}",
                        exitcode=exitcode, wall_time_s=elapsed, planned_s=planned_s, stage=stage, note=note), False
    if kind == "error":
        return Isolated("error", value=planned_detail, message=str(value), exitcode=exitcode, wall_time_s=elapsed,
                        planned_s=planned_s, stage=stage, note=note), False
    return Isolated("ok", value=value, exitcode=exitcode, wall_time_s=elapsed, planned_s=planned_s,
                    stage=stage, note=note), bool(reusable)


def _wait(receiver: int, started: float, hard_limit_s: float,
          post_limit_s: float) -> tuple[dict[bytes, tuple[float, object]], str]:
    """Read the child's messages until its result, its death (``"eof"``) or a limit (``"timeout"``).

    Returns ``{kind: (seconds since the fork, payload)}``: ``b"p"`` holds the unpickled :func:`mark_planned`
    detail, ``b"n"`` the last :func:`send_note`, ``b"r"`` the result's pickled bytes.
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
            messages[kind] = (now, detail)
            if kind == b"p":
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


class Runner:
    """One forked child that runs calls one after the other, each under the limits of :func:`run_isolated`.

    For work that leaves no state behind (a run of benchmr's own components, reseeded per call): it saves the
    fork, the copy-on-write faults and the teardown of a child per call. ``function`` and ``argument`` of a call
    are pickled to the child (a module-level function and plain data); the child was forked from this process
    when it started, so it has what this process had then (imports, compiled kernels).

    The child is replaced at the next call after a call that did not end ``ok`` (it is killed with its process
    group, as :func:`run_isolated` does), that left a process running (the child is the subreaper of everything
    it starts, so a daemonised helper counts) or a second thread, after ``max_calls`` calls, when it grew by more
    than ``growth_limit`` bytes of resident memory (leaks would make a later call hit the memory limit), or when
    a call asks for another memory limit.
    """

    def __init__(self, max_calls: int = 1000, growth_limit: int = 256 * 2**20) -> None:
        self.max_calls = max_calls
        self.growth_limit = growth_limit
        self.started = 0  # children started so far
        self._pid: int | None = None
        self._memory_limit: int | None = None
        self._requests = -1
        self._results = -1
        self._crash_log: BinaryIO | None = None

    @property
    def alive(self) -> bool:
        """Whether a child is ready for the next call."""
        return self._pid is not None

    def call(self, function: Callable[[Any], T], argument: object, hard_limit_s: float,
             post_limit_s: float | None = None, memory_limit: int | None = None) -> Isolated[T]:
        """``function(argument)`` in the runner's child, as :func:`run_isolated` calls ``target()``."""
        post = hard_limit_s if post_limit_s is None else post_limit_s
        if self._pid is not None and memory_limit != self._memory_limit:
            self.close()
        request = pickle.dumps((function, argument), protocol=pickle.HIGHEST_PROTOCOL)
        for attempt in range(2):  # a child that died between calls (killed from outside) is replaced once
            if self._pid is None:
                self._start(memory_limit)
            assert self._crash_log is not None
            self._crash_log.seek(0)
            self._crash_log.truncate()
            started = time.perf_counter()
            try:
                _send(self._requests, b"c", request)
                break
            except OSError:
                self._end()
                if attempt:
                    raise
        messages, ended = _wait(self._results, started, hard_limit_s, post)
        elapsed = time.perf_counter() - started
        exitcode, stack = self._end(stray=True) if ended != "result" else (None, "")
        outcome, reusable = _interpret(messages, ended, exitcode, stack, elapsed, hard_limit_s, post, memory_limit)
        if ended == "result" and not reusable:
            self._end()
        return outcome

    def close(self) -> None:
        """End the child (and everything it started)."""
        if self._pid is not None:
            self._end()

    def __enter__(self) -> Runner:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def _start(self, memory_limit: int | None) -> None:
        with contextlib.suppress(OSError, AttributeError):
            _libc()
        _adopt_orphans()
        requests_in, requests_out = os.pipe()
        results_in, results_out = os.pipe()
        crash_log = tempfile.TemporaryFile()  # noqa: SIM115 - kept open for the child's life, closed in _end
        pid = os.fork()
        if pid == 0:  # the child: never returns
            os.close(requests_out)
            os.close(results_in)
            try:
                _serve(requests_in, results_out, crash_log, memory_limit, self.max_calls, self.growth_limit)
            finally:
                os._exit(1)
        os.close(requests_in)
        os.close(results_out)
        with contextlib.suppress(OSError):
            os.setpgid(pid, pid)
        _runner_pids.add(pid)
        self._pid, self._memory_limit = pid, memory_limit
        self._requests, self._results, self._crash_log = requests_out, results_in, crash_log
        self.started += 1

    def _end(self, stray: bool = False) -> tuple[int | None, str]:
        """Kill the child with its process group; return its exit code and what its crash log holds. ``stray``:
        a call did not end with a result (a limit, a crash), so what it started may still run, below the child
        or, if the child died, handed up to this process: find and kill it (a scan of /proc). A child that
        answered has killed what its call started itself."""
        pid, crash_log = self._pid, self._crash_log
        self._pid, self._crash_log = None, None
        for descriptor in (self._requests, self._results):
            with contextlib.suppress(OSError):
                os.close(descriptor)
        self._requests = self._results = -1
        exitcode = None
        if pid is not None:
            born = _start_time(pid) if stray else None  # readable until it is reaped
            if born is not None:
                _kill_below(pid)  # what the call started and left running is below the child (a subreaper)
            _kill_group(pid)
            exitcode = _exitcode(_reap(pid))
            _runner_pids.discard(pid)
            if born is not None:
                _end_adopted(born)  # the orphans of a child that died before it could be killed
        stack = ""
        if crash_log is not None:
            stack = _read_log(crash_log)
            crash_log.close()
        return exitcode, stack


def _serve(requests: int, descriptor: int, crash_log: BinaryIO, memory_limit: int | None, max_calls: int,
           growth_limit: int) -> None:
    """The runner's child: run each call it receives until its parent closes the pipe or a call leaves it unfit."""
    try:
        _enter_child(descriptor, crash_log, memory_limit)  # a subreaper: what its calls start stays its child
    except BaseException as exc:
        _send_result(descriptor, ("error", f"the runner could not be set up: {type(exc).__name__}: {exc}"), False)
        os._exit(0)
    baseline = _resident_bytes()
    calls = 0
    while True:
        request = _receive(requests)
        if request is None:
            os._exit(0)
        calls += 1
        outcome = _outcome(functools.partial(_call, request))
        alone = _alone()
        if not alone:
            with contextlib.suppress(Exception):
                end_own_descendants()  # before the result: the parent kills this process's group once it has it
        reusable = (outcome[0] == "ok" and calls < max_calls and alone
                    and _resident_bytes() - baseline <= growth_limit)
        _send_result(descriptor, outcome, reusable)
        if not reusable:
            os._exit(0)


def _call(request: bytes) -> object:
    function, argument = pickle.loads(request)
    return function(argument)


def _receive(descriptor: int) -> bytes | None:
    """One message's payload from the pipe (blocking), or None once the other end is closed."""
    header = _read_exactly(descriptor, _HEADER.size)
    if header is None:
        return None
    _kind, length = _HEADER.unpack(header)
    return _read_exactly(descriptor, length)


def _read_exactly(descriptor: int, size: int) -> bytes | None:
    data = bytearray()
    while len(data) < size:
        chunk = os.read(descriptor, size - len(data))
        if not chunk:
            return None
        data += chunk
    return bytes(data)


def _alone() -> bool:
    """Whether this process runs no other thread and has no child process left (exited ones are reaped)."""
    while True:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            break
        if pid == 0:
            return False
    try:
        return len(os.listdir("/proc/self/task")) == 1
    except OSError:
        return False


def _resident_bytes() -> int:
    """This process's resident memory (bytes); 0 where /proc is not available."""
    try:
        with open("/proc/self/statm") as statm:
            return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


# ---- helpers that left the process group: found below a subreaper ----------------------------------------------

#: the pids of live :class:`Runner` children (this process's own children, never taken for adopted orphans)
_runner_pids: set[int] = set()
_adopting = False


def _adopt_orphans() -> None:
    """Make this process a subreaper (once): the orphans of a run's child that died come to it, not to init."""
    global _adopting
    if not _adopting:
        _adopting = True
        with contextlib.suppress(OSError, AttributeError):
            _libc().prctl(_PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0)


def _stat(pid: int | str) -> tuple[int, str, int] | None:
    """(parent pid, state letter, start time in clock ticks since boot) of a process, None once it is gone."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as file:
            fields = file.read().rpartition(b")")[2].split()
        return int(fields[1]), fields[0].decode(), int(fields[19])
    except (OSError, ValueError, IndexError):
        return None


def _start_time(pid: int) -> int | None:
    status = _stat(pid)
    return None if status is None else status[2]


def _processes() -> dict[int, tuple[int, str, int]]:
    """Every process's :func:`_stat`, from /proc (milliseconds: only after a call that did not end normally)."""
    table = {}
    for name in os.listdir("/proc"):
        if name.isdigit():
            status = _stat(name)
            if status is not None:
                table[int(name)] = status
    return table


def _subtree(table: dict[int, tuple[int, str, int]], roots: set[int]) -> set[int]:
    """``roots`` and every process below them in ``table``."""
    children: dict[int, list[int]] = {}
    for pid, (parent, _, _) in table.items():
        children.setdefault(parent, []).append(pid)
    found, frontier = set(roots), list(roots)
    while frontier:
        for child in children.get(frontier.pop(), []):
            if child not in found:
                found.add(child)
                frontier.append(child)
    return found


def _kill_all(table: dict[int, tuple[int, str, int]], pids: set[int]) -> bool:
    """SIGKILL the live processes of ``pids``; whether there was one."""
    alive = [pid for pid in pids if pid in table and table[pid][1] not in ("Z", "X")]
    for pid in alive:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.kill(pid, signal.SIGKILL)
    return bool(alive)


def _kill_below(pid: int, rounds: int = 100) -> None:
    """SIGKILL every live process below ``pid`` (a subreaper: what they orphan stays below it), ``pid`` spared,
    until none is left (a process may fork while the first ones are killed)."""
    for _ in range(rounds):
        table = _processes()
        if pid not in table or not _kill_all(table, _subtree(table, {pid}) - {pid}):
            return
        time.sleep(0.001)


def end_own_descendants() -> bool:
    """In a run's child (a subreaper): kill everything it started and reap it, so that nothing it started
    outlives the call; returns whether there was anything (one ``waitpid`` when there is nothing)."""
    try:
        os.waitpid(-1, os.WNOHANG)
    except ChildProcessError:
        return False
    _kill_below(os.getpid())
    while True:
        try:
            os.waitpid(-1, 0)
        except InterruptedError:
            continue
        except ChildProcessError:
            return True


def _end_adopted(born: int, rounds: int = 100) -> None:
    """Kill and reap this process's children started at or after ``born`` (clock ticks since boot) that benchmr
    did not start itself (runners, children not reaped yet), with everything below them: the orphans a run's
    child left when it died (this process is a subreaper: they were handed up to it)."""
    me = os.getpid()
    for _ in range(rounds):
        table = _processes()
        own = _runner_pids | set(_unreaped)
        adopted = {pid for pid, (parent, _, start) in table.items()
                   if parent == me and start >= born and pid not in own}
        if not adopted:
            return
        killed = _kill_all(table, _subtree(table, adopted))
        for pid in adopted:
            with contextlib.suppress(ChildProcessError, InterruptedError):
                os.waitpid(pid, 0 if not killed else os.WNOHANG)
        if killed:
            time.sleep(0.001)
