"""The MAVLink pieces without processes: codec, endpoints, parameters, simulated sensors."""

from __future__ import annotations

import math
import socket
import time
from pathlib import Path

import numpy as np
import pytest
from pymavlink.dialects.v10 import common as mavlink1

from sitl.fc.param_table import param_table
from sitl.fc.params import INT32, REAL32, ParamStore, decode_value, encode_value
from sitl.geo import DEFAULT_HOME, origin_from_fix
from sitl.link import Codec, MavClient, mavlink, parse_endpoint
from sitl.physics import OctoPhysics
from sitl.physics.hil import HIL_SENSOR_FIELDS, HilEncoder
from sitl.physics.sensors import SensorModel
from sitl.physics.world import ideal_world

M = mavlink


def test_codec_drops_garbage_and_mavlink1_and_counts_them():
    sender, receiver = Codec(1, 1), Codec(255, 190)
    frame = sender.pack(M.MAVLink_heartbeat_message(13, 12, 0, 0, 0, 3))
    corrupted = bytearray(frame)
    corrupted[-1] ^= 0xFF
    v1 = mavlink1.MAVLink_heartbeat_message(13, 12, 0, 0, 0, 3).pack(mavlink1.MAVLink(None, 1, 1))
    msgs = receiver.parse(frame + b"\x00junk" + bytes(corrupted) + v1 + frame)
    assert [m.get_type() for m in msgs] == ["HEARTBEAT", "HEARTBEAT"]
    assert receiver.dropped == 3


def test_a_datagram_is_parsed_alone_a_bogus_length_hiding_nothing():
    sender, receiver = Codec(1, 1), Codec(255, 190)
    frame = sender.pack(M.MAVLink_heartbeat_message(13, 12, 0, 0, 0, 3))
    bogus = b"\xfd\xff\x00"  # the start of a 255-byte frame that never comes
    assert [m.get_type() for m in receiver.parse(bogus + frame, datagram=True)] == ["HEARTBEAT"]
    assert receiver.parse(bogus, datagram=True) == []
    assert [m.get_type() for m in receiver.parse(frame, datagram=True)] == ["HEARTBEAT"]
    assert receiver.dropped == 2
    # On a stream the same bytes are the start of a frame still arriving.
    stream = Codec(255, 190)
    assert stream.parse(bogus + frame) == [] and stream.dropped == 0


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("tcp:127.0.0.1", "must look like"),
        ("udp:127.0.0.1:14550", "must look like"),
        ("tcpin:127.0.0.1:port", "is not a number"),
        ("tcpin:127.0.0.1:70000", "outside 0..65535"),
    ],
)
def test_bad_endpoints_say_what_is_expected(text, message):
    with pytest.raises(ValueError, match=message):
        parse_endpoint(text, ("tcp", "tcpin"))


def test_param_table_names_fit_mavlink_and_defaults_come_from_the_vehicle(vehicle):
    specs = param_table(vehicle)
    names = [s.name for s in specs]
    assert len(names) == len(set(names))
    assert all(len(n) <= 16 for n in names)
    by_name = {s.name: s for s in specs}
    assert by_name["PC_POS_P_Z"].default == vehicle.gains.position.pos_kp[2]
    assert by_name["UC_RATE_P"].default == vehicle.gains.unit.rate_kp
    assert by_name["MOT_CAP_KGF"].default == vehicle.limits.motor_thrust_cap_kgf
    assert all(s.min <= s.default <= s.max for s in specs)


def test_int_params_travel_bytewise_and_floats_keep_their_decimal(vehicle):
    spec = next(s for s in param_table(vehicle) if s.name == "CA_METHOD")
    wire = encode_value(spec, 3)
    assert wire != 3.0 and decode_value(spec, wire) == 3.0
    cap = next(s for s in param_table(vehicle) if s.name == "MOT_CAP_KGF")
    assert decode_value(cap, float(np.float32(1.4))) == 1.4


