"""The commander hands telemetry one frozen ControlSnapshot per sensor frame."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from firmware_model import ROTOR_COUNT
from sitl.fc.commander.commander import Commander
from sitl.fc.control.allocators import ALLOCATOR_IDS
from sitl.fc.param_table import param_table
from sitl.fc.params import ParamStore
from sitl.link import mavlink

from .commander_helpers import HOME, Said, level_at


def test_a_frames_snapshot_is_frozen_and_later_frames_replace_it(vehicle):
    cmd = Commander(vehicle, ParamStore(param_table(vehicle), lambda spec, v: None), Said())
    cmd.home_found(HOME)
    cmd.on_estimate(0.0, level_at(0.0))
    idle = cmd.snapshot
    assert not idle.stepped and idle.output is None
    np.testing.assert_array_equal(idle.throttle, np.zeros(ROTOR_COUNT))
    with pytest.raises(dataclasses.FrozenInstanceError):
        idle.time_s = 1.0  # type: ignore[misc]
    assert cmd.arm() is None and cmd.takeoff(2.0) is None
    cmd.on_estimate(0.004, level_at(0.1))
    flying = cmd.snapshot
    assert flying.stepped and flying.output is not None and flying.setpoint is not None
    assert flying.allocator_id == ALLOCATOR_IDS[cmd.allocator_name]
    assert flying.profile_phase == mavlink.OCTO_PROFILE_NONE
    assert (idle.time_s, idle.output) == (0.0, None)  # the earlier frame's record is unchanged
    cmd.on_estimate(0.008, level_at(float("nan")))  # a lost sample: the motors hold
    held = cmd.snapshot
    assert not held.stepped and held.time_s == 0.008 and held.estimate is flying.estimate
    np.testing.assert_array_equal(held.throttle, flying.throttle)
