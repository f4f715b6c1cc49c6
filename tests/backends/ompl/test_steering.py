"""Steer functions against OMPL's spaces: analytic distances, Reeds-Shepp vs Dubins, interpolation, OMPL's
resampling; the OMPL spaces of nearest-neighbour metrics.

Everything that touches OMPL runs in a forked child, so this pytest process never creates an OMPL object.
"""

from __future__ import annotations

import math
import pickle
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from limits import CHILD_HARD_LIMIT_S
from omegaconf import OmegaConf

from benchmr.backends.ompl.steering import ompl_yaw, state_space
from benchmr.components import CONF_DIR, build
from benchmr.environments.base import Bounds
from benchmr.isolation import run_isolated
from benchmr.steering.base import SteerFunction
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.linear import LinearSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

RADIUS = 2.5  # m
STEERS: dict[str, Callable[[], SteerFunction]] = {
    "linear": LinearSteer,
    "dubins": lambda: DubinsSteer(RADIUS),
    "reeds_shepp": lambda: ReedsSheppSteer(RADIUS),
}


def in_child(target: Callable[[], Any]) -> Any:
    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
    assert outcome.status == "ok", outcome.message
    return outcome.value


def test_flags() -> None:
    assert (LinearSteer().reverses, LinearSteer().symmetric) == (False, True)
    assert (DubinsSteer(1.0).reverses, DubinsSteer(1.0).symmetric) == (False, False)
    assert (ReedsSheppSteer(1.0).reverses, ReedsSheppSteer(1.0).symmetric) == (True, True)


@pytest.mark.parametrize("radius", [0.0, -1.0, math.nan, math.inf])
@pytest.mark.parametrize("cls", [DubinsSteer, ReedsSheppSteer])
def test_turning_radius_must_be_positive(cls: type[SteerFunction], radius: float) -> None:
    with pytest.raises(ValueError, match="turning_radius must be a finite number > 0"):
        cls(radius)  # type: ignore[call-arg]


def test_ompl_yaw_range() -> None:
    assert ompl_yaw(math.pi) == -math.pi
    assert ompl_yaw(-math.pi) == -math.pi
    assert ompl_yaw(math.nextafter(-math.pi, -math.inf)) < math.pi
    assert ompl_yaw(7.0) == pytest.approx(7.0 - 2 * math.pi)


def test_analytic_distances() -> None:
    def target() -> dict[str, float]:
        linear, dubins, rs = LinearSteer(), DubinsSteer(RADIUS), ReedsSheppSteer(RADIUS)
        half_turn = (np.array([0.0, 0.0, 0.0]), np.array([0.0, 2 * RADIUS, math.pi]))
        aligned = (np.array([1.0, 2.0, 0.7]), np.array([1.0 + 6.0 * math.cos(0.7), 2.0 + 6.0 * math.sin(0.7), 0.7]))
        return {
            "linear": linear.distance(np.array([0.0, 0.0, 0.0]), np.array([3.0, 4.0, math.pi / 2])),
            "linear_wrap": linear.distance(np.array([0.0, 0.0, 3.0]), np.array([0.0, 0.0, -3.0])),
            "dubins_half_turn": dubins.distance(*half_turn),
            "dubins_back": dubins.distance(np.array([0.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0])),
            "rs_back": rs.distance(np.array([0.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0])),
            **{f"{name}_aligned": steer.distance(*aligned) for name, steer in
               (("linear", linear), ("dubins", dubins), ("rs", rs))},
        }

    d = in_child(target)
    assert d["linear"] == pytest.approx(5.0 + 0.5 * math.pi / 2)  # ‖Δp‖ + 0.5·|Δθ|
    assert d["linear_wrap"] == pytest.approx(0.5 * (2 * math.pi - 6.0))  # the shortest arc across ±π
    assert d["dubins_half_turn"] == pytest.approx(math.pi * RADIUS)  # a half circle
    assert d["rs_back"] == pytest.approx(1.0)  # Reeds-Shepp reverses straight back
    assert d["dubins_back"] > 2 * math.pi * RADIUS  # forward only: a full loop at least
    for name in ("linear", "dubins", "rs"):
        assert d[f"{name}_aligned"] == pytest.approx(6.0)


def test_reeds_shepp_is_never_longer_than_dubins_and_dubins_is_asymmetric() -> None:
    rng = np.random.default_rng(4)
    pairs = np.column_stack([rng.uniform(-10, 10, (300, 2)), rng.uniform(-math.pi, math.pi, 300),
                             rng.uniform(-10, 10, (300, 2)), rng.uniform(-math.pi, math.pi, 300)])

    def target() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        dubins, rs = DubinsSteer(RADIUS), ReedsSheppSteer(RADIUS)
        d_ab = np.array([dubins.distance(p[:3], p[3:]) for p in pairs])
        d_ba = np.array([dubins.distance(p[3:], p[:3]) for p in pairs])
        r_ab = np.array([rs.distance(p[:3], p[3:]) for p in pairs])
        return d_ab, d_ba, r_ab

    d_ab, d_ba, r_ab = in_child(target)
    euclid = np.hypot(pairs[:, 3] - pairs[:, 0], pairs[:, 4] - pairs[:, 1])
    assert np.all(r_ab <= d_ab + 1e-9)
    assert np.all(r_ab <= d_ba + 1e-9)  # Reeds-Shepp may drive the reversed Dubins path backwards
    assert np.all(r_ab >= euclid - 1e-9)
    assert np.any(np.abs(d_ab - d_ba) > 1e-3)


