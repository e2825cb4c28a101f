"""POSCTL's sticks (MANUAL_CONTROL) as PX4 reads them, and their loss."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sitl.fc.navigator.manual import ManualSticks
from sitl.fc.topics.modes import FlightMode

from .commander_helpers import follow_setpoints
from .test_commander_failsafes import flying  # noqa: F401 (a fixture)


def test_full_pitch_stick_is_mpc_vel_manual_along_the_heading(fc_params):
    sticks = ManualSticks(fc_params)
    sticks.on_input(1000, 0, 500, 0, 0.0)
    north = sticks.command(0.0)
    east = sticks.command(math.pi / 2)
    assert np.allclose(north.vel_ned_mps, [2.0, 0.0, 0.0])
    assert np.allclose(east.vel_ned_mps, [0.0, 2.0, 0.0], atol=1e-12)


def test_throttle_and_yaw_and_the_deadzone(fc_params):
    sticks = ManualSticks(fc_params)
    sticks.on_input(50, -50, 1000, -1000, 0.0)  # x, y within the 10 % deadzone
    command = sticks.command(0.0)
    assert np.allclose(command.vel_ned_mps, [0.0, 0.0, -1.0])  # full climb: MPC_Z_VEL_MAX_UP
    assert command.yaw_rate_rps == pytest.approx(-math.radians(60.0))
    sticks.on_input(0, 0, 0, 0, 0.0)
    assert sticks.command(0.0).vel_ned_mps[2] == pytest.approx(0.7)  # full descent


def test_posctl_flies_the_sticks_then_holds_when_centred(flying):  # noqa: F811
    cmd, _ = flying
    assert cmd.set_mode(FlightMode.POSCTL, 0.0) is None
    cmd.manual_control(1000, 0, 500, 0, 0.0)
    follow_setpoints(cmd, 1.0)
    moved = cmd.snapshot.setpoint.pos_ned_m.copy()
    assert moved[0] == pytest.approx(2.0, abs=0.02) and abs(moved[1]) < 1e-9
    cmd.manual_control(0, 0, 500, 0, 0.1)
    follow_setpoints(cmd, 1.0, 1.2)
    assert np.allclose(cmd.snapshot.setpoint.pos_ned_m, moved, atol=0.01)


def test_stick_loss_in_posctl_takes_nav_rcl_act(flying, fc_params):  # noqa: F811
    cmd, said = flying
    cmd.set_mode(FlightMode.POSCTL, 0.0)
    fc_params.values["NAV_RCL_ACT"] = 1.0
    cmd.manual_control(0, 0, 500, 0, 0.0)
    cmd.wall_tick(0.4, 0.0)
    assert cmd.mode is FlightMode.POSCTL
    cmd.wall_tick(0.6, 0.0)
    assert cmd.mode is FlightMode.LOITER
    assert said.texts[-1] == "Failsafe: manual control lost: holding"
