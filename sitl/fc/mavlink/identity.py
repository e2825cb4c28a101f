"""Who this FC says it is (AUTOPILOT_VERSION): the PX4 release whose MAVLink behaviour it
follows, its capabilities, a uid stable for a system id, and vendor/product ids.

The version is PX4 v1.15.0, the release whose stream defaults, parameter protocol and
command handling the FC copies (docs/mavlink.md); QGC's PX4 plugin warns below v1.4.1.
"""

from __future__ import annotations

import hashlib
from typing import Any

from ...link import mavlink

__all__ = ["FOLLOWS_PX4", "PRODUCT_ID", "VENDOR_ID", "autopilot_version", "capabilities", "uid"]

M = mavlink
FOLLOWS_PX4 = (1, 15, 0)
"""The PX4 release (major, minor, patch) whose behaviour this FC follows."""
VENDOR_ID = 0x1209
"""pid.codes, the open-source USB vendor id: there is no board, the pair only names the model."""
PRODUCT_ID = 0x0001
"""pid.codes' test product id (0x0001)."""
_OFFICIAL = 0xFF  # FIRMWARE_VERSION_TYPE_OFFICIAL in the version's lowest byte
_UID_DOMAIN = b"octogcs sitl fc, system "


def capabilities() -> int:
    """AUTOPILOT_VERSION.capabilities: MAVLink 2, byte-wise params, attitude target, COMMAND_INT."""
    return (
        M.MAV_PROTOCOL_CAPABILITY_MAVLINK2
        | M.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE
        | M.MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET
        | M.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
        | M.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
        | M.MAV_PROTOCOL_CAPABILITY_MISSION_INT
    )


def uid(system_id: int) -> tuple[int, list[int]]:
    """(uid, uid2): 8 and 18 bytes of SHA-256 of the system id, so one vehicle keeps its id
    across restarts and two vehicles (two system ids) can be told apart."""
    digest = hashlib.sha256(_UID_DOMAIN + str(system_id).encode()).digest()
    return int.from_bytes(digest[:8], "little"), list(digest[8:26])


def autopilot_version(system_id: int) -> Any:
    """AUTOPILOT_VERSION: PX4 v1.15.0 official as flight_sw_version, this system's uid."""
    major, minor, patch = FOLLOWS_PX4
    version = major << 24 | minor << 16 | patch << 8 | _OFFICIAL
    uid64, uid2 = uid(system_id)
    return M.MAVLink_autopilot_version_message(
        capabilities(),
        version,
        0,  # no middleware and no OS of their own (one Python process)
        0,
        0,
        [0] * 8,
        [0] * 8,
        [0] * 8,
        VENDOR_ID,
        PRODUCT_ID,
        uid64,
        uid2,
    )
