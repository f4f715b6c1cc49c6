"""``benchmr-bench steer`` run as a subprocess (it creates the wheel's OMPL spaces in its own process): CPU-time and
wall-clock rates of every steer function, the wheel's beside them, the load average, and issue 22's goals with a
mark that agrees with the printed ratios."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from limits import CHILD_HARD_LIMIT_S

from benchmr.bench.steer import GOALS, ROUNDS

STEERS = ("cc_dubins", "cc_reeds_shepp", "hc_reeds_shepp", "posq", "dubins", "reeds_shepp", "linear")
RATE = r"(\d[\d.e+]*)/s"


def test_the_steer_bench_prints_rates_load_and_goals(tmp_path: Path) -> None:
    command = [sys.executable, "-c", "import sys; from benchmr.bench import main; sys.exit(main())", "steer",
               "--count", "300"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=CHILD_HARD_LIMIT_S, check=False,
                            cwd=tmp_path, env=dict(os.environ))
    assert result.returncode == 0, result.stderr[-2000:]
    lines = result.stdout.splitlines()
    assert f"median of {ROUNDS} interleaved rounds" in result.stdout and ROUNDS >= 3
    assert sum(line.startswith("load average (1, 5, 15 min)") for line in lines) == 2
    for name in STEERS:  # distance CPU and wall, curve CPU and wall, distance from Python
        row = next(line for line in lines if line.split()[:1] == [name])
        assert len(re.findall(RATE, row)) == 5, row
    for name in ("dubins", "reeds_shepp"):  # curve CPU and wall, distance CPU and wall
        row = next(line for line in lines if line.startswith(f"  ompl wheel {name} "))
        assert len(re.findall(RATE, row)) == 4, row
    for goal in GOALS:
        row = next(line for line in lines if line.split()[:2] == [goal.steer, ">="])
        cells = re.findall(r"(distance|curve) ([\d.e+-]+)-([\d.e+-]+), median ([\d.e+-]+) (pass|short)", row)
        assert [cell[0] for cell in cells] == ["distance", "curve"], row
        for _what, low, high, median, mark in cells:
            assert 0 < float(low) <= float(median) <= float(high), row
            # the mark re-checked against the printed median (printed to 3 digits)
            if abs(float(median) - goal.ratio) > 0.005 * goal.ratio:
                assert mark == ("pass" if float(median) >= goal.ratio else "short"), row
