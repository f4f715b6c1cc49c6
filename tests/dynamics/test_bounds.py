"""The forward-propagation models keep their bounds inside every integration step (issue 18, item 5): poses
obey the curvature and speed bounds, and the single track's steering angle its rate bound, up to RK4's error.

The curvature of a step is estimated from its two poses as 2·sin(|Δθ|/2) / ‖Δp‖, which is exact on a circular
arc and, by Schur's comparison theorem, never exceeds the largest curvature of any curve without a cusp joining
the two poses (the chord of a curve of curvature <= κ is at least the chord of the κ-arc of the same length). So
the estimate exceeds κ_max = tan(δ_max) / L only by the integrator's error. RK4 is exact through the fourth order
of the step: with φ = κ_max·v_max·h the largest heading change of one step (0.19 rad at Bench-MR's h = 0.01 s),
the relative error of a step is below φ⁴/5! ≈ 1.1e-5 (measured: 4e-8; the integrator that applied the bounds
only between steps: 8.4 %). Steps over which v changes sign (a cusp, where the estimate does not apply) are left
out. Stored poses are rounded to 1e-6 (m, rad): the checks on records allow that rounding on top.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import Composer

from benchmr.components import build
from benchmr.dynamics.models import KinematicCarModel, KinematicSingleTrackModel, Model
from benchmr.records import read_record
from benchmr.run import compose_scenario, run

#: the record's rounding of poses (m, rad) and its effect on a chord (two ends, each off by up to √2·0.5e-6 m)
ROUNDING = 1e-6
CHORD_ROUNDING = 2.0 * math.sqrt(2.0) * 0.5 * ROUNDING


def curvature_bound(model: Model) -> float:
    """κ_max = tan(max |δ|) / L (1/m)."""
    return math.tan(model.max_steering_angle) / model.wheelbase


def speed_bound(model: Model) -> float:
    """max |v| (m/s): the car's speed control, the single track's speed state."""
    if isinstance(model, KinematicSingleTrackModel):
        return max(abs(b) for b in model.speed_bounds)
    return float(max(abs(model.control_low[0]), abs(model.control_high[0])))


#: the float64 floor of a relative chord: coordinates of up to ~1e3 m differenced over chords down to ~1e-4 m
FLOAT_FLOOR = 1e-8


def rk4_tolerance(model: Model, step: float) -> float:
    """φ⁴/5! with φ = κ_max·v_max·h, RK4's relative error of one step (see the module doc), plus the float64
    floor :data:`FLOAT_FLOOR`."""
    phi = curvature_bound(model) * speed_bound(model) * step
    return phi**4 / 120.0 + FLOAT_FLOOR


def pose_excess(poses: np.ndarray, directions: np.ndarray, model: Model, step: float,
                rounding: float = 0.0) -> tuple[float, float]:
    """The largest ratios, over steps without a cusp, of the curvature estimate to κ_max and of the chord / h to
    v_max; with ``rounding`` (of stored poses) the estimate allowing that rounding (the least curvature and
    speed that poses within the rounding could show)."""
    chord = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    turn = np.abs((np.diff(poses[:, 2]) + math.pi) % (2 * math.pi) - math.pi)
    keep = (directions[1:] == directions[:-1]) & (chord > (10 * CHORD_ROUNDING if rounding else 1e-12))
    if not keep.any():
        return 0.0, 0.0
    widened = chord[keep] + (CHORD_ROUNDING if rounding else 0.0)
    least_turn = np.maximum(turn[keep] - 2 * rounding, 0.0)
    curvature = 2.0 * np.sin(least_turn / 2.0) / widened
    speed = np.maximum(chord - (CHORD_ROUNDING if rounding else 0.0), 0.0) / step
    return float(curvature.max() / curvature_bound(model)), float(speed.max() / speed_bound(model))


def extreme_controls(model: Model, rng: np.random.Generator, count: int) -> list[np.ndarray]:
    """Controls at their bounds (bang-bang, every corner) mixed with uniform ones."""
    low, high = model.control_low, model.control_high
    corners = [np.where(rng.random(model.control_dim) < 0.5, low, high) for _ in range(count)]
    uniform = [rng.uniform(low, high) for _ in range(count)]
    return [c for pair in zip(corners, uniform, strict=True) for c in pair]


@pytest.mark.parametrize("model", [KinematicSingleTrackModel(), KinematicCarModel(),
                                   KinematicSingleTrackModel(speed=[-1.0, 1.2], steering_angle=[-0.5, 0.6],
                                                             steering_rate=[-3.0, 3.0])],
                         ids=["single_track", "car", "single_track_asymmetric"])
def test_extreme_controls_keep_curvature_speed_and_steering_rate_within_bounds(model: Model) -> None:
    rng = np.random.default_rng(18)
    step = model.integration_step
    tolerance = rk4_tolerance(model, step)
    state = model.initial_state([0.0, 0.0, 0.0])
    worst_curvature = worst_speed = 0.0
    for control in extreme_controls(model, rng, 600):
        duration = step * int(rng.integers(5, 200))
        states = model.propagate(state, control, duration)
        directions = np.where(model.speeds(states, control) < 0.0, -1.0, 1.0)
        curvature, speed = pose_excess(states, directions, model, step)
        worst_curvature, worst_speed = max(worst_curvature, curvature), max(worst_speed, speed)
        if isinstance(model, KinematicSingleTrackModel):
            (v_low, v_high), (d_low, d_high) = model.speed_bounds, model.steering_bounds
            assert np.all((states[:, 3] >= v_low) & (states[:, 3] <= v_high))
            assert np.all((states[:, 4] >= d_low) & (states[:, 4] <= d_high))
            rate = np.abs(np.diff(states[:, 4])) / step
            assert np.all(rate <= abs(control[1]) * (1 + 1e-9) + 1e-12)
        state = states[-1]
    assert worst_curvature <= 1.0 + tolerance
    assert worst_speed <= 1.0 + tolerance
    assert worst_curvature > 0.99  # the bound was reached: the test can fail


def test_a_step_that_reaches_the_steering_bound_stops_there_inside_the_step() -> None:
    """δ from 1.495 at δ̇ = 1.5 reaches 1.5 after 1/300 s: the yaw rate of the step is that of the clamped δ, not
    of the 1.51 an unbounded stage would see (tan 1.51 is 16 % above tan 1.5)."""
    model = KinematicSingleTrackModel()
    start = np.array([0.0, 0.0, 0.0, 1.5, 1.495])
    end = model.propagate(start, [0.0, 1.5], 0.01)[-1]
    assert end[4] == 1.5 and end[3] == 1.5
    t_hit = 0.005 / 1.5
    # exact yaw: ∫ v tan δ / L with δ linear up to t_hit, then 1.5
    ramp = (v := 1.5) / 1.1 * (math.log(math.cos(1.495)) - math.log(math.cos(1.5))) / 1.5
    exact = ramp + v * math.tan(1.5) / 1.1 * (0.01 - t_hit)
    assert end[2] == pytest.approx(exact, rel=1e-6)


def replayed_states(model: Model, start: np.ndarray, controls: np.ndarray) -> np.ndarray:
    """The full states (all components) of a record's controls replayed from ``start``, one row per stored pose."""
    state = model.initial_state(start)
    rows = [state[None, :]]
    for row in controls:
        states = model.propagate(state, row[:-1], float(row[-1]))
        rows.append(states[1:])
        state = states[-1]
    return np.concatenate(rows)