@pytest.mark.parametrize("name", list(STEERS))
def test_interpolation_ends_and_yaw_range(name: str) -> None:
    a, b = np.array([1.0, 1.0, 3.0]), np.array([6.0, 4.0, -3.0])

    def target() -> tuple[np.ndarray, float]:
        steer = STEERS[name]()
        poses = steer.interpolate(a, b, np.linspace(0.0, 1.0, 101))
        return poses, steer.distance(a, b)

    poses, length = in_child(target)
    np.testing.assert_allclose(poses[0], a, atol=1e-9)
    np.testing.assert_allclose(poses[-1], b, atol=1e-9)
    assert np.all((poses[:, 2] >= -math.pi) & (poses[:, 2] < math.pi))
    steps = np.hypot(np.diff(poses[:, 0]), np.diff(poses[:, 1]))
    if name != "linear":  # the curve's samples are equally spaced along its length
        assert steps.sum() == pytest.approx(length, rel=1e-3)
    else:
        np.testing.assert_allclose(poses[:, :2], a[:2] + np.linspace(0, 1, 101)[:, None] * (b[:2] - a[:2]))
        heading_change = (poses[50, 2] - 3.0 + math.pi) % (2 * math.pi) - math.pi
        assert heading_change == pytest.approx(0.5 * (2 * math.pi - 6.0))  # half the short arc through ±π


@pytest.mark.parametrize("name", list(STEERS))
def test_resample_matches_ompl_path_interpolate(name: str) -> None:
    waypoints = np.array([[2.0, 2.0, 0.0], [12.0, 3.0, 1.0], [10.0, 12.0, 3.1], [3.0, 9.0, -2.0], [4.0, 4.0, 0.3]])

    def target() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        from ompl import base as ob
        from ompl import geometric as og

        steer = STEERS[name]()
        space = state_space(steer, Bounds(0.0, 0.0, 20.0, 20.0))
        space_information = ob.SpaceInformation(space)
        space_information.setStateValidityChecker(lambda state: True)
        space_information.setup()

        def ompl_interpolated(rows: np.ndarray, count: int) -> np.ndarray:
            path = og.PathGeometric(space_information)
            state = space.allocState()
            for x, y, yaw in rows:
                state.setX(x)
                state.setY(y)
                state.setYaw(yaw)
                path.append(state)
            path.interpolate(count)
            return np.array([(s.getX(), s.getY(), s.getYaw()) for s in path.getStates()])

        return (steer.resample(waypoints, 500), ompl_interpolated(waypoints, 500),
                steer.resample(waypoints, 3), ompl_interpolated(waypoints, 3))

    ours, theirs, ours_short, theirs_short = in_child(target)
    assert ours.shape == theirs.shape and len(ours) == 500
    np.testing.assert_allclose(ours[:, :2], theirs[:, :2], atol=1e-9)
    yaw_difference = (ours[:, 2] - theirs[:, 2] + math.pi) % (2 * math.pi) - math.pi
    np.testing.assert_allclose(yaw_difference, 0.0, atol=1e-9)
    np.testing.assert_allclose(ours_short, theirs_short, atol=1e-12)  # more waypoints than asked: unchanged


def test_state_space_is_the_nearest_metric_fresh_and_bounded() -> None:
    def target() -> tuple[list[float], list[float], bool, float, float, bytes]:
        steer = ReedsSheppSteer(RADIUS)
        a, b = np.array([0.0, 0.0, 0.0]), np.array([5.0, 5.0, 1.0])
        space = state_space(steer, Bounds(-1.0, 2.0, 30.0, 40.0))
        other = state_space(steer)
        bounds = space.getBounds()
        start, goal = space.allocState(), space.allocState()
        for state, pose in ((start, a), (goal, b)):
            state.setX(pose[0]), state.setY(pose[1]), state.setYaw(pose[2])
        return (list(bounds.low), list(bounds.high), space is not other, steer.distance(a, b),
                space.distance(start, goal), pickle.dumps(steer))

    low, high, fresh, ours, theirs, pickled = in_child(target)
    assert low == [-1.0, 2.0] and high == [30.0, 40.0]
    assert fresh and ours == theirs  # the Reeds-Shepp metric is exact: OMPL's space measures the same
    copy = pickle.loads(pickled)
    assert isinstance(copy, ReedsSheppSteer) and copy.turning_radius == RADIUS


@pytest.mark.parametrize("name", list(STEERS))
def test_steer_yaml_builds_with_the_robot_turning_radius(name: str) -> None:
    node = OmegaConf.load(CONF_DIR / "steer" / f"{name}.yaml")
    cfg = OmegaConf.create({"robot": {"turning_radius": 3.5}, "steer": node})
    steer = build(cfg.steer, "steer", name)
    assert isinstance(steer, SteerFunction) and steer.name == name
    assert steer.nearest_metric.exact
    if name != "linear":
        assert steer.turning_radius == 3.5  # type: ignore[attr-defined]