def test_refused_param_values_leave_the_value_and_say_why(vehicle):
    store = ParamStore(param_table(vehicle), lambda spec, value: None)
    before = store["MOT_CAP_KGF"]
    assert "outside" in store.set("MOT_CAP_KGF", 5.0, REAL32)
    assert "is REAL32, not INT32" in store.set("MOT_CAP_KGF", 1.5, INT32)
    assert store["MOT_CAP_KGF"] == before
    assert store.set("MOT_CAP_KGF", 1.5, REAL32) is None and store["MOT_CAP_KGF"] == 1.5


def test_hil_sensor_at_rest_reads_gravity_gauss_and_hectopascal(vehicle):
    physics = OctoPhysics(vehicle, seed=0)
    physics.reset_hover(np.zeros(3))
    frame = [cls(*args) for cls, args in _frame(vehicle, physics)]
    sensor = frame[-1]
    assert sensor.get_type() == "HIL_SENSOR" and sensor.id == 0
    assert sensor.fields_updated == HIL_SENSOR_FIELDS
    assert sensor.fields_updated & 0b111 == 0b111 and not sensor.fields_updated & (1 << 10)
    assert sensor.zacc == pytest.approx(-vehicle.body.gravity_mps2)
    assert 0.4 < math.hypot(sensor.xmag, sensor.ymag, sensor.zmag) < 0.6  # gauss
    assert 950.0 < sensor.abs_pressure < 960.0  # hPa at 488 m
    assert {m.get_type() for m in frame} == {
        "HIL_STATE_QUATERNION",
        "OCTO_UNIT_STATE",
        "OCTO_UNIT_SENSOR",
        "HIL_GPS",
        "HIL_SENSOR",
    }


def test_origin_from_fix_inverts_to_global():
    lat, lon, alt = DEFAULT_HOME.to_global(3.0, -4.0, -2.0)
    origin = origin_from_fix(lat, lon, alt, 3.0, -4.0, -2.0)
    assert origin.lat_deg == pytest.approx(DEFAULT_HOME.lat_deg, abs=1e-9)
    assert origin.lon_deg == pytest.approx(DEFAULT_HOME.lon_deg, abs=1e-9)
    assert origin.alt_m == pytest.approx(DEFAULT_HOME.alt_m)


def test_fast_decoding_matches_pymavlink_and_rejects_a_bad_crc(vehicle):
    physics = OctoPhysics(vehicle, seed=1)
    physics.reset_hover(np.array([1.0, 2.0, -3.0]), 0.1, 0.1)
    outgoing = _frame(vehicle, physics)
    frame = [cls(*args) for cls, args in outgoing]
    sender = Codec(1, 51)
    data = b"".join(sender.pack(m) for m in frame)
    fast = Codec(1, 1, fast=[m.get_msgId() for m in frame])
    slow = Codec(1, 1)
    for quick, reference in zip(fast.parse(data), slow.parse(data), strict=True):
        assert quick.get_type() == reference.get_type()
        assert quick.get_srcComponent() == 51
        for name in reference.get_fieldnames():
            assert getattr(quick, name) == getattr(reference, name), name
    damaged = bytearray(data)
    damaged[20] ^= 0x01
    assert len(fast.parse(bytes(damaged))) == len(frame) - 1 and fast.dropped >= 1


def test_fast_encoding_is_pymavlinks_bytes_and_signed_frames_fall_back(vehicle):
    physics = OctoPhysics(vehicle, seed=2)
    physics.reset_hover(np.array([1.0, 2.0, -3.0]), 0.1, 0.1)
    outgoing = _frame(vehicle, physics)
    actuators = mavlink.MAVLink_hil_actuator_controls_message
    outgoing += [
        (actuators, (7, [0.5] * 8 + [0.0] * 8, 128, 1)),
        (actuators, (0, [0.0] * 16, 0, 0)),  # all zeros: one payload byte stays
        (mavlink.MAVLink_hil_sensor_message, (9, *[0.25] * 13, 7167)),  # extension left out
    ]
    reference, fast = Codec(1, 51), Codec(1, 51)
    reference.mav.seq = fast.mav.seq = 254  # the sequence number wraps in both
    for cls, args in outgoing:
        assert fast.encode(cls, args) == reference.pack(cls(*args)), cls.msgname
    assert fast.mav.seq == reference.mav.seq
    key = bytes(range(32))
    signer, receiver = Codec(1, 51, signing_key=key), Codec(1, 1, signing_key=key)
    data = b"".join(signer.encode(cls, args) for cls, args in outgoing)
    assert len(receiver.parse(data)) == len(outgoing) and receiver.rejected == 0