@pytest.mark.parametrize("steer", ["kinematic_single_track", "kinematic_car"])
@pytest.mark.parametrize(("planner", "limits"), [
    ("fp_sst", ("planner.max_iterations=3000", "time_limit=60")),
    ("fp_pdst", ("planner.max_iterations=3000", "time_limit=60")),
    ("fp_rrt", ("time_limit=1",)),
])
def test_stored_poses_of_runs_obey_the_bounds(compose_run: Composer, tmp_path: Path, planner: str,
                                              limits: tuple[str, ...], steer: str) -> None:
    cfg, choices = compose_run(f"planner={planner}", f"steer={steer}", "robot=car", "env=random_indoor", "seed=3",
                               *limits)
    record = run(cfg, choices, tmp_path)
    assert record["status"] in ("solved", "approximate"), record["message"]
    path = read_record(tmp_path / "record.json")["paths"]["raw"]
    poses, directions = np.array(path["trajectory"]), np.array(path["directions"])
    controls = np.array(path["controls"])
    assert len(poses) > 20 and len(controls) > 0
    model = build(cfg.steer, "steer", steer).model
    propagation_step = float(cfg.planner.propagation_step_size)
    step = propagation_step / math.ceil(propagation_step / model.integration_step - 1e-9)
    curvature, speed = pose_excess(poses, directions, model, step, rounding=ROUNDING)
    tolerance = rk4_tolerance(model, step)
    assert curvature <= 1.0 + tolerance and speed <= 1.0 + tolerance, (curvature, speed)
    start = np.asarray(compose_scenario(cfg, choices).start, dtype=float)
    states = replayed_states(model, start, controls)
    # the record rounds the controls to 1e-6 too, so their replay drifts from the stored poses along the path
    # (measured: 3e-4 m after 9,231 steps); 1 cm says the stored controls drive the stored path
    drift = np.hypot(*(states[:, :2] - poses[:, :2]).T)
    assert len(states) == len(poses) and drift.max() < 1e-2, drift.max()
    if isinstance(model, KinematicSingleTrackModel):
        assert np.all(np.abs(states[:, 3]) <= speed_bound(model))
        rate_bound = max(abs(model.control_low[1]), abs(model.control_high[1]))
        assert np.all(np.abs(np.diff(states[:, 4])) <= rate_bound * step * (1 + 1e-9))
