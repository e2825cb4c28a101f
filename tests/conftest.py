"""Shared fixtures: the shipped vehicle and its effectiveness; scratch state, and a directory
every xdist worker of the session shares; module-level generators restarted for each test."""

from __future__ import annotations

import copy
import os
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from firmware_model import Effectiveness, Vehicle
from octogcs.link.signing_store import STATE_DIR_ENV
from sitl.vehicle_file import load_vehicle

from .sitl.octo_cli import SHARED_DIR_ENV

# The `processes` marker and its guard; the fuzz totals, added up over xdist workers; pytester,
# which tests the guard.
pytest_plugins = ["tests.process_guard", "tests.fuzz.tally", "pytester"]


@pytest.fixture(scope="session", autouse=True)
def state_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Signing timestamps (ours and the processes' we start) stay out of the user's home."""
    patch = pytest.MonkeyPatch()
    patch.setenv(STATE_DIR_ENV, str(tmp_path_factory.mktemp("state")))
    yield
    patch.undo()


@pytest.fixture(scope="session", autouse=True)
def shared_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """A directory this session's xdist workers share (the parent of their own temporary
    directories; without xdist, the session's own), for results one worker computes for all."""
    base = tmp_path_factory.getbasetemp()
    shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    patch = pytest.MonkeyPatch()
    patch.setenv(SHARED_DIR_ENV, str(shared / "shared"))
    yield
    patch.undo()


_FIRST_STATES: dict[tuple[str, str], dict[str, Any]] = {}


@pytest.fixture(autouse=True)
def _module_generators_restart(request: pytest.FixtureRequest) -> None:
    """A module's `rng = np.random.default_rng(SEED)` restarts for each of its tests, so what
    a test draws does not depend on which tests ran before it on its xdist worker."""
    module = getattr(request, "module", None)
    for name, value in vars(module).items() if module is not None else ():
        if isinstance(value, np.random.Generator):
            first = _FIRST_STATES.setdefault(
                (module.__name__, name), copy.deepcopy(value.bit_generator.state)
            )
            value.bit_generator.state = copy.deepcopy(first)


@pytest.fixture(scope="session")
def vehicle() -> Vehicle:
    return load_vehicle()


@pytest.fixture(scope="session")
def eff(vehicle: Vehicle) -> Effectiveness:
    return Effectiveness.from_geometry(vehicle.geometry)
