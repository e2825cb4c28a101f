import math

import numpy as np
import pytest

from firmware_model import ProfilePhase, TrapezoidProfile
from firmware_model.rotation import rot_to_euler

PROFILE = TrapezoidProfile("pitch", math.radians(45.0), 5.0, 12.0, 5.0, start_s=1.0)


@pytest.mark.parametrize(
    ("time_s", "expected_deg"),
    [
        (0.0, 0.0),
        (1.0, 0.0),
        (3.5, 22.5),
        (6.0, 45.0),
        (12.0, 45.0),
        (18.0, 45.0),
        (20.5, 22.5),
        (23.0, 0.0),
        (30.0, 0.0),
    ],
)
def test_profile_is_exact_at_its_corners_and_midpoints(time_s, expected_deg):
    assert PROFILE.angle_rad(time_s) == pytest.approx(math.radians(expected_deg), abs=1e-15)


def test_profile_phases_and_hold_window():
    assert PROFILE.phase(0.5) is ProfilePhase.BEFORE
    assert PROFILE.phase(1.0) is ProfilePhase.RAMP_UP
    assert PROFILE.phase(6.0) is ProfilePhase.HOLD
    assert PROFILE.phase(18.0) is ProfilePhase.RAMP_DOWN
    assert PROFILE.phase(23.0) is ProfilePhase.DONE
    assert PROFILE.hold_window_s == (6.0, 18.0)
    assert PROFILE.end_s == 23.0


def test_profile_attitude_puts_the_angle_on_its_axis():
    roll = TrapezoidProfile("roll", math.radians(-35.0), 5.0, 10.0, 5.0)
    np.testing.assert_allclose(rot_to_euler(roll.attitude(7.0)), [math.radians(-35), 0, 0])
    np.testing.assert_allclose(
        rot_to_euler(PROFILE.attitude(10.0, yaw_rad=0.3)), [0, math.radians(45), 0.3], atol=1e-12
    )


def test_zero_length_ramps_are_steps():
    step = TrapezoidProfile("roll", 0.5, 0.0, 1.0, 0.0)
    assert step.angle_rad(0.0) == 0.0
    assert step.angle_rad(1e-9) == 0.5
    assert step.angle_rad(0.9999) == 0.5
    assert step.angle_rad(1.0) == 0.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"axis": "heave"}, "axis"),
        ({"hold_s": -1.0}, "hold_s"),
        ({"amplitude_rad": math.radians(91)}, "exceeds"),
        ({"ramp_up_s": math.nan}, "ramp_up_s"),
    ],
)
def test_bad_profiles_are_refused_with_a_reason(kwargs, message):
    args = {
        "axis": "pitch",
        "amplitude_rad": 0.5,
        "ramp_up_s": 1.0,
        "hold_s": 1.0,
        "ramp_down_s": 1.0,
    } | kwargs
    with pytest.raises(ValueError, match=message):
        TrapezoidProfile(**args)
