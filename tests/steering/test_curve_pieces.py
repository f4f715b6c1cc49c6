"""Faithful records: every steer function says what its curve a→b is (word and pieces), and an independent
integration of those pieces rebuilds the curve the motion check sampled, also where two words tie in length.

The rebuild (``steering/rebuild_edges.py``) shares no code with benchmr's kernels: arcs and straights in closed
form, clothoids by adaptive quadrature (scipy), pose blends by linear interpolation.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import Composer
from steering.rebuild_edges import STEP, Rebuilt, pose_error, wrap

from benchmr.components import CONF_DIR, build
from benchmr.core.path import describes_its_curves, edge_records
from benchmr.dynamics.steer import KinematicCarSteer, KinematicSingleTrackSteer
from benchmr.records import EDGE_FIELDS, read_record
from benchmr.run import run
from benchmr.steering.base import SteerFunction
from benchmr.steering.cc_dubins import CCDubinsSteer
from benchmr.steering.cc_reeds_shepp import CCReedsSheppSteer
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.hc_reeds_shepp import HCReedsSheppSteer
from benchmr.steering.linear import LinearSteer
from benchmr.steering.posq import PosqSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

#: every shipped steer option, with Bench-MR's parameters (a 4 m turning radius; κ = σ = 0.2)
STEERS: dict[str, SteerFunction] = {
    "linear": LinearSteer(),
    "dubins": DubinsSteer(4.0),
    "reeds_shepp": ReedsSheppSteer(4.0),
    "cc_dubins": CCDubinsSteer(kappa=0.2, sigma=0.2),
    "cc_reeds_shepp": CCReedsSheppSteer(kappa=0.2, sigma=0.2),
    "hc_reeds_shepp": HCReedsSheppSteer(kappa=0.2, sigma=0.2),
    "hcpm_reeds_shepp": HCReedsSheppSteer(kappa=0.2, sigma=0.2, start_curvature="+max", goal_curvature="-max"),
    "hcmp_reeds_shepp": HCReedsSheppSteer(kappa=0.2, sigma=0.2, start_curvature="-max", goal_curvature="+max"),
    "hcpp_reeds_shepp": HCReedsSheppSteer(kappa=0.2, sigma=0.2, start_curvature="+max", goal_curvature="+max"),
    "posq": PosqSteer(),
    "kinematic_car": KinematicCarSteer(),
    "kinematic_single_track": KinematicSingleTrackSteer(),
}
#: how each samples its curve for the motion check: at equal fractions of the whole curve, or piece by piece
PIECEWISE_SAMPLED = {"posq", "kinematic_car", "kinematic_single_track"}
TOLERANCE = 1e-6  # m and rad


def _pairs(seed: int, count: int) -> list[tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    pairs = [(np.array([*rng.uniform(-10, 10, 2), rng.uniform(-math.pi, math.pi)]),
              np.array([*rng.uniform(-10, 10, 2), rng.uniform(-math.pi, math.pi)])) for _ in range(count)]
    a = np.array([1.0, 2.0, 0.3])
    ahead, turn = np.array([3 * math.cos(0.3), 3 * math.sin(0.3), 0.0]), np.array([0.0, 0.0, 2.0])
    pairs += [(a, a.copy()), (a, a + ahead), (a, a - ahead), (a, a + turn)]  # identical, ahead, behind, on the spot
    return pairs


# --- tests --------------------------------------------------------------------------------------------------------


def test_every_shipped_steer_function_is_covered_and_describes_its_curves() -> None:
    assert set(STEERS) == {path.stem for path in (CONF_DIR / "steer").glob("*.yaml")}
    assert all(describes_its_curves(steer) for steer in STEERS.values())


@pytest.mark.parametrize("name", sorted(STEERS))
def test_pieces_rebuild_the_curve_the_motion_check_samples(name: str) -> None:
    steer = STEERS[name]
    worst_interpolated = worst_sampled = 0.0
    for a, b in _pairs(seed=len(name), count=25):
        if name == "posq" and a[0] == b[0] and a[1] == b[1]:
            continue  # POSQ does not turn on the spot: its roll-out ends at once, its interpolation jumps to b
        edges = edge_records(steer, np.array([a, b]))
        assert edges is not None and len(edges) == 1
        [edge] = edges
        assert set(edge) == set(EDGE_FIELDS) and edge["pieces"] is not None
        assert edge["start"] == a.tolist() and edge["end"] == b.tolist()
        rebuilt = Rebuilt(edge)
        np.testing.assert_allclose(rebuilt.joints[-1][:2], b[:2], atol=TOLERANCE)  # the pieces end at b
        assert abs(wrap(rebuilt.joints[-1][2] - b[2])) <= TOLERANCE
        if not rebuilt.blends:
            assert sum(abs(p["length"]) for p in edge["pieces"]) == pytest.approx(edge["distance"], abs=1e-9)
        fractions = np.linspace(0.0, 1.0, 41)
        worst_interpolated = max(worst_interpolated,
                                 pose_error(rebuilt.at_fractions(fractions), steer.interpolate(a, b, fractions)))
        sampled = steer.curve(a, b, STEP)  # the kernel's own sampling, as the motion check runs it
        expected = rebuilt.sampled_as_checked(name in PIECEWISE_SAMPLED, len(sampled) - 1)
        worst_sampled = max(worst_sampled, pose_error(expected, sampled))
    assert worst_interpolated <= TOLERANCE and worst_sampled <= TOLERANCE, (worst_interpolated, worst_sampled)


def test_a_tie_between_two_words_stores_the_word_the_checker_used() -> None:
    """Reeds-Shepp's CCSC and CSCC words tie in length for this pair; rounding the goal to 1e-6 (as the record's
    waypoints are) picks the other word, a curve several metres away. The edge keeps the checked word."""
    steer = STEERS["reeds_shepp"]
    a = np.array([10.0, 5.0, 0.0])
    b = np.array([-1.9999981699824576, 5.0000018476447385, 3.1415927455431594])
    rounded = np.round(b, 6)
    assert abs(steer.distance(a, b) - steer.distance(a, rounded)) < 1e-6  # a tie, to rounding
    edges = edge_records(steer, np.array([a, b]))
    assert edges is not None
    [edge] = edges
    checked = steer.curve(a, b, STEP)
    rebuilt = Rebuilt(edge).sampled_as_checked(False, len(checked) - 1)
    assert pose_error(rebuilt, checked) <= TOLERANCE
    re_steered = steer.curve(a, rounded, STEP)
    assert len(re_steered) == len(checked)
    assert pose_error(re_steered, checked) > 1.0  # re-steering the rounded waypoint: another curve
    assert edge["word"] == "L-S-L-R+" != steer.pieces(a, rounded).word  # type: ignore[union-attr]


class _PythonSteer(SteerFunction):
    """A plug-in steer function without pieces."""

    name = "python_straight"

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        return float(np.hypot(b[0] - a[0], b[1] - a[1]))

    def interpolate(self, a: np.ndarray, b: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        return np.asarray(a) + np.outer(fractions, np.asarray(b) - np.asarray(a))


class _ChangedReedsShepp(ReedsSheppSteer):
    """A plug-in that changes a shipped steer function's curves but inherits its pieces."""

    def interpolate(self, a: np.ndarray, b: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        return _PythonSteer().interpolate(a, b, fractions)


def test_steer_functions_that_do_not_describe_their_curves_store_null() -> None:
    waypoints = np.array([[0.0, 0.0, 0.0], [3.0, 1.0, 0.5]])
    assert edge_records(_PythonSteer(), waypoints) is None
    assert edge_records(_ChangedReedsShepp(2.0), waypoints) is None
    assert edge_records(ReedsSheppSteer(2.0), waypoints) is not None


class _FromEdges(SteerFunction):
    """The record's edges as a steer function: to resample the stored path as Bench-MR does."""

    def __init__(self, edges: list[dict[str, Any]]) -> None:
        self.edges = {(tuple(e["start"]), tuple(e["end"])): e for e in edges}

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        return float(self.edges[tuple(a), tuple(b)]["distance"])

    def interpolate(self, a: np.ndarray, b: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        return Rebuilt(self.edges[tuple(a), tuple(b)]).at_fractions(fractions)


@pytest.mark.parametrize("steer", ["reeds_shepp", "hc_reeds_shepp"])
def test_a_records_edges_rebuild_its_checked_curves_and_its_trajectory(compose_run: Composer, tmp_path: Path,
                                                                         steer: str) -> None:
    cfg, choices = compose_run("env=random_indoor", "robot=car", "planner=rrt", f"steer={steer}",
                               "smoother=shortcut", "time_limit=30", "seed=3")
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "solved", record["message"]
    assert read_record(tmp_path / "record.json") == record
    steer_function = build(cfg.steer, "steer", steer)
    for variant in ("raw", "smoothed"):
        path = record["paths"][variant]
        edges = path["edges"]
        assert path["kind"] == "waypoints" and len(edges) == len(path["waypoints"]) - 1 >= 1
        for edge, waypoint in zip(edges, path["waypoints"], strict=False):
            assert edge["steer"] == steer
            np.testing.assert_allclose(edge["start"], waypoint, atol=5e-7)  # the stored waypoints are rounded
        assert all(e["end"] == f["start"] for e, f in itertools.pairwise(edges))
        for edge in edges:
            a, b = np.array(edge["start"]), np.array(edge["end"])
            checked = steer_function.curve(a, b, STEP)
            assert pose_error(Rebuilt(edge).sampled_as_checked(False, len(checked) - 1), checked) <= TOLERANCE
        exact = np.array([edges[0]["start"], *(e["end"] for e in edges)])
        resampled = _FromEdges(edges).resample(exact, len(path["trajectory"]))
        assert pose_error(resampled, np.array(path["trajectory"])) <= TOLERANCE  # rounding 5e-7 included
