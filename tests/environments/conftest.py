"""Fixtures for the environment tests: the robots they check, with explicit footprints (m)."""

from __future__ import annotations

import pytest

from benchmr.robots import Robot, point_robot, polygon_robot


@pytest.fixture
def car() -> Robot:
    """The car stand-in: a rectangle of Bench-MR's car.svg size, 4.25 m × 2.43 m, centred on its origin."""
    hl, hw = 0.5 * 4.25, 0.5 * 2.43
    return polygon_robot("car", [[-hl, -hw], [hl, -hw], [hl, hw], [-hl, hw]])


@pytest.fixture
def point() -> Robot:
    return point_robot()
