"""RTL and the guided moves on a commander whose vehicle follows its setpoint exactly."""

from __future__ import annotations

import numpy as np
import pytest

from sitl.fc.commander.commander import Commander
from sitl.fc.navigator.rtl import RtlPhase
from sitl.fc.param_table import param_table
from sitl.fc.params import ParamStore
from sitl.fc.topics.modes import FlightMode

from .commander_helpers import HOME, Said, follow_setpoints, level_at
from .test_commander_failsafes import flying  # noqa: F401 (a fixture)


def test_rtl_climbs_then_returns_then_lands_at_home(flying, fc_params):  # noqa: F811
    cmd, said = flying
    fc_params.values.update(RTL_RETURN_ALT=4.0, MPC_XY_CRUISE=2.0, MPC_TKO_SPEED=1.0)
    assert cmd.reposition(np.array([6.0, 0.0, -2.0]), None) is None
    follow_setpoints(cmd, 5.0)
    assert np.allclose(cmd.snapshot.estimate.pos_ned_m, [6.0, 0.0, -2.0], atol=0.01)
    assert cmd.return_to_launch() is None
    assert said.texts[-1] == "RTL: return at 4.0 m above home"
    assert cmd.rtl_phase() is RtlPhase.CLIMB
    trace = follow_setpoints(cmd, 30.0, 6.0)
    rtl = [pos for mode, pos in trace if mode is FlightMode.RTL]
    climbing = [pos for pos in rtl if pos[2] > -4.0 + 1e-9]
    assert all(abs(pos[0] - 6.0) < 1e-9 for pos in climbing)  # straight up first
    assert min(pos[2] for pos in rtl) == pytest.approx(-4.0)  # then at the return height
    assert "RTL: landing at home" in said.texts and "Landed: disarming" in said.texts
    assert not cmd.armed
    assert np.linalg.norm(trace[-1][1][:2]) < 1e-9  # lands onto home, not where it arrived


def test_rtl_above_the_return_altitude_keeps_its_height(flying, fc_params):  # noqa: F811
    cmd, said = flying
    fc_params.values["RTL_RETURN_ALT"] = 1.0
    assert cmd.return_to_launch() is None
    assert said.texts[-1] == "RTL: return at 2.0 m above home"


def test_guided_commands_refused_on_the_ground(vehicle):
    cmd = Commander(vehicle, ParamStore(param_table(vehicle), lambda spec, v: None), Said())
    cmd.home_found(HOME)
    cmd.on_estimate(0.0, level_at(0.0))
    assert cmd.return_to_launch() == "not flying"
    assert cmd.reposition(np.zeros(3), None) == "not flying"
    assert cmd.face(1.0) == "not flying"


def test_gcs_loss_with_return_action_flies_rtl(flying, fc_params):  # noqa: F811
    cmd, said = flying
    fc_params.values["NAV_DLL_ACT"] = 2.0
    cmd.wall_tick(10.1, 0.0)
    assert said.texts[0] == "Failsafe: GCS link lost: returning"
    assert cmd.mode is FlightMode.RTL
