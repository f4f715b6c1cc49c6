"""SBPL .mprim files: every shipped file parses and is self-consistent; malformed files fail with one line."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from benchmr.lattice.primitives import MPRIM_DIR, MprimError, load_primitives, read_mprim, write_mprim

SHIPPED = sorted(MPRIM_DIR.glob("*.mprim"))


def test_the_shipped_folder_holds_bench_mrs_files() -> None:
    names = {p.name for p in SHIPPED}
    assert "unicycle_0.25.mprim" in names
    assert len(SHIPPED) >= 17


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_file_parses_and_its_primitives_end_where_they_say(path: Path) -> None:
    header = dict(line.split(":", 1) for line in path.read_text().splitlines()[:40]
                  if line.startswith(("resolution_m", "numberofangles", "totalnumberofprimitives")))
    primitives = read_mprim(path)
    assert primitives.resolution == pytest.approx(float(header["resolution_m"]))
    assert primitives.heading_count == int(header["numberofangles"])
    assert len(primitives.primitives) == int(header["totalnumberofprimitives"])
    for p in primitives.primitives:
        assert 0 <= p.start_heading < primitives.heading_count
        assert 0 <= p.end_heading < primitives.heading_count
        assert p.cost_multiplier >= 1
        # the first intermediate pose is the start cell's centre, the last the end cell's
        assert np.allclose(p.poses[0, :2], 0.0, atol=1e-3)
        assert np.allclose(p.poses[-1, :2], [p.dx * primitives.resolution, p.dy * primitives.resolution],
                           atol=0.51 * primitives.resolution)
        turn = (p.poses[-1, 2] - primitives.headings[p.end_heading] + math.pi) % (2 * math.pi) - math.pi
        # SBPL's unicycle sets end their 22.5° → 45° arcs at 0.665 rad, 0.12 rad short of the end heading
        assert abs(turn) < 0.125


def test_unicycle_025_is_bench_mrs_default_set() -> None:
    primitives = load_primitives("unicycle_0.25.mprim")
    assert (primitives.resolution, primitives.heading_count, len(primitives.primitives)) == (0.25, 16, 80)
    first = primitives.primitives[:5]
    assert [(p.dx, p.dy, p.end_heading, p.cost_multiplier) for p in first] == [
        (1, 0, 0, 1), (8, 0, 0, 1), (-1, 0, 0, 5), (8, 1, 1, 2), (8, -1, 15, 2)]
    costs = primitives.costs(nominal_speed=0.2, time_to_turn_45_degs=0.6)
    # SBPL: ceil(1000 · max(length / speed, turn / rate)) · multiplier (ms)
    assert costs[0] == 1250  # 0.25 m at 0.2 m/s
    assert costs[1] == 10000  # 2 m
    assert costs[2] == 1250 * 5  # 0.25 m backwards, multiplier 5
    assert first[2].directions.tolist() == [-1.0] * 10


def test_turns_in_place_cost_their_time() -> None:
    primitives = load_primitives("pr2.mprim")
    in_place = [k for k, p in enumerate(primitives.primitives) if p.dx == 0 and p.dy == 0]
    assert in_place
    costs = primitives.costs(0.2, 0.6)
    for k in in_place:
        p = primitives.primitives[k]
        turn = abs((primitives.headings[p.end_heading] - primitives.headings[p.start_heading] + math.pi)
                   % (2 * math.pi) - math.pi)
        assert costs[k] == math.ceil(round(1000 * turn / (math.pi / 4 / 0.6), 6)) * p.cost_multiplier


def test_non_uniform_headings_are_read_from_the_file() -> None:
    primitives = load_primitives("non_uniform_res01_rad3_err005")
    assert primitives.min_turning_radius == 3.0
    assert primitives.headings[1] == pytest.approx(0.46364761)


def test_a_truncated_file_fails_with_its_name(tmp_path: Path) -> None:
    text = (MPRIM_DIR / "unicycle_0.25.mprim").read_text().splitlines()
    cut = tmp_path / "cut.mprim"
    cut.write_text("\n".join(text[:200]) + "\n")
    with pytest.raises(MprimError, match=r"cut\.mprim: truncated: expected"):
        read_mprim(cut)


def test_a_bad_field_names_the_line(tmp_path: Path) -> None:
    text = (MPRIM_DIR / "unicycle_0.25.mprim").read_text().splitlines()
    text[5] = "endpose_c: 1 zero 0"
    bad = tmp_path / "bad.mprim"
    bad.write_text("\n".join(text) + "\n")
    with pytest.raises(MprimError, match=r"bad\.mprim: line 6: expected 'endpose_c"):
        read_mprim(bad)


def test_an_unknown_shipped_name_lists_the_shipped_files() -> None:
    with pytest.raises(MprimError, match=r"unicycle_0\.25\.mprim"):
        load_primitives("no_such_set")


def test_writing_and_reading_back_is_the_same_set(tmp_path: Path) -> None:
    primitives = load_primitives("unicycle_0.125.mprim")
    write_mprim(primitives, tmp_path / "copy.mprim")
    again = read_mprim(tmp_path / "copy.mprim")
    assert len(again.primitives) == len(primitives.primitives)
    assert np.array_equal(again.costs(0.2, 0.6), primitives.costs(0.2, 0.6))
