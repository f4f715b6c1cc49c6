"""CC-Dubins, CC-Reeds-Shepp and HC-Reeds-Shepp: exact ends, bounded curvature and sharpness, lengths against
Dubins and Reeds-Shepp, and the known bugs of the reference library (steering-notes.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmr.steering.cc_dubins import CCDubinsSteer
from benchmr.steering.cc_reeds_shepp import CCReedsSheppSteer
from benchmr.steering.clothoid import ContinuousCurvatureSteer, clothoid_xy
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.hc_reeds_shepp import HCReedsSheppSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

KAPPA = SIGMA = 0.2
FAMILIES = [CCDubinsSteer, CCReedsSheppSteer, HCReedsSheppSteer]


def _pairs(count: int, seed: int = 0, area: float = 50.0) -> list[tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    pairs = []
    for _ in range(count):
        a = np.r_[rng.uniform(0, area, 2), rng.uniform(-math.pi, math.pi)]
        b = np.r_[rng.uniform(0, area, 2), rng.uniform(-math.pi, math.pi)]
        pairs.append((a, b))
    return pairs


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _check_curve(steer: ContinuousCurvatureSteer, a: np.ndarray, b: np.ndarray, kappa: float,
                 sigma: float, hybrid: bool, start_curvature: float = 0.0, goal_curvature: float = 0.0) -> None:
    """Exact ends, |curvature| <= kappa, |dcurvature/ds| <= sigma between cusps, the end curvatures (1/m) asked
    for; CC: curvature 0 at every cusp; HC: at each cusp at least one side at full curvature."""
    states = steer.states(a, b, 0.01)
    assert np.array_equal(states[0, :3], a) and np.array_equal(states[-1, :3], b)
    assert np.all(np.abs(states[:, 3]) <= kappa * (1 + 1e-6))
    step = np.hypot(*np.diff(states[:, :2], axis=0).T)
    arc_step = steer.distance(a, b) / max(len(states) - 1, 1)  # the samples are equally spaced along the curve
    cusp = np.diff(states[:, 4]) != 0
    smooth = ~cusp & (step > 1e-9)
    # the heading really turns at the reported curvature (finite differences, away from cusps)
    turn = np.abs(_wrap(np.diff(states[:, 2])))
    assert np.all(turn[smooth] <= kappa * step[smooth] * (1 + 1e-3) + 1e-9)
    rate = np.abs(np.diff(states[:, 3]))
    assert np.all(rate[smooth] <= sigma * step[smooth] * (1 + 1e-3) + 1e-9)
    if not hybrid:  # CC: curvature 0 at both ends and at every cusp
        assert abs(states[0, 3]) < 1e-9 and abs(states[-1, 3]) < 1e-9
        if cusp.any():
            at = np.flatnonzero(cusp)
            assert np.all(np.abs(states[at, 3]) <= sigma * arc_step + 1e-9)
    else:  # HC: the asked end curvatures, continuous except at cusps, where one side (or both) is at +-kappa
        assert abs(states[0, 3] - start_curvature) < 1e-9 and abs(states[-1, 3] - goal_curvature) < 1e-9
        at = np.flatnonzero(cusp)
        for i in at:
            full = [abs(abs(states[j, 3]) - kappa) <= sigma * arc_step + 1e-9 for j in (i, i + 1)]
            assert any(full)


def test_clothoid_matches_the_fresnel_integrals() -> None:
    scipy_special = pytest.importorskip("scipy.special")
    for t in (0.1, 0.7, 1.5, 3.0, 6.0):
        s_ref, c_ref = scipy_special.fresnel(t)
        c, s = clothoid_xy(math.pi, t)
        assert abs(c - c_ref) < 1e-13 and abs(s - s_ref) < 1e-13


@pytest.mark.parametrize("family", FAMILIES)
def test_curves_are_exact_at_both_ends_with_bounded_curvature_and_sharpness(family: type) -> None:
    steer = family(kappa=KAPPA, sigma=SIGMA)
    for a, b in _pairs(120):
        _check_curve(steer, a, b, KAPPA, SIGMA, hybrid=family is HCReedsSheppSteer)
        length = steer.distance(a, b)
        states = steer.states(a, b, 0.005)
        polyline = np.sum(np.hypot(*np.diff(states[:, :2], axis=0).T))
        assert polyline <= length + 1e-9 and polyline >= length - 0.01


@pytest.mark.parametrize("family", FAMILIES)
def test_sharper_turns_and_other_curvatures_also_hold_their_bounds(family: type) -> None:
    for kappa, sigma in ((1.0, 0.3), (0.25, 5.0)):
        steer = family(kappa=kappa, sigma=sigma)
        for a, b in _pairs(40, seed=3, area=12.0):
            _check_curve(steer, a, b, kappa, sigma, hybrid=family is HCReedsSheppSteer)


@pytest.mark.parametrize("family", [CCReedsSheppSteer, HCReedsSheppSteer])
def test_cc_and_hc_reeds_shepp_are_never_shorter_than_reeds_shepp(family: type) -> None:
    steer, reference = family(kappa=KAPPA, sigma=SIGMA), ReedsSheppSteer(1 / KAPPA)
    for a, b in _pairs(300, seed=1) + _pairs(200, seed=2, area=8.0):
        assert steer.distance(a, b) >= reference.distance(a, b) * (1 - 1e-12)


def test_cc_dubins_is_never_shorter_than_dubins() -> None:
    steer, reference = CCDubinsSteer(kappa=KAPPA, sigma=SIGMA), DubinsSteer(1 / KAPPA)
    for a, b in _pairs(300, seed=1) + _pairs(200, seed=2, area=8.0):
        assert steer.distance(a, b) >= reference.distance(a, b) * (1 - 1e-12)


@pytest.mark.parametrize(("family", "reference"), [(CCDubinsSteer, DubinsSteer), (CCReedsSheppSteer, ReedsSheppSteer),
                                                   (HCReedsSheppSteer, ReedsSheppSteer)])
def test_lengths_approach_dubins_and_reeds_shepp_as_sharpness_grows(family: type, reference: type) -> None:
    pairs = _pairs(200, seed=4) + _pairs(200, seed=5, area=10.0)
    base = np.array([reference(1 / KAPPA).distance(a, b) for a, b in pairs])
    gaps = []
    for sigma in (0.2, 2.0, 20.0, 1e3, 1e5):
        steer = family(kappa=KAPPA, sigma=sigma)
        lengths = np.array([steer.distance(a, b) for a, b in pairs])
        gaps.append(float(np.max(lengths / base - 1)))
    assert gaps[-1] < 1e-5
    assert gaps[-2] < 1e-3
    assert np.mean(gaps[:2]) > gaps[-1]


def test_cc_reeds_shepp_is_symmetric() -> None:
    steer = CCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA)
    for a, b in _pairs(100, seed=6):
        assert steer.distance(a, b) == pytest.approx(steer.distance(b, a), rel=1e-9)


@pytest.mark.parametrize("family", FAMILIES)
def test_u_turns_and_large_deflections_do_not_loop(family: type) -> None:
    """steering_functions #4/#5 (extra loops in U-turns) and #6 (deflections beyond about 1.46 pi): the CC
    curve stays within its clothoids' overhead of the Dubins / Reeds-Shepp curve, no extra loop (2 pi r)."""
    steer = family(kappa=KAPPA, sigma=SIGMA)
    reference = (DubinsSteer if family is CCDubinsSteer else ReedsSheppSteer)(1 / KAPPA)
    for offset in (12.0, 15.0, 25.0):
        a, b = np.array([0.0, 0.0, 0.0]), np.array([0.0, offset, math.pi])
        assert steer.distance(a, b) < reference.distance(a, b) + 2 * KAPPA / SIGMA
        _check_curve(steer, a, b, KAPPA, SIGMA, hybrid=family is HCReedsSheppSteer)
    for deflection in np.linspace(1.3 * math.pi, 1.99 * math.pi, 8):
        for a, b in ((np.array([0.0, 0.0, 0.0]), np.array([30.0, 5.0, deflection])),
                     (np.array([0.0, 0.0, 0.0]), np.array([3.0, 1.0, deflection]))):
            assert steer.distance(a, b) < reference.distance(a, b) + math.pi / KAPPA
            _check_curve(steer, a, b, KAPPA, SIGMA, hybrid=family is HCReedsSheppSteer)


