"""A helper that leaves the run's process group (``setsid``, a daemon) is found and killed when the run ends, on
every route: a fresh fork or a runner, a call that returns, times out or crashes, a plug-in planner's run with
``control.reuse_process`` true or false; and a run's memory limit never exceeds the inherited hard limit."""

from __future__ import annotations

import ctypes
import os
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest
from conftest import Composer
from fakes import daemonise
from omegaconf import OmegaConf, open_dict

from benchmr.app import run_job
from benchmr.isolation import Runner, run_isolated


def _tag() -> str:
    return uuid.uuid4().int.__str__()[:12]


def _running(tag: str) -> list[int]:
    """The live processes whose command line holds ``612.<tag>`` (zombies excluded)."""
    found = []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            command = Path(f"/proc/{name}/cmdline").read_bytes()
            state = Path(f"/proc/{name}/stat").read_text().rpartition(")")[2].split()[0]
        except (OSError, IndexError):
            continue
        if f"612.{tag}".encode() in command and state not in ("Z", "X"):
            found.append(int(name))
    return found


def _assert_gone(tag: str) -> None:
    left = _running(tag)
    for pid in left:  # never leave one behind, even when the test fails
        os.kill(pid, 9)
    assert not left, f"the daemonised helper 612.{tag} outlived its run: pids {left}"


def _daemon_then(argument: tuple[str, str]) -> str:
    """A call's target (module level: a runner pickles it): daemonise, then return, hang or crash."""
    tag, then = argument
    daemonise(tag)
    assert _running(tag), "the helper did not start"  # the test can only fail if the helper really ran
    if then == "hang":
        time.sleep(3600)
    elif then == "crash":
        ctypes.string_at(0)
    return "returned"


EXPECTED = {"return": "ok", "hang": "timeout", "crash": "crashed"}
#: the hard limit of each route: only the hanging one is meant to reach it; the others get one far above their need
HARD_LIMIT_S = {"return": 120.0, "hang": 3.0, "crash": 120.0}


@pytest.mark.parametrize("then", ["return", "hang", "crash"])
def test_a_fresh_fork_leaves_no_daemonised_helper(then: str) -> None:
    tag = _tag()
    outcome = run_isolated(lambda: _daemon_then((tag, then)), hard_limit_s=HARD_LIMIT_S[then])
    assert outcome.status == EXPECTED[then], outcome.message
    _assert_gone(tag)


@pytest.mark.parametrize("then", ["return", "hang", "crash"])
def test_a_runner_leaves_no_daemonised_helper(then: str) -> None:
    tag = _tag()
    with Runner() as runner:
        outcome = runner.call(_daemon_then, (tag, then), hard_limit_s=HARD_LIMIT_S[then])
        assert outcome.status == EXPECTED[then], outcome.message
        _assert_gone(tag)  # at once, not only when the runner is closed
        assert runner.call(len, "abc", hard_limit_s=30.0).value == 3  # the runner still works (a fresh child)


@pytest.mark.parametrize("reuse", [True, False])
@pytest.mark.parametrize("then", ["return", "hang", "crash"])
def test_a_plug_in_planner_leaves_no_daemonised_helper(compose_run: Composer, tmp_path: Path, reuse: bool,
                                                        then: str) -> None:
    tag = _tag()
    cfg, choices = compose_run("env=random_indoor", "time_limit=0.2", "isolation.grace=2",
                               f"control.reuse_process={str(reuse).lower()}", "control.seeds=[0,1]")
    with open_dict(cfg):
        cfg.planner = OmegaConf.create({"_target_": "fakes.DaemonisingPlanner", "tag": tag, "then": then})
    records = run_job(cfg, choices, tmp_path)
    assert [r["status"] for r in records] == [{"return": "failed", "hang": "timeout", "crash": "crashed"}[then]] * 2
    _assert_gone(tag)


def _limited(hard: int) -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (hard, hard))


def test_the_memory_limit_never_exceeds_the_inherited_hard_limit(tmp_path: Path) -> None:
    """Under a shell whose hard limit is below benchmr's automatic one, a run takes the smaller limit instead of
    failing ("not allowed to raise maximum limit")."""
    from benchmr.run import default_memory_limit_gib

    automatic = default_memory_limit_gib()
    if automatic < 4.0:
        pytest.skip(f"the automatic limit ({automatic} GiB) leaves no room below it for a run (~3 GiB)")
    hard = int(min(automatic * 0.75, 6.0) * 2**30)  # below the automatic limit, above what a run needs
    assert hard < automatic * 2**30
    arguments = ["planner=rrt", "env=random_indoor", "time_limit=0.2", f"hydra.run.dir={tmp_path}/run"]
    result = subprocess.run([sys.executable, "-m", "benchmr.app", *arguments], capture_output=True, text=True,
                            preexec_fn=lambda: _limited(hard), timeout=600, cwd=tmp_path)
    record = (tmp_path / "run" / "record.json").read_text()
    assert '"status": "error"' not in record and "maximum limit" not in record, record[:2000]
    assert result.returncode == 0, result.stderr
