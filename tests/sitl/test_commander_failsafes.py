"""The commander on a fake wall clock (no processes, no sleeping): link-loss failsafes, warnings."""

from __future__ import annotations

import dataclasses

import pytest

from sitl.fc.commander.commander import Commander
from sitl.fc.control.allocators import ALLOCATOR_IDS
from sitl.fc.param_table import param_table
from sitl.fc.params import ParamStore
from sitl.fc.topics.modes import FlightMode

from .commander_helpers import HOME, Said, level_at


@pytest.fixture
def flying(vehicle, fc_params):
    """A commander hovering in LOITER at 2 m with a GCS last heard at wall time 0, flying by
    `fc_params`."""
    said = Said()
    cmd = Commander(vehicle, fc_params, said)
    cmd.home_found(HOME)
    cmd.on_estimate(0.0, level_at(0.0))
    assert cmd.arm() is None and cmd.takeoff(2.0) is None
    cmd.on_estimate(0.004, level_at(0.1))  # below the climb setpoint: lifting off
    cmd.on_estimate(0.008, level_at(-2.0))  # at the takeoff height
    assert (cmd.armed, cmd.landed, cmd.mode) == (True, False, FlightMode.LOITER)
    fc_params.values.update(NAV_DLL_ACT=3.0, COM_DL_LOSS_T=10.0, COM_FAIL_ACT_T=5.0)
    said.texts.clear()
    return cmd, said


def test_gcs_loss_from_loiter_holds_then_lands_once(flying):
    cmd, said = flying
    cmd.wall_tick(9.9, 0.0)
    assert not cmd.gcs_lost and not said.texts
    cmd.wall_tick(10.1, 0.0)
    assert said.texts == ["Failsafe: GCS link lost: holding, landing in 5 s"]
    cmd.wall_tick(15.0, 0.0)
    assert cmd.mode is FlightMode.LOITER
    cmd.wall_tick(15.2, 0.0)
    assert cmd.mode is FlightMode.LAND
    cmd.wall_tick(20.0, 0.0)
    assert said.texts[1:] == ["Landing"]


def test_no_delay_lands_at_once_and_the_link_back_is_reported(flying, fc_params):
    cmd, said = flying
    fc_params.values["COM_FAIL_ACT_T"] = 0.0
    cmd.wall_tick(10.1, 0.0)
    assert cmd.mode is FlightMode.LAND
    cmd.wall_tick(12.0, 11.9)
    assert said.texts[-1] == "GCS link regained"


def test_a_pilot_mode_change_ends_the_pending_landing(flying):
    cmd, _ = flying
    cmd.wall_tick(10.1, 0.0)
    assert cmd.set_mode(FlightMode.POSCTL, 11.0) is None
    cmd.wall_tick(20.0, 0.0)
    assert cmd.mode is FlightMode.POSCTL


def test_hold_action_never_lands(flying, fc_params):
    cmd, said = flying
    fc_params.values["NAV_DLL_ACT"] = 1.0
    cmd.wall_tick(10.1, 0.0)
    cmd.wall_tick(100.0, 0.0)
    assert cmd.mode is FlightMode.LOITER
    assert said.texts == ["Failsafe: GCS link lost: holding"]


def test_no_action_only_says_so(flying, fc_params):
    cmd, said = flying
    fc_params.values["NAV_DLL_ACT"] = 0.0
    cmd.wall_tick(10.1, 0.0)
    assert cmd.mode is FlightMode.LOITER and "no action" in said.texts[0]


def test_mn_weights_the_fc_cannot_trust_are_said_when_mn_is_chosen(vehicle):
    said = Said()
    other = dataclasses.replace(vehicle, sha256="0" * 64)  # weights trained for another file
    store = ParamStore(param_table(other), lambda spec, v: None)
    cmd = Commander(other, store, said)
    store.values["CA_METHOD"] = float(ALLOCATOR_IDS["fd"])
    cmd.param_changed("CA_METHOD")
    assert said.texts == []
    store.values["CA_METHOD"] = float(ALLOCATOR_IDS["mn"])
    cmd.param_changed("CA_METHOD")
    assert said.texts == ["MN weights were trained for another vehicle file: MMX answers"]
