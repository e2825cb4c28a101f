"""The FC's control choices AC_RATE_FF and UC_MIX_SAT: ranges, defaults, and the profile rate
reaching the setpoint the controller flies."""

import math

import numpy as np
import pytest

from firmware_model import ControlOptions, MixerPolicy, TrapezoidProfile
from sitl.fc.control.params import control_from, control_params, default_control
from sitl.fc.navigator.manual import ManualSticks
from sitl.fc.navigator.offboard import OffboardTargets
from sitl.fc.navigator.profile_run import ProfileRun
from sitl.fc.navigator.setpoints import Setpoints
from sitl.fc.param_table import param_table
from sitl.fc.params import ParamStore
from sitl.fc.topics.modes import FlightMode

from .commander_helpers import Said, level_at


def _store(vehicle):
    return ParamStore(param_table(vehicle), lambda spec, value: None)


def test_the_fc_flies_feedforward_and_tilt_priority_by_default(vehicle):
    assert control_from(_store(vehicle)) == default_control()
    assert default_control() == ControlOptions(1.0, MixerPolicy.TILT)


def test_zero_of_each_is_the_papers_printed_equations(vehicle):
    store = _store(vehicle)
    assert store.assign("AC_RATE_FF", 0.0) is None and store.assign("UC_MIX_SAT", 0) is None
    assert control_from(store) == ControlOptions.PAPER


@pytest.mark.parametrize(
    ("name", "value", "reason"),
    [
        ("AC_RATE_FF", 1.5, "AC_RATE_FF=1.5 outside [0, 1]"),
        ("AC_RATE_FF", -0.2, "AC_RATE_FF=-0.2 outside [0, 1]"),
        ("UC_MIX_SAT", 2, "UC_MIX_SAT=2 outside [0, 1]"),
        ("UC_MIX_SAT", 0.5, "UC_MIX_SAT is an integer, not 0.5"),
    ],
)
def test_out_of_range_control_choices_are_refused_with_the_range(name, value, reason):
    store = control_params()
    assert store.assign(name, value) == reason
    assert control_from(store) == default_control()


def test_a_running_profile_hands_its_body_rate_to_the_setpoint(vehicle):
    store = _store(vehicle)
    setpoints = Setpoints(store, OffboardTargets(store), ManualSticks(store))
    run = ProfileRun(Said())
    profile = TrapezoidProfile("roll", math.radians(35.0), 5.0, 10.0, 5.0)
    est = level_at(-2.0)
    still = setpoints.next(FlightMode.POSCTL, est, run, 0.0)
    np.testing.assert_array_equal(still.rates_d_rps, np.zeros(3))
    run.queue(profile, 1.0, 0.0)
    ramp = setpoints.next(FlightMode.POSCTL, est, run, 3.0)
    np.testing.assert_allclose(ramp.rates_d_rps, [math.radians(7.0), 0.0, 0.0])
    np.testing.assert_allclose(ramp.R_wb, profile.attitude(2.0))
    hold = setpoints.next(FlightMode.POSCTL, est, run, 8.0)
    np.testing.assert_array_equal(hold.rates_d_rps, np.zeros(3))
