"""The forward-propagation models: RK4 against the closed-form arcs, bounds, configuration errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmr.dynamics.integrate import integrate, state_distance, step_count
from benchmr.dynamics.models import KinematicCarModel, KinematicSingleTrackModel
from benchmr.dynamics.steer import KinematicCarSteer, KinematicSingleTrackSteer, geometric_refusal, propagation_model
from benchmr.steering.linear import LinearSteer


def car_arc(start: np.ndarray, v: float, delta: float, wheelbase: float, t: np.ndarray) -> np.ndarray:
    """The kinematic car's exact pose after ``t`` s of constant (v, δ)."""
    x, y, yaw = start
    rate = v * math.tan(delta) / wheelbase
    if rate == 0.0:
        return np.column_stack([x + v * t * math.cos(yaw), y + v * t * math.sin(yaw), np.full_like(t, yaw)])
    heading = yaw + rate * t
    radius = v / rate
    return np.column_stack([x + radius * (np.sin(heading) - math.sin(yaw)),
                            y - radius * (np.cos(heading) - math.cos(yaw)), heading])


def wrapped(angles: np.ndarray) -> np.ndarray:
    return (angles + np.pi) % (2 * np.pi) - np.pi


@pytest.mark.parametrize(("v", "delta"), [(1.5, 0.0), (-1.2, 0.0), (1.0, 0.3), (-0.7, -1.4), (1.5, 1.5),
                                          (0.2, -0.05)])
def test_car_matches_the_closed_form_arc_within_a_micrometre(v: float, delta: float) -> None:
    model = KinematicCarModel(wheelbase=1.1)
    start = np.array([3.0, -2.0, 0.7])
    states = model.propagate(start, [v, delta], 4.0)
    times = np.linspace(0.0, 4.0, len(states))
    exact = car_arc(start, v, delta, 1.1, times)
    assert np.max(np.hypot(*(states[:, :2] - exact[:, :2]).T)) < 1e-6
    assert np.max(np.abs(wrapped(states[:, 2] - exact[:, 2]))) < 1e-6


def test_the_integrator_fails_a_wrong_model() -> None:
    """The closed-form test can fail: a wheelbase 1 % off moves the end of a 4 s turn by far more than 1e-6 m."""
    states = KinematicCarModel(wheelbase=1.111).propagate([0.0, 0.0, 0.0], [1.0, 0.3], 4.0)
    exact = car_arc(np.zeros(3), 1.0, 0.3, 1.1, np.array([4.0]))
    assert np.hypot(*(states[-1, :2] - exact[0, :2])) > 1e-3


def test_single_track_at_constant_speed_and_steering_drives_the_car_arc() -> None:
    model = KinematicSingleTrackModel(wheelbase=1.1)
    states = model.propagate([1.0, 2.0, -0.4, 1.3, 0.25], [0.0, 0.0], 3.0)
    exact = car_arc(np.array([1.0, 2.0, -0.4]), 1.3, 0.25, 1.1, np.linspace(0.0, 3.0, len(states)))
    assert np.max(np.hypot(*(states[:, :2] - exact[:, :2]).T)) < 1e-6
    assert np.allclose(states[:, 3], 1.3) and np.allclose(states[:, 4], 0.25)


def test_single_track_integrates_speed_and_steering_from_the_controls() -> None:
    model = KinematicSingleTrackModel()
    states = model.propagate([0.0, 0.0, 0.0, 0.0, 0.0], [0.5, -0.2], 2.0)
    assert states[-1, 3] == pytest.approx(1.0, abs=1e-12) and states[-1, 4] == pytest.approx(-0.4, abs=1e-12)
    # position: x = ∫ v cos θ with v = a t; at small θ the distance driven is a t² / 2 = 1 m
    assert math.hypot(states[-1, 0], states[-1, 1]) == pytest.approx(1.0, rel=0.05)


def test_state_and_control_bounds_are_never_exceeded() -> None:
    rng = np.random.default_rng(4)
    model = KinematicSingleTrackModel(speed=[-1.0, 1.2], steering_angle=[-0.5, 0.6])
    state = model.initial_state([0.0, 0.0, 0.0])
    for _ in range(200):
        control = rng.uniform(model.control_low, model.control_high)
        states = model.propagate(state, control, float(rng.uniform(0.05, 3.0)))
        assert np.all(states[:, 3] >= -1.0) and np.all(states[:, 3] <= 1.2)
        assert np.all(states[:, 4] >= -0.5) and np.all(states[:, 4] <= 0.6)
        assert np.all(np.abs(states[:, 2]) <= math.pi)
        state = states[-1]
    with pytest.raises(ValueError, match="outside its bounds"):
        model.propagate(state, [1.6, 0.0], 1.0)
    with pytest.raises(ValueError, match="outside its bounds"):
        KinematicCarModel().propagate([0.0, 0.0, 0.0], [1.0, -1.51], 1.0)