def test_a_links_sender_encodes_pymavlinks_bytes_and_signs_on_a_signed_codec(vehicle):
    """The FC's step streams go out through each ground-station link's own Sender."""
    step = mavlink.MAVLink_octo_control_step_message
    args = (5, [1.0, 0, 0, 0], [0.1] * 3, [1.0, 0, 0, 0], [0.0] * 3, [0.2] * 6, [0.3] * 6,
            [9.0] * 4, [0.4] * 4, [0.5] * 4, [9.5] * 8, 40, 0, 3, 4, 2)  # fmt: skip
    plain = Codec(1, 1)
    reference, fast = plain.sender(), plain.sender()
    assert fast.encode(step, args) == reference.pack(step(*args))
    assert fast.mav.seq == reference.mav.seq == 1 and plain.mav.seq == 0  # its own numbers
    key = bytes(range(32))
    signer, receiver = Codec(1, 1, signing_key=key), Codec(1, 255, signing_key=key)
    frame = signer.sender().encode(step, args)
    assert frame[2] & 0x01  # MAVLINK_IFLAG_SIGNED
    (decoded,) = receiver.parse(frame)
    assert receiver.rejected == 0 and decoded.tilt == pytest.approx([0.5] * 4)


def test_drain_returns_waiting_datagrams_in_order_with_their_arrival_times():
    client = MavClient()
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        assert client.drain() == []
        before = time.time()
        sender.sendto(b"first", ("127.0.0.1", client.port))
        time.sleep(0.05)
        sender.sendto(b"second", ("127.0.0.1", client.port))
        time.sleep(0.05)
        after = time.time()
        (first_s, first), (second_s, second) = client.drain(timeout_s=1.0)
        assert (first, second) == (b"first", b"second")
        # arrival times, not reading times: 50 ms apart although read together
        assert before - 0.01 <= first_s < second_s <= after + 0.01
        assert second_s - first_s > 0.03
        assert client.drain() == []
    finally:
        sender.close()
        client.close()


def test_docs_parameter_table_lists_every_parameter_with_its_type_and_limits(vehicle):
    """docs/mavlink.md's table is written by hand: it must not drift from param_table()."""
    docs = (Path(__file__).parents[2] / "docs" / "mavlink.md").read_text()
    rows = {}
    for line in docs.splitlines():
        cells = [cell.strip() for cell in line.strip("|").split("|")]
        if len(cells) == 7 and cells[0].startswith("`") and cells[1] in ("INT32", "REAL32"):
            rows[cells[0].strip("`")] = cells[1:]
    for spec in param_table(vehicle):
        kind = "INT32" if spec.type == INT32 else "REAL32"
        assert spec.name in rows, f"{spec.name} is missing from docs/mavlink.md"
        documented = rows.pop(spec.name)
        assert documented[0] == kind, spec.name
        assert [float(v) for v in documented[1:4]] == pytest.approx(
            [spec.default, spec.min, spec.max], rel=1e-3
        ), spec.name
        assert documented[4:] == [spec.unit, spec.description], spec.name
    assert not rows, f"documented but not parameters: {sorted(rows)}"


def _frame(vehicle, physics):
    """The first frame of the ideal world's messages (GPS included) of a vehicle."""
    sensors = SensorModel(ideal_world(), vehicle, 0, 1.0 / vehicle.rates.control_hz)
    return HilEncoder(DEFAULT_HOME, vehicle.body.gravity_mps2).messages(sensors.sample(physics))
