"""AUTOPILOT_VERSION: the PX4 release followed, a uid stable per system id, vendor/product."""

from __future__ import annotations

from sitl.fc.mavlink.identity import FOLLOWS_PX4, PRODUCT_ID, VENDOR_ID, autopilot_version
from sitl.link import mavlink

from ..fuzz.harness import InProcessFc

M = mavlink


def test_the_version_is_px4_1_15_0_official_which_qgc_accepts():
    version = autopilot_version(1).flight_sw_version
    assert (version >> 24, version >> 16 & 0xFF, version >> 8 & 0xFF) == FOLLOWS_PX4 == (1, 15, 0)
    assert version & 0xFF == M.FIRMWARE_VERSION_TYPE_OFFICIAL
    assert version >= (1 << 24 | 4 << 16 | 1 << 8)  # QGC's PX4 plugin warns below v1.4.1


def test_the_uid_is_stable_for_a_system_id_and_differs_between_vehicles():
    one, again, two = autopilot_version(1), autopilot_version(1), autopilot_version(2)
    assert one.uid == again.uid and one.uid2 == again.uid2
    assert one.uid != two.uid and one.uid2 != two.uid2
    assert one.uid != 0 and (one.vendor_id, one.product_id) == (VENDOR_ID, PRODUCT_ID)


def test_the_fc_answers_with_its_own_system_ids_uid(vehicle):
    fc = InProcessFc(vehicle)
    command = M.MAVLink_command_long_message(
        1, 1, M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 0, 1, *[0] * 6
    )
    (version,) = [m for m in fc.handle(command) if m.get_type() == "AUTOPILOT_VERSION"]
    assert version.uid == autopilot_version(1).uid
    assert version.capabilities & M.MAV_PROTOCOL_CAPABILITY_MAVLINK2