def test_steps_cover_the_duration_with_at_most_the_integration_step() -> None:
    assert step_count(0.1, 0.01) == 10 and step_count(0.105, 0.01) == 11 and step_count(0.001, 0.01) == 1
    model = KinematicCarModel(integration_step=0.02)
    assert len(model.propagate([0.0, 0.0, 0.0], [1.0, 0.1], 1.0)) == 51
    kernel = model.kernel()
    states = integrate(kernel.kind, np.zeros(3), np.array([1.0, 0.0]), 0.5, 0.1, kernel.params)
    assert states[-1, 0] == pytest.approx(0.5, abs=1e-12)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"wheelbase": 0.0}, "wheelbase"), ({"speed": [1.0, -1.0]}, "speed"), ({"steering_angle": [-1.6, 1.6]}, "pi/2"),
    ({"integration_step": -0.01}, "integration_step"), ({"speed": "fast"}, "speed")])
def test_bad_configuration_is_one_clear_line(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        KinematicCarModel(**kwargs)


def test_state_metric_is_se2_plus_the_further_components() -> None:
    a = np.array([0.0, 0.0, 3.0, 0.5, 0.1])
    b = np.array([3.0, 4.0, -3.0, -0.5, 0.3])
    assert state_distance(a, b) == pytest.approx(5.0 + 0.5 * (2 * math.pi - 6.0) + 1.0 + 0.2)


def test_model_steer_options_carry_their_model() -> None:
    car = KinematicCarSteer(wheelbase=1.1)
    assert car.curve_radius == pytest.approx(1.1 / math.tan(1.5))
    assert propagation_model(car, "fp_rrt") is car.model and car.drives_curves
    assert geometric_refusal(car, "rrt") is None
    track = KinematicSingleTrackSteer()
    assert track.model.state_dim == 5 and not track.drives_curves
    assert "cannot drive" in (geometric_refusal(track, "rrt") or "")
    with pytest.raises(ValueError, match="steer=kinematic_car or steer=kinematic_single_track"):
        propagation_model(LinearSteer(), "fp_sst")


def test_the_car_drives_its_reeds_shepp_curves() -> None:
    """A turn of the steer option's curve is the car's arc at full steering: same radius, same end pose."""
    car = KinematicCarSteer()
    radius = car.curve_radius
    end = car.model.propagate([0.0, 0.0, 0.0], [1.0, 1.5], math.pi / 2 * radius)[-1]
    assert end[:2] == pytest.approx([radius, radius], abs=1e-6) and end[2] == pytest.approx(math.pi / 2, abs=1e-6)
    assert car.distance(np.zeros(3), end) == pytest.approx(math.pi / 2 * radius, rel=1e-6)


@pytest.mark.parametrize(("kind", "state", "control", "params"), [
    (0, [1.0, 2.0, 3.1], [1.3, -0.7], [1.1]),
    (1, [1.0, 2.0, -3.1, 1.45, -1.4], [0.9, -1.2], [1.1, -1.5, 1.5, -1.5, 1.5]),
    (1, [0.0, 0.0, 0.5, 1.5, 1.5], [1.5, 1.5], [1.1, -1.5, 1.5, -1.5, 1.5])])
def test_the_scalar_rk4_step_equals_the_generic_one(kind: int, state: list, control: list, params: list) -> None:
    from benchmr.dynamics.equations import derivative
    from benchmr.dynamics.integrate import rk4_step

    x, u, p, dt = np.array(state), np.array(control), np.array(params), 0.01
    k1 = derivative(kind, x, u, p)
    k2 = derivative(kind, x + 0.5 * dt * k1, u, p)
    k3 = derivative(kind, x + 0.5 * dt * k2, u, p)
    k4 = derivative(kind, x + dt * k3, u, p)
    generic = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    assert np.allclose(rk4_step(kind, x, u, dt, p), generic, rtol=0, atol=1e-13)
