"""CC- and HC-Reeds-Shepp are their families' shortest curves: never longer than the exhaustive reference
(benchmr/steering/reference_clothoid.py: every word, every solution, found by search), the pairs where the
``steering_functions`` library (Bench-MR's pinned 2618d42) found a shorter valid curve than benchmr did, HC's end
curvatures, and the CC-Dubins U-turn band that needs a loop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from steering.test_cc_curves import _check_curve, _pairs

from benchmr.steering.cc_dubins import CCDubinsSteer
from benchmr.steering.cc_reeds_shepp import CCReedsSheppSteer
from benchmr.steering.clothoid import P_XO, P_YO, ContinuousCurvatureSteer
from benchmr.steering.hc_reeds_shepp import HCReedsSheppSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer
from benchmr.steering.reference_clothoid import Reference

KAPPA = SIGMA = 0.2
NAMES = {0: 0, 1: "+max", -1: "-max"}


def _steer(hybrid: bool, start: int = 0, goal: int = 0) -> ContinuousCurvatureSteer:
    if not hybrid:
        return CCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA)
    return HCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA, start_curvature=NAMES[start], goal_curvature=NAMES[goal])


def _never_longer_than_the_reference(hybrid: bool, start: int, goal: int, count: int, seed: int,
                                     checked: int) -> None:
    steer = _steer(hybrid, start, goal)
    reference = Reference(KAPPA, SIGMA, hybrid, start, goal)
    equal = 0
    for i, (a, b) in enumerate(_pairs(count // 2, seed=seed) + _pairs(count - count // 2, seed=seed + 1, area=10.0)):
        length, best = steer.distance(a, b), reference.distance(a, b)
        assert length <= best * (1 + 1e-9), (a.tolist(), b.tolist(), length, best)
        equal += abs(length - best) <= 1e-9 * best
        if i < checked:
            _check_curve(steer, a, b, KAPPA, SIGMA, hybrid, start * KAPPA, goal * KAPPA)
    # the reference finds benchmr's curve too (else it would search another family)
    assert equal == count


@pytest.mark.parametrize(("hybrid", "start", "goal", "count"), [(False, 0, 0, 60), (True, 0, 0, 60),
                                                                 (True, 1, -1, 30), (True, -1, -1, 30)])
def test_never_longer_than_the_exhaustive_reference(hybrid: bool, start: int, goal: int, count: int) -> None:
    _never_longer_than_the_reference(hybrid, start, goal, count, seed=21, checked=20)


@pytest.mark.slow
@pytest.mark.parametrize(("hybrid", "start", "goal"), [(False, 0, 0), (True, 0, 0), (True, 1, -1), (True, -1, 1),
                                                        (True, 1, 1)])
def test_never_longer_than_the_exhaustive_reference_on_10000_pairs(hybrid: bool, start: int, goal: int) -> None:
    _never_longer_than_the_reference(hybrid, start, goal, 10_000, seed=1000, checked=300)


# Pairs where steering_functions (2618d42, kappa = sigma = 0.2) returned a shorter valid curve than benchmr's
# words did before the cusp-beside-straight words and HC's c|A|c turns: (start, goal, its length m, benchmr's word).
CC_PAIRS = [
    ([3.9833674061954536, 40.606356589081386, 0.28182012464135164],
     [8.054981396555705, 40.86151216904384, 1.72771510987317], 12.133413636215277, "L+S+R-"),  # TScT
    ([21.613248217313302, 25.607455981045018, -1.6012652702290793],
     [18.541773577032362, 26.93246752469946, -0.43458349711764166], 9.176442786319988, "L+S-R-"),  # TcST
    ([40.00794401279956, 32.19732918476181, 1.5981960812667193],
     [45.29590703340871, 26.816751040315516, -2.9611034694897693], 12.756332499538672, "R-S+R-"),  # TcScT
]
HC_PAIRS = [
    ([9.178422619288796, 14.772089671021039, 1.7725356499801208],
     [12.61584998951074, 16.239443242094776, 0.42185785843453427], 10.75338895772793, "R-R+R-L-R+"),  # c|A|c
    ([26.145174411855454, 40.69498747744329, 2.1039844309706437],
     [32.775991854874334, 38.03041387976613, -2.288065237242419], 13.218665662263735, "R-S+R-"),
    ([37.79318518302004, 9.067589707233742, -0.15717142489289726],
     [30.97954868030247, 10.914130230535356, -0.8541163586124081], 10.33846377328825, "L+S-L-"),
]


@pytest.mark.parametrize(("hybrid", "case"), [(False, c) for c in CC_PAIRS] + [(True, c) for c in HC_PAIRS])
def test_the_shorter_curves_the_library_found_are_found(hybrid: bool, case: tuple) -> None:
    a, b, library, word = np.array(case[0]), np.array(case[1]), case[2], case[3]
    steer = _steer(hybrid)
    assert steer.distance(a, b) == pytest.approx(library, rel=1e-9)
    assert Reference(KAPPA, SIGMA, hybrid).distance(a, b) == pytest.approx(library, rel=1e-9)
    pieces = steer.pieces(a, b)
    assert pieces is not None and pieces.word == word
    _check_curve(steer, a, b, KAPPA, SIGMA, hybrid)


def test_hc_reverses_on_a_turns_arc_between_two_cusps_at_full_curvature() -> None:
    """c|A|c: the first turn's clothoids are driven forward, its arc back; curvature continuous (±κ) at both."""
    a, b = np.array(HC_PAIRS[0][0]), np.array(HC_PAIRS[0][1])
    states = HCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA).states(a, b, 0.01)
    cusps = np.flatnonzero(np.diff(states[:, 4]) != 0)
    assert len(cusps) == 3  # R- R+ R- (one turn: clothoid, arc driven back, clothoid), L-, a cusp, R+
    first, second = cusps[:2]
    near = SIGMA * 0.011  # the samples are 0.01 m apart, the curvature changes by at most sigma per metre
    for cusp in (first, second):
        assert abs(states[cusp, 3] + KAPPA) < near and abs(states[cusp + 1, 3] + KAPPA) < near
    # CC-Reeds-Shepp may not do that (a cusp must be at curvature 0): it is longer here
    assert CCReedsSheppSteer(kappa=KAPPA, sigma=SIGMA).distance(a, b) > HC_PAIRS[0][2] + 0.1


