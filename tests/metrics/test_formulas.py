"""Tests of benchmr.metrics.formulas: Bench-MR's metric formulas (inventory §7), against literal ports of its C++."""

from __future__ import annotations

import itertools
import json
import math
from typing import Any

import numpy as np
import pytest

from benchmr.environments.base import Bounds, CollisionChecker, Environment
from benchmr.geometry import Pose, wrap_angle
from benchmr.metrics import curvature_triples, densify_straight, evaluate, formulas, select
from benchmr.robots import Robot, point_robot
from benchmr.scenario import GoalTolerance, Scenario

PATH_METRICS = select(source="path")
KEYS = [m.name for m in PATH_METRICS]


def path_of(points: list[tuple[float, float]], yaw: float = 0.0) -> np.ndarray:
    return np.array([[x, y, yaw] for x, y in points], dtype=float)


# ----------------------------------------------------------------------------------------------------------
# independent ports of Bench-MR's C++ (MaxCurvatureMetric / NormalizedCurvatureMetric / AOLMetric), kept
# literal (do-while loops, closed-form circle centre, iterator walk) to cross-check the implementation


DBL_MAX = float(np.finfo(float).max)


def ieee_divide(a: float, b: float) -> float:
    """C++ double division: x/0 is ±inf and 0/0 is NaN instead of an exception."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return float(np.divide(a, b))


def benchmr_curvature(xy: np.ndarray) -> tuple[float, float]:
    path = [tuple(map(float, p)) for p in xy]
    size = len(path)
    if size == 0:
        return math.inf, 0.0
    if size < 3:
        return 0.0, 0.0
    max_k, normalized = 0.0, 0.0
    i = 0
    while i < size - 2:
        x1, y1 = path[i]
        while True:
            i += 1
            if i >= size:
                return max_k, normalized
            x2, y2 = path[i]
            if math.dist((x1, y1), (x2, y2)) >= 0.3:
                break
        while True:
            i += 1
            if i >= size:
                return max_k, normalized
            x3, y3 = path[i]
            if math.dist((x2, y2), (x3, y3)) >= 0.3:
                break
        if (x1 == x2 and y1 == y2) or (x2 == x3 and y2 == y3) or (x1 == x3 and y1 == y3):
            i += 1
            continue
        cx = ieee_divide(x3**2 * (-y1 + y2) + x2**2 * (y1 - y3) - (x1**2 + (y1 - y2) * (y1 - y3)) * (y2 - y3),
                         2.0 * (x3 * (-y1 + y2) + x2 * (y1 - y3) + x1 * (-y2 + y3)))
        cy = ieee_divide(-(x2**2 * x3) + x1**2 * (-x2 + x3) + x3 * (y1**2 - y2**2)
                         + x1 * (x2**2 - x3**2 + y2**2 - y3**2) + x2 * (x3**2 - y1**2 + y3**2),
                         2.0 * (x3 * (y1 - y2) + x1 * (y2 - y3) + x2 * (-y1 + y3)))
        k = ieee_divide(1.0, math.sqrt((x1 - cx) ** 2 + (y1 - cy) ** 2))  # sqrt(NaN + inf) is NaN
        if k > max_k:  # false for NaN, as in C++
            max_k = k
        k = min(k, DBL_MAX)  # std::min(NaN, DBL_MAX) is NaN
        normalized += k * (math.dist((x1, y1), (x2, y2)) + math.dist((x2, y2), (x3, y3)))
        i += 1
    return max_k, normalized


def benchmr_aol_and_cusps(xy: np.ndarray) -> tuple[float, int]:
    path = [tuple(map(float, p)) for p in xy]
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
    total, cusps = 0.0, 0
    prev = current = nxt = 0
    while nxt != len(path):
        if math.dist(path[prev], path[current]) <= 0:
            current += 1
            nxt += 1
        elif math.dist(path[current], path[nxt]) <= 0:
            nxt += 1
        else:
            yaw_prev = math.atan2(path[current][1] - path[prev][1], path[current][0] - path[prev][0])
            yaw_next = math.atan2(path[nxt][1] - path[current][1], path[nxt][0] - path[current][0])
            change = abs(wrap_angle(yaw_next - yaw_prev))
            total += change
            cusps += change > math.pi / 3
            prev, current = current, nxt
            nxt += 1
    return total / length, cusps


# ----------------------------------------------------------------------------------------------------------
# a tiny analytic world for the scenario-dependent metrics: one disc obstacle in a 10 m x 10 m box


class DiscChecker(CollisionChecker):
    def __init__(self, world: DiscWorld) -> None:
        super().__init__()
        self.world = world

    def _is_free(self, x: float, y: float, yaw: float) -> bool:
        return bool(self.are_free(np.array([[x, y, yaw]]))[0])

    def are_free(self, states: np.ndarray, margin: float = 0.0) -> np.ndarray:
        states = np.asarray(states, dtype=float)
        x, y = states[:, 0], states[:, 1]
        inside = (x >= margin) & (x <= 10 - margin) & (y >= margin) & (y <= 10 - margin)
        return inside & (self.world.clearance(states[:, :2]) > margin)


class DiscWorld(Environment):
    kind = "disc"
    centre = np.array([5.0, 5.0])
    radius = 1.0

    @property
    def bounds(self) -> Bounds:
        return Bounds(0.0, 0.0, 10.0, 10.0)

    @property
    def resolution(self) -> float:
        return 1.0

    def start_goal(self, robot: Robot) -> tuple[Pose, Pose]:
        return Pose(1.0, 1.0, 0.0), Pose(9.0, 9.0, 0.0)

    def collision_checker(self, robot: Robot) -> CollisionChecker:
        return DiscChecker(self)

    def clearance(self, xy: np.ndarray) -> np.ndarray:
        return np.maximum(0.0, np.hypot(*(np.asarray(xy) - self.centre).T) - self.radius)

    def draw(self, ax: Any) -> None:
        raise NotImplementedError

    def describe(self) -> dict[str, Any]:
        return {"kind": self.kind}


def disc_scenario(goal: Pose | None = None, tolerance: GoalTolerance | None = None) -> Scenario:
    return Scenario(DiscWorld(), point_robot(), start=Pose(1.0, 5.0, 0.0), goal=goal or Pose(9.0, 5.0, 0.0),
                    goal_tolerance=tolerance or GoalTolerance())


# ----------------------------------------------------------------------------------------------------------
# path-only metrics


def test_fields_are_documented_and_always_present() -> None:
    assert len(set(KEYS)) == len(KEYS)
    assert formulas.__doc__ is not None
    for definition in PATH_METRICS:  # every path metric has its formula in the module's docstring
        assert f"``{definition.name}``" in formulas.__doc__
    for states in ([], [[0, 0, 0]], [[0, 0, 0], [1, 1, 0]]):
        assert list(evaluate(states)) == KEYS
        assert list(evaluate(states, disc_scenario())) == KEYS



def test_every_path_metric_of_the_table_has_a_formula() -> None:
    result = evaluate([[2, 5, 0], [4, 5, 0], [5, 6, 1], [7, 6, 0]], disc_scenario(goal=Pose(7.0, 6.0, 0.0)))
    assert [key for key, value in result.items() if value is None] == []

def test_straight_line_has_zero_curvature_and_its_length() -> None:
    for direction in (0.0, 0.7, math.pi / 2):
        t = np.linspace(0.0, 10.0, 101)
        states = np.column_stack([2 + t * math.cos(direction), 1 + t * math.sin(direction), np.full_like(t, direction)])
        result = evaluate(states)
        assert result["found"] is True
        assert result["path_length"] == pytest.approx(10.0, rel=1e-12)
        assert result["max_curvature"] == pytest.approx(0.0, abs=1e-9)
        assert result["normalized_curvature"] == pytest.approx(0.0, abs=1e-9)
        assert result["aol"] == pytest.approx(0.0, abs=1e-12)
        assert result["cusps"] == 0


def test_dense_circle_curvature_is_inverse_radius() -> None:
    radius = 5.0
    angles = np.linspace(0.0, 2 * math.pi, 20001)
    states = np.column_stack([radius * np.cos(angles), radius * np.sin(angles), angles + math.pi / 2])
    result = evaluate(states)
    length = 2 * math.pi * radius
    assert result["path_length"] == pytest.approx(length, rel=1e-6)
    assert result["max_curvature"] == pytest.approx(1 / radius, rel=1e-6)
    # the triples cover all but the one-step gaps between them and the unfinished tail (< 0.6 m)
    assert result["normalized_curvature"] == pytest.approx(length / radius, rel=0.03)
    assert result["normalized_curvature"] < length / radius
    assert result["aol"] == pytest.approx(1 / radius, rel=1e-3)
    assert result["cusps"] == 0


def test_one_reversal_is_one_cusp_and_adds_pi() -> None:
    xs = [0, 1, 2, 3, 4, 5, 4, 3, 2]
    result = evaluate(path_of([(x, 0.0) for x in xs]))
    assert result["path_length"] == pytest.approx(8.0)
    assert result["cusps"] == 1
    assert result["aol"] == pytest.approx(math.pi / 8.0)
    assert result["max_curvature"] == 0.0


def test_right_angle_corner() -> None:
    result = evaluate(path_of([(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2)]))
    assert result["path_length"] == pytest.approx(5.0)
    assert result["aol"] == pytest.approx((math.pi / 2) / 5.0)
    assert result["cusps"] == 1  # 90 degrees > 60 degrees


@pytest.mark.parametrize(
    ("states", "expected"),
    [
        ([], {"found": False, "path_length": 0.0, "max_curvature": None, "normalized_curvature": 0.0,
              "aol": None, "cusps": 0}),
        ([[1, 2, 0]], {"found": False, "path_length": 0.0, "max_curvature": 0.0, "normalized_curvature": 0.0,
                       "aol": None, "cusps": 0}),
        ([[0, 0, 0], [3, 4, 0]], {"found": True, "path_length": 5.0, "max_curvature": 0.0,
                                  "normalized_curvature": 0.0, "aol": 0.0, "cusps": 0}),
        ([[1, 1, 0]] * 5, {"found": True, "path_length": 0.0, "max_curvature": 0.0, "normalized_curvature": 0.0,
                           "aol": None, "cusps": 0}),
    ],
)
def test_degenerate_paths_give_json_safe_values(states: list[list[float]], expected: dict[str, object]) -> None:
    result = evaluate(states)
    for key, value in expected.items():
        assert result[key] == value, key
        assert type(result[key]) is type(value), key
    json.dumps(result, allow_nan=False)


def test_repeated_points_are_skipped_by_aol_and_cusps() -> None:
    plain = evaluate(path_of([(0, 0), (1, 0), (1, 1), (0, 1)]))
    repeated = evaluate(path_of([(0, 0), (0, 0), (1, 0), (1, 0), (1, 0), (1, 1), (0, 1), (0, 1)]))
    assert repeated["aol"] == pytest.approx(plain["aol"]) == pytest.approx(math.pi / 3)
    assert repeated["cusps"] == plain["cusps"] == 2
    assert repeated["path_length"] == plain["path_length"] == 3.0


def test_triple_rule_skips_points_closer_than_0_3_m() -> None:
    # p1 = (0, 0); (0.1, 0.05) is 0.112 m from p1 so p2 = (0.4, 0) at 0.4 m; (0.5, 0.1) is 0.141 m from p2
    # so p3 = (0.4, 0.4) at 0.4 m. The triangle has a right angle at p2, its circumscribed circle has the
    # hypotenuse 0.4·√2 as diameter: R = 0.2·√2, κ = 1/R = 3.5355; normalized = κ·(0.4 + 0.4) = 2√2.
    # Consecutive triples would instead see (0, 0), (0.1, 0.05), (0.4, 0) with a far smaller radius.
    xy = [(0.0, 0.0), (0.1, 0.05), (0.4, 0.0), (0.5, 0.1), (0.4, 0.4)]
    max_k, normalized = curvature_triples(np.array(xy))
    assert max_k == pytest.approx(1 / (0.2 * math.sqrt(2)))
    assert normalized == pytest.approx(2 * math.sqrt(2))
    # without a state >= 0.3 m beyond p2 no triple forms at all
    assert curvature_triples(np.array(xy[:4])) == (0.0, 0.0)


def test_triples_do_not_overlap() -> None:
    # triple 1 is (0,0), (1,1), (2,2) (collinear, κ = 0); the outer ++i starts triple 2 at index 3, which
    # finds no p3, so the corner at (2, 2) is never measured: Bench-MR reports max curvature 0 here
    xy = np.array([(0, 0), (1, 1), (2, 2), (3, 1), (4, 0)], dtype=float)
    assert curvature_triples(xy) == (0.0, 0.0)
    # one more state lets triple 2 = (3, 1), (4, 0), (5, 1) form: right angle, legs √2, R = 1
    max_k, normalized = curvature_triples(np.vstack([xy, [5, 1]]))
    assert max_k == pytest.approx(1.0)
    assert normalized == pytest.approx(2 * math.sqrt(2))


def test_return_trip_triple_is_skipped() -> None:
    # p1 = p3 = (0, 0): Bench-MR skips the triple ("undefined curvature") instead of reporting 1/0.5
    assert curvature_triples(np.array([(0, 0), (1, 0), (0, 0)], dtype=float)) == (0.0, 0.0)


def test_hand_computed_trajectory_matches_benchmr_definitions() -> None:
    states = path_of([(0, 0), (0.2, 0), (1, 0), (1, 1), (1, 1), (0, 1), (1, 1), (1, 2), (2, 2), (2, 3)])
    # path_length: 0.2 + 0.8 + 1 + 0 (repeat) + 1 + 1 + 1 + 1 + 1 = 7
    # triples (>= 0.3 m): i=0: p1 (0,0), p2 skips (0.2,0) -> (1,0), p3 (1,1): right angle at (1,0),
    #   hypotenuse √2 is a diameter, κ = 2/√2 = √2, normalized += √2·(1 + 1); next i = 4
    # i=4: p1 (1,1), p2 (0,1), p3 (1,1) = p1 -> skipped; next i = 7
    # i=7: p1 (1,2), p2 (2,2), p3 (2,3): right angle again, κ = √2, normalized += 2√2; next i = 10, done
    #   -> max_curvature √2 = 1.41421, normalized_curvature 4√2 = 5.65685
    # AOL: duplicates removed, segment headings 0, 0, π/2, π, 0, π/2, 0, π/2; |changes| 0, π/2, π/2, π,
    #   π/2, π/2, π/2 sum to 7π/2 -> aol = (7π/2)/7 = π/2; cusps (> π/3): the six non-zero changes
    result = evaluate(states)
    assert result["path_length"] == pytest.approx(7.0)
    assert result["max_curvature"] == pytest.approx(math.sqrt(2))
    assert result["normalized_curvature"] == pytest.approx(4 * math.sqrt(2))
    assert result["aol"] == pytest.approx(math.pi / 2)
    assert result["cusps"] == 6
    assert benchmr_curvature(states[:, :2]) == pytest.approx((math.sqrt(2), 4 * math.sqrt(2)))
    assert benchmr_aol_and_cusps(states[:, :2]) == pytest.approx((math.pi / 2, 6))


def test_matches_literal_port_of_benchmr_on_random_paths() -> None:
    rng = np.random.default_rng(7)
    for _ in range(40):
        n = int(rng.integers(3, 120))
        steps = rng.normal(scale=rng.choice([0.05, 0.3, 1.0]), size=(n, 2))
        steps[rng.random(n) < 0.1] = 0.0  # some repeated points
        xy = 3.0 + np.cumsum(steps, axis=0)
        result = evaluate(np.column_stack([xy, np.zeros(n)]))
        max_k, normalized = benchmr_curvature(xy)
        assert result["max_curvature"] == pytest.approx(max_k, rel=1e-7)
        assert result["normalized_curvature"] == pytest.approx(normalized, rel=1e-7)
        aol, cusps = benchmr_aol_and_cusps(xy)
        assert result["aol"] == pytest.approx(aol, rel=1e-12)
        assert result["cusps"] == cusps


def test_axis_aligned_collinear_triples_count_as_straight() -> None:
    # Bench-MR's closed-form centre is 0/0 here, which poisons its normalized curvature with NaN
    xy = np.array([(0, 0), (1, 0), (2, 0)], dtype=float)
    assert math.isnan(benchmr_curvature(xy)[1])
    assert curvature_triples(xy) == (0.0, 0.0)


def test_bad_states_raise_value_error() -> None:
    with pytest.raises(ValueError, match="states"):
        evaluate([[0, 0], [1, 1]])
    with pytest.raises(ValueError, match="finite"):
        evaluate([[0, 0, 0], [math.nan, 1, 0]])


# ----------------------------------------------------------------------------------------------------------
# scenario metrics


def test_without_scenario_scenario_fields_are_none() -> None:
    result = evaluate([[1, 1, 0], [2, 1, 0]])
    for key in ("exact", "collision_free", "mean_clearance", "min_clearance", "max_clearance"):
        assert result[key] is None


def test_exact_uses_position_and_heading_tolerances() -> None:
    scenario = disc_scenario(goal=Pose(9.0, 5.0, math.pi), tolerance=GoalTolerance(position=0.1, heading=0.1))

    def exact(last: tuple[float, float, float]) -> object:
        return evaluate([[8.0, 5.0, 0.0], list(last)], scenario)["exact"]

    assert exact((9.05, 5.05, math.pi - 0.05)) is True
    assert exact((9.0, 5.0, -math.pi + 0.05)) is True  # heading compared across the ±π seam
    assert exact((9.0, 5.11, math.pi)) is False
    assert exact((9.0, 5.0, math.pi - 0.2)) is False
    assert evaluate([[9.0, 5.0, math.pi]], scenario)["exact"] is False  # one state: no path found


def test_clearance_statistics_over_the_states() -> None:
    # distances to the unit disc at (5, 5): 2, 3 and 1
    result = evaluate(path_of([(2, 5), (1, 5), (5, 7)]), disc_scenario())
    assert result["min_clearance"] == pytest.approx(1.0)
    assert result["max_clearance"] == pytest.approx(3.0)
    assert result["mean_clearance"] == pytest.approx(2.0)
    assert result["collision_free"] is True


def test_collision_between_free_states_is_found_by_densifying() -> None:
    scenario = disc_scenario()
    states = path_of([(2, 5), (8, 5)])  # both free; the straight segment crosses the disc
    assert bool(np.all(scenario.collision_checker.are_free(states)))
    assert evaluate(states, scenario)["collision_free"] is False
    detour = path_of([(2, 5), (2, 7), (8, 7), (8, 5)])
    assert evaluate(states, scenario, dense_states=densify_straight(detour, 0.1))["collision_free"] is True
    assert evaluate([], scenario)["collision_free"] is False
    assert evaluate([], scenario)["mean_clearance"] is None


def test_densify_straight_spacing_and_shortest_yaw_arc() -> None:
    states = np.array([[0.0, 0.0, 3.0], [1.0, 0.0, -3.0], [1.0, 0.0, -3.0], [1.0, 2.0, 0.0]])
    dense = densify_straight(states, 0.1)
    steps = np.hypot(*np.diff(dense[:, :2], axis=0).T)
    assert steps.max() <= 0.1 + 1e-12
    for state in states:
        assert np.any(np.all(np.isclose(dense, state), axis=1))
    assert np.array_equal(dense[-1], states[-1])
    first = dense[np.isclose(dense[:, 1], 0.0) & (dense[:, 0] < 1.0)]
    # 3 -> -3 turns by 2π - 6 = 0.28 rad through ±π, never through 0
    assert np.all(np.abs(first[:, 2]) > 2.9)
    # a turn on the spot is subdivided when the footprint has a radius
    spin = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert len(densify_straight(spin, 0.1)) == 2
    assert len(densify_straight(spin, 0.1, rotation_radius=2.0)) == 21
    with pytest.raises(ValueError, match="max_step"):
        densify_straight(states, 0.0)
