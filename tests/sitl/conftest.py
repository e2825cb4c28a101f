"""The parameter store a test's commander is built on, so the test can set what it flies by."""

from __future__ import annotations

import pytest

from firmware_model import Vehicle
from sitl.fc.param_table import param_table
from sitl.fc.params import ParamStore


@pytest.fixture
def fc_params(vehicle: Vehicle) -> ParamStore:
    """The shipped vehicle's parameter table at its defaults, every value taken unchecked."""
    return ParamStore(param_table(vehicle), lambda spec, value: None)