@pytest.mark.parametrize(("start", "goal"), [(1, -1), (-1, 1), (1, 1), (0, -1), (-1, 0)])
def test_hc_end_curvatures_hold_and_bound_reeds_shepp(start: int, goal: int) -> None:
    steer, reeds_shepp = _steer(True, start, goal), ReedsSheppSteer(1 / KAPPA)
    for a, b in _pairs(40, seed=31) + _pairs(20, seed=32, area=8.0):
        length = steer.distance(a, b)
        assert math.isfinite(length) and length >= reeds_shepp.distance(a, b) * (1 - 1e-12)
        _check_curve(steer, a, b, KAPPA, SIGMA, True, start * KAPPA, goal * KAPPA)
    assert steer.symmetric is False
    assert steer.name == f"hc{'0pm'[start]}{'0pm'[goal]}_reeds_shepp"


def test_end_curvature_names_are_checked() -> None:
    with pytest.raises(ValueError, match="start_curvature must be one of 0, \\+max, -max"):
        HCReedsSheppSteer(kappa=KAPPA, start_curvature="+kappa")
    with pytest.raises(ValueError, match="goal_curvature"):
        HCReedsSheppSteer(kappa=KAPPA, goal_curvature=1)


def test_cc_dubins_u_turn_band_needs_the_loop() -> None:
    """Forward U-turns of lateral offset in (2·y_Ω, 2·y_Ω + 2·x_Ω): two CC turns joined by a straight need their
    circle centres at least 2·x_Ω apart (the clothoids' run-out), which these centres are not; the exhaustive
    forward-only reference finds only curves that loop (longer than a full circle of radius 1/κ), the shortest of
    benchmr's length. Just above the band a curve without a loop exists again."""
    steer = CCDubinsSteer(kappa=KAPPA, sigma=SIGMA)
    params = steer.kernel().params
    x_o, y_o = float(params[P_XO]), float(params[P_YO])
    reference = Reference(KAPPA, SIGMA, hybrid=False, forward_only=True)
    a = np.array([0.0, 0.0, 0.0])
    loop = 2 * math.pi / KAPPA
    for offset in np.linspace(2 * y_o + 0.05 * x_o, 2 * y_o + 1.95 * x_o, 5):
        b = np.array([0.0, offset, math.pi])
        found = [f[0] for f in reference.solutions(a, b)]
        assert found and min(found) > loop
        assert steer.distance(a, b) == pytest.approx(min(found), rel=1e-9)
    b = np.array([0.0, 2 * y_o + 2.05 * x_o, math.pi])
    assert steer.distance(a, b) == pytest.approx(reference.distance(a, b), rel=1e-9)
    assert steer.distance(a, b) < 0.6 * loop
