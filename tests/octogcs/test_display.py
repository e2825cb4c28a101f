"""Plot-ready topics: attitude and setpoint in degrees, unit thrust against twice the motor cap."""

from __future__ import annotations

import json
import math
from typing import Any

import jsonschema
import pytest

from octogcs.dialect import mavlink
from octogcs.recorder import FOXGLOVE_SCHEMAS, TOPIC_SCHEMAS, FoxgloveBridge
from octogcs.vehicle import KGF_N

_PITCH_RAD = math.radians(45.0)
_STEP_NS = 20_000_000  # the bridge sends the display topics at most 50 Hz


def _step() -> Any:
    pitched = [math.cos(_PITCH_RAD / 2), 0.0, math.sin(_PITCH_RAD / 2), 0.0]
    return mavlink.MAVLink_octo_control_step_message(
        time_usec=0, q=pitched, pos_ned=[0.0, 0.0, -2.0], q_sp=[1.0, 0.0, 0.0, 0.0],
        pos_sp_ned=[0.0, 0.0, -2.0], u_d=[0.0] * 6, z=[0.0, 0.0],
        thrust_sp=[3.0 * KGF_N, 1.0 * KGF_N, 3.0 * KGF_N, 1.0 * KGF_N],
        tilt_sp=[1.1, 0.0, -1.1, 0.0], tilt=[1.0, 0.0, -1.0, 0.0],
        motor_thrust=[1.5 * KGF_N, 1.4 * KGF_N] + [0.5 * KGF_N] * 6, alloc_time=20.0,
        flags=0, motor_saturated=0, allocator=0, profile_phase=2,
    )  # fmt: skip


def _display(bridge: FoxgloveBridge, time_ns: int) -> dict[str, Any]:
    """The display topics of one step, each checked against the schema it is logged with."""
    found = {}
    for topic, data in bridge.convert(_step(), time_ns):
        if topic in ("/vehicle/attitude", "/vehicle/units"):
            schema = json.loads(FOXGLOVE_SCHEMAS[TOPIC_SCHEMAS[topic]])
            jsonschema.Draft202012Validator(schema).validate(data)
            found[topic] = data
    return found


def test_attitude_is_in_degrees_beside_its_setpoint() -> None:
    attitude = _display(FoxgloveBridge(), _STEP_NS)["/vehicle/attitude"]
    assert attitude["pitch_deg"] == pytest.approx(45.0)
    assert attitude["pitch_sp_deg"] == pytest.approx(0.0, abs=1e-9)
    assert attitude["roll_deg"] == pytest.approx(0.0, abs=1e-9)


def test_units_carry_thrust_and_tilt_and_the_limit_once_the_cap_is_known() -> None:
    bridge = FoxgloveBridge()
    assert _display(bridge, _STEP_NS)["/vehicle/units"]["limit_kgf"] is None
    cap = mavlink.MAVLink_param_value_message(b"MOT_CAP_KGF", 1.4, 9, 30, 3)
    assert not list(bridge.convert(cap, _STEP_NS))
    units = _display(bridge, 2 * _STEP_NS)["/vehicle/units"]
    assert units["limit_kgf"] == pytest.approx(2.8, abs=1e-6)  # two motors at 1.4 kgf
    unit_1 = units["units"][0]
    assert unit_1["thrust_kgf"] == pytest.approx(2.9)  # its two rotors, 1.5 + 1.4 kgf
    assert unit_1["thrust_sp_kgf"] == pytest.approx(3.0)
    assert unit_1["tilt_deg"] == pytest.approx(math.degrees(1.0))
    assert unit_1["tilt_sp_deg"] == pytest.approx(math.degrees(1.1))


def test_display_topics_wait_for_the_50_hz_tick() -> None:
    bridge = FoxgloveBridge()
    assert _display(bridge, _STEP_NS)
    assert not _display(bridge, _STEP_NS + _STEP_NS // 2)