@pytest.mark.parametrize("family", FAMILIES)
def test_identical_and_nearly_identical_poses(family: type) -> None:
    """Reeds-Shepp numerics (PythonRobotics #1414): identical poses give 0, nearly identical a finite curve."""
    steer = family(kappa=KAPPA, sigma=SIGMA)
    a = np.array([3.0, 4.0, 0.5])
    assert steer.distance(a, a) == 0.0
    assert np.array_equal(steer.curve(a, a, 0.1), np.array([a, a]))
    for delta in (1e-12, 1e-7, 1e-4):
        b = a + np.array([delta, -delta, delta])
        assert math.isfinite(steer.distance(a, b))
        _check_curve(steer, a, b, KAPPA, SIGMA, hybrid=family is HCReedsSheppSteer)
    turned = a + np.array([0.0, 0.0, 2 * math.pi])
    assert steer.distance(a, turned) == 0.0


def test_hc_curvature_is_continuous_at_the_ends_and_jumps_only_at_cusps() -> None:
    """steering_functions #3 (zero-length turns at the ends) and #20 (curvature jumps at cusps)."""
    steer = HCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA)
    jumps = 0
    for a, b in _pairs(200, seed=7, area=15.0):
        states = steer.states(a, b, 0.01)
        step = np.hypot(*np.diff(states[:, :2], axis=0).T)
        change = np.abs(np.diff(states[:, 3]))
        cusp = np.diff(states[:, 4]) != 0
        assert np.all(change[~cusp] <= SIGMA * step[~cusp] * (1 + 1e-3) + 1e-9)
        jumps += int(np.sum(change[cusp] > 2 * SIGMA * 0.01))
    assert jumps > 0  # HC does jump at (some) cusps, between +-kappa, where the car stands still


def test_bad_parameters_name_the_key() -> None:
    with pytest.raises(ValueError, match="sigma"):
        CCReedsSheppSteer(kappa=0.2, sigma=0.0)
    with pytest.raises(ValueError, match="kappa"):
        CCDubinsSteer(kappa=-1.0)
    with pytest.raises(ValueError, match="turning_radius"):
        HCReedsSheppSteer()
    assert CCDubinsSteer(turning_radius=4.0).kappa == 0.25
