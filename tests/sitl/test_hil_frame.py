"""The lockstep's HIL frame framed by the compiled kernel is the reference's, byte for byte."""

import math

import numpy as np
import pytest

from sitl.geo import DEFAULT_HOME, GeoOrigin
from sitl.link import Codec, Sender
from sitl.physics import OctoPhysics, layout, load_world
from sitl.physics.battery import LipoPack
from sitl.physics.frame import FrameValues
from sitl.physics.hil import HilEncoder, battery_status
from sitl.physics.sensors import SensorModel

FRAMES = 700  # 3500+ messages: the sequence numbers wrap many times; GNSS frames at 10 Hz


def _encoders(vehicle, with_truth: bool, origin: GeoOrigin = DEFAULT_HOME):
    """The compiled encoder (refusing to fall back on the reference) and the reference."""
    compiled, reference = (
        HilEncoder(origin, vehicle.body.gravity_mps2, with_truth, core=core)
        for core in ("compiled", "reference")
    )
    return compiled, reference


def _kernel_only(encoder: HilEncoder, monkeypatch) -> HilEncoder:
    """The encoder, failing the test where the kernel hands a frame to the reference."""

    def fell_back(*_args):
        raise AssertionError("the kernel gave the frame to the reference")

    monkeypatch.setattr(encoder, "_encode_each", fell_back)
    return encoder


def _senders() -> tuple[Sender, Sender]:
    first, second = Codec(1, 51).main_sender, Codec(1, 51).main_sender
    first.sequence = second.sequence = 250  # wraps in the first frames
    return first, second


@pytest.mark.parametrize("world", ["ideal", "outdoor"])
@pytest.mark.parametrize("with_truth", [True, False])
def test_a_flights_frames_are_framed_as_the_reference_frames_them(
    vehicle, world, with_truth, monkeypatch
):
    """Every frame of a flight (climbing, pitching, GNSS frames, BATTERY_STATUS slipped in
    before HIL_SENSOR every seventh) gives the same bytes and leaves the same next sequence
    number, with and without the truth messages; a far-from-home origin too."""
    physics = OctoPhysics(vehicle, 3, load_world(world), "compiled")
    physics.reset_hover(np.array([3.0, -2.0, -1.0]), 0.1, 0.05)
    sensors = SensorModel(load_world(world), vehicle, 3, 1.0 / vehicle.rates.control_hz)
    far = GeoOrigin(-33.8688, 151.2093, 12.0)
    encoders = []
    for origin in (DEFAULT_HOME, far):
        compiled, reference = _encoders(vehicle, with_truth, origin)
        encoders.append((_kernel_only(compiled, monkeypatch), reference, *_senders()))
    pack = LipoPack(load_world(world).battery)
    gnss_frames = 0
    for frame_index in range(FRAMES):
        frame = sensors.sample(physics)
        gnss_frames += bool(frame.values[layout.GPS_FIX])
        inserted = battery_status(pack.reading) if frame_index % 7 == 0 else None
        for compiled, reference, compiled_sender, reference_sender in encoders:
            framed = compiled.encode(frame, compiled_sender, inserted)
            assert framed == reference.encode(frame, reference_sender, inserted), frame_index
            assert compiled_sender.sequence == reference_sender.sequence
        wobble = 0.1 * math.sin(frame_index / 15.0)
        throttle = 0.6 + wobble * np.array([1, -1, 1, -1, -1, 1, -1, 1])
        physics.advance(throttle, 4, 0.0)
        pack.draw(physics.shaft_power_w(), 1.0 / vehicle.rates.control_hz)
    assert gnss_frames >= FRAMES // 30


def test_the_framed_messages_parse_to_the_frames_values(vehicle):
    """The kernel's bytes are MAVLink a receiver takes: five messages, HIL_SENSOR last."""
    world = load_world("ideal")
    physics = OctoPhysics(vehicle, 0, world, "compiled")
    physics.reset_hover(np.array([0.0, 0.0, -2.0]))
    frame = SensorModel(world, vehicle, 0, 1.0 / vehicle.rates.control_hz).sample(physics)
    compiled, _ = _encoders(vehicle, True)
    decoded = Codec(1, 1).parse(compiled.encode(frame, Codec(1, 51).main_sender))
    assert [m.get_type() for m in decoded] == [
        "HIL_STATE_QUATERNION",
        "OCTO_UNIT_STATE",
        "OCTO_UNIT_SENSOR",
        "HIL_GPS",
        "HIL_SENSOR",
    ]
    sensor = decoded[-1]
    accel = frame.values[layout.ACCEL : layout.ACCEL + 3]
    np.testing.assert_allclose([sensor.xacc, sensor.yacc, sensor.zacc], accel, rtol=1e-6)
    assert [m.get_srcComponent() for m in decoded] == [51] * 5


