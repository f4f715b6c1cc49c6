"""Generated primitive sets: exact end poses, arcs no tighter than the turning radius, SBPL's layout."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from benchmr.lattice.lattice import Lattice
from benchmr.lattice.primitives import generate_primitives, read_mprim, write_mprim
from benchmr.planners.lattice import ARAStar
from benchmr.search.lattice import dijkstra_lattice
from lattice.scenarios import problem_of, small_scenario


@pytest.mark.parametrize(("radius", "resolution", "headings"), [(4.0, 0.25, 16), (1.0, 0.1, 16), (2.0, 0.5, 8)])
def test_every_primitive_ends_on_its_lattice_point_and_turns_no_tighter_than_the_radius(
        radius: float, resolution: float, headings: int) -> None:
    primitives = generate_primitives(radius, resolution, headings)
    assert primitives.heading_count == headings
    assert len(primitives.primitives) == 7 * headings
    for p in primitives.primitives:
        start, end = primitives.headings[p.start_heading], primitives.headings[p.end_heading]
        assert p.poses[0] == pytest.approx([0.0, 0.0, start], abs=1e-12)
        assert p.poses[-1][:2] == pytest.approx([p.dx * resolution, p.dy * resolution], abs=1e-9)
        assert abs((p.poses[-1][2] - end + math.pi) % (2 * math.pi) - math.pi) < 1e-9
        steps = np.hypot(np.diff(p.poses[:, 0]), np.diff(p.poses[:, 1]))
        turns = np.abs(np.diff(p.poses[:, 2]))
        moving = steps > 1e-12
        if p.dx or p.dy:
            assert np.all(turns[moving] <= steps[moving] / radius + 1e-9)  # curvature ≤ 1 / radius
            assert np.all(turns[~moving] < 1e-12)
        else:
            assert p.cost_multiplier == 5  # a turn in place
    multipliers = sorted({p.cost_multiplier for p in primitives.primitives})
    assert multipliers == [1, 2, 5]


def test_directions_can_be_switched_off() -> None:
    only_forward = generate_primitives(4.0, 0.25, 16, backward=False, turn_in_place=False)
    assert len(only_forward.primitives) == 4 * 16
    assert all(p.directions.min() == 1.0 for p in only_forward.primitives)
    with pytest.raises(ValueError, match="at least one of"):
        generate_primitives(4.0, 0.25, 16, forward=False, backward=False, turn_in_place=False)


def test_a_generated_set_survives_the_mprim_format(tmp_path: Path) -> None:
    primitives = generate_primitives(3.0, 0.25, 16)
    write_mprim(primitives, tmp_path / "r3.mprim")
    again = read_mprim(tmp_path / "r3.mprim")
    assert [(p.dx, p.dy, p.end_heading) for p in again.primitives] == \
        [(p.dx, p.dy, p.end_heading) for p in primitives.primitives]


def test_arastar_plans_optimally_with_generated_primitives() -> None:
    scenario = small_scenario(1)
    planner = ARAStar(generate={"turning_radius": 1.0, "resolution": 0.25}, initial_epsilon=1.0)
    lattice = Lattice(planner.primitive_set, scenario)
    a = lattice.arrays
    start = lattice.nearest_state(1.5, 1.5, 0.0)
    g = dijkstra_lattice(a.free, start, a.dx, a.dy, a.end_heading, a.cost, a.swept_start, a.swept, a.by_start,
                         a.by_start_ids)
    result = planner.solve(problem_of(scenario))
    assert result.status == "exact"
    assert planner.solutions[-1][1] == pytest.approx(g[lattice.goal_states(None, None, None)].min())


def test_generate_rejects_unknown_keys() -> None:
    with pytest.raises(ValueError, match="generate takes"):
        ARAStar(generate={"turning_radius": 1.0, "resolution": 0.25, "radius": 2})
