"""Shared fixtures: the shipped vehicle and its effectiveness; a scratch state directory."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from firmware_model import Effectiveness, Vehicle
from octogcs.link.signing_store import STATE_DIR_ENV
from sitl.vehicle_file import load_vehicle

# The `processes` marker and its guard; the fuzz totals, added up over xdist workers.
pytest_plugins = ["tests.process_guard", "tests.fuzz.tally"]


@pytest.fixture(scope="session", autouse=True)
def state_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Signing timestamps (ours and the processes' we start) stay out of the user's home."""
    patch = pytest.MonkeyPatch()
    patch.setenv(STATE_DIR_ENV, str(tmp_path_factory.mktemp("state")))
    yield
    patch.undo()


@pytest.fixture(scope="session")
def vehicle() -> Vehicle:
    return load_vehicle()


@pytest.fixture(scope="session")
def eff(vehicle: Vehicle) -> Effectiveness:
    return Effectiveness.from_geometry(vehicle.geometry)
