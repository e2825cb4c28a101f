"""Shared fixtures: the shipped vehicle and its effectiveness."""

from __future__ import annotations

import pytest

from firmware_model import Effectiveness, Vehicle
from sitl.vehicle_file import load_vehicle


@pytest.fixture(scope="session")
def vehicle() -> Vehicle:
    return load_vehicle()


@pytest.fixture(scope="session")
def eff(vehicle: Vehicle) -> Effectiveness:
    return Effectiveness.from_geometry(vehicle.geometry)
