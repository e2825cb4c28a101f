"""OCTO_CONTROL_STEP as the step stream sends it: encoded from its fields, clipped to float32."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sitl.fc.commander.battery import FcBattery
from sitl.fc.mavlink.telemetry import Telemetry
from sitl.fc.topics.status import FcStatus
from sitl.link import Codec

from .test_commander_failsafes import flying  # noqa: F401 (a fixture)

FLOAT32_MAX = 3.4028234663852886e38


@pytest.fixture
def telemetry(flying, fc_params):  # noqa: F811
    cmd, said = flying
    status = FcStatus()
    status.motor_thrust_n = np.full(8, 9.0)
    return cmd, Telemetry(cmd, status, 1, FcBattery(fc_params, said))


def test_the_step_streams_fields_are_the_messages(telemetry):
    cmd, tel = telemetry
    cls, args = tel.control_step_args()
    assert Codec(1, 1).encode(cls, args) == Codec(1, 1).pack(tel.control_step())
    step = cls(*args)
    assert step.motor_thrust == [9.0] * 8
    assert step.q == pytest.approx(cmd.snapshot.estimate.q_wb.tolist())
    assert step.z == pytest.approx(cmd.snapshot.output.allocation.Z.tolist())


def test_a_diverged_state_is_clipped_to_float32_and_a_nan_kept(telemetry):
    _, tel = telemetry
    tel.status.motor_thrust_n = np.array([1e39, -1e40, math.nan, 1.0, 2.0, 3.0, 4.0, 5.0])
    cls, args = tel.control_step_args()
    (decoded,) = Codec(1, 255).parse(Codec(1, 1).encode(cls, args))  # no OverflowError
    assert decoded.motor_thrust[:2] == [FLOAT32_MAX, -FLOAT32_MAX]
    assert math.isnan(decoded.motor_thrust[2])
    assert decoded.motor_thrust[3:] == [1.0, 2.0, 3.0, 4.0, 5.0]