@pytest.mark.parametrize(
    "extreme",
    [
        {layout.SPECIFIC_FORCE + 2: -400.0},  # a crash: beyond the int16 mG field, clipped
        {layout.STATE + 3: 400.0, layout.STATE + 5: -400.0},  # beyond int16 cm/s, clipped
        {layout.GPS_VEL: 500.0, layout.GPS_VEL + 1: 500.0},  # ground speed beyond uint16 cm/s
        {layout.GPS_VEL: 1.0, layout.GPS_VEL + 1: -1e-9},  # a course of 359.99999…°: 0
        {layout.GPS_VEL: 0.05, layout.GPS_VEL + 1: 0.05},  # too slow for a course: unknown
        {layout.ACCEL: math.nan, layout.GYRO: math.inf},  # NaN and inf floats are sent as such
    ],
)
def test_clipped_rounded_and_unknown_fields_are_framed_as_the_reference_frames_them(
    vehicle, extreme, monkeypatch
):
    world = load_world("ideal")
    physics = OctoPhysics(vehicle, 0, world, "compiled")
    physics.reset_hover(np.zeros(3))
    sensors = SensorModel(world, vehicle, 0, 1.0 / vehicle.rates.control_hz)
    values = sensors.sample(physics).values
    assert values[layout.GPS_FIX]  # the first frame carries a fix
    for offset, value in extreme.items():
        values[offset] = value
    compiled, reference = _encoders(vehicle, True)
    compiled_sender, reference_sender = _senders()
    framed = _kernel_only(compiled, monkeypatch).encode(FrameValues(values), compiled_sender)
    assert framed == reference.encode(FrameValues(values), reference_sender)


@pytest.mark.parametrize(
    ("offset", "value", "error"),
    [
        (layout.STATE + 3, math.nan, ValueError),  # round(NaN) in a velocity field
        (layout.STATE + 4, math.inf, OverflowError),
        (layout.ACCEL, 1e39, OverflowError),  # beyond float32: struct refuses it
    ],
)
def test_a_value_the_reference_cannot_frame_fails_as_the_reference_fails(
    vehicle, offset, value, error
):
    """The kernel gives such a frame to the reference, which raises as it always did; both
    leave the sequence numbers alike (the reference's encodes before the failing one count)."""
    world = load_world("ideal")
    physics = OctoPhysics(vehicle, 0, world, "compiled")
    physics.reset_hover(np.zeros(3))
    values = SensorModel(world, vehicle, 0, 1.0 / vehicle.rates.control_hz).sample(physics).values
    values[offset] = value
    compiled, reference = _encoders(vehicle, True)
    compiled_sender, reference_sender = _senders()
    with pytest.raises(error):
        reference.encode(FrameValues(values), reference_sender)
    with pytest.raises(error):
        compiled.encode(FrameValues(values), compiled_sender)
    assert compiled_sender.sequence == reference_sender.sequence


def test_a_signing_sender_gets_signed_frames(vehicle):
    """Signed links go through pymavlink's pack, as every other signed frame does: a receiver
    with the key takes all five, and refuses the unsigned kernel-framed ones."""
    world = load_world("ideal")
    physics = OctoPhysics(vehicle, 0, world, "compiled")
    physics.reset_hover(np.zeros(3))
    frame = SensorModel(world, vehicle, 0, 1.0 / vehicle.rates.control_hz).sample(physics)
    key = bytes(range(32))
    compiled, _ = _encoders(vehicle, True)
    signed = compiled.encode(frame, Codec(1, 51, signing_key=key).main_sender)
    unsigned = compiled.encode(frame, Codec(1, 51).main_sender)
    receiver = Codec(1, 1, signing_key=key)
    assert len(receiver.parse(signed)) == 5 and receiver.rejected == 0
    assert receiver.parse(unsigned) == [] and receiver.rejected == 5
