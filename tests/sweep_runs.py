"""Running ``benchmr`` as a user does, for the sweep tests (local and on Slurm): the command, its environment
(tests/ on PYTHONPATH, for the fake planners of fakes.py), records below a folder, waiting for a condition."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

TESTS = Path(__file__).resolve().parent
BENCHMR = [sys.executable, "-c", "from benchmr.app import main; main()"]


def environment() -> dict[str, str]:
    """The test process's environment without a sweep's variables, with tests/ on PYTHONPATH."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    env["PYTHONPATH"] = os.pathsep.join([str(TESTS), env.get("PYTHONPATH", "")])
    return env


def benchmr(*arguments: str, cwd: Path, timeout: float = 300,
            env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=cwd, timeout=timeout,
                          check=False, env=env or environment())


def start(*arguments: str, cwd: Path, env: dict[str, str] | None = None) -> subprocess.Popen[str]:
    return subprocess.Popen([*BENCHMR, *arguments], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=cwd, env=env or environment())


def records_below(folder: Path) -> dict[str, dict]:
    return {str(p.relative_to(folder)): json.loads(p.read_text()) for p in folder.rglob("record.json")}


def wait_for(condition: Callable[[], object], timeout: float = 120) -> None:
    deadline = time.time() + timeout
    while not condition():
        if time.time() > deadline:
            raise AssertionError("timed out waiting")
        time.sleep(0.1)


def user_planner(folder: Path, name: str, text: str) -> None:
    """A planner option in the working directory's own conf/ (``planner=<name>``)."""
    (folder / "conf" / "planner").mkdir(parents=True, exist_ok=True)
    (folder / "conf" / "planner" / f"{name}.yaml").write_text(text)
