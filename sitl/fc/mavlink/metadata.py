"""Component metadata (COMPONENT_METADATA and the files it points to), so QGC shows this FC's
own parameter descriptions, units and ranges instead of its bundled PX4 ones.

Two JSON files, built once from the parameter table and served read-only over MAVLink FTP: the
general file (COMP_METADATA_TYPE_GENERAL) names the parameter file and its CRC32, the
parameter file follows mavlink's component_metadata/parameter.schema.json.
"""

from __future__ import annotations

import json
import zlib
from collections.abc import Sequence
from typing import Any

from ...link import mavlink
from ..params import INT32, ParamSpec
from .identity import FOLLOWS_PX4

__all__ = ["GENERAL_PATH", "PARAMETER_PATH", "ComponentMetadata"]

M = mavlink
GENERAL_PATH = "octo/general.json"
"""Where the general metadata file is on the FC's MAVLink FTP (its URI is mftp://GENERAL_PATH)."""
PARAMETER_PATH = "octo/parameters.json"
_PARAMETER_FILE_VERSION = 3  # the schema's minimum
_DECIMALS = 3


def _parameter(spec: ParamSpec) -> dict[str, Any]:
    """One parameter's entry: its type, description, unit, default and range."""
    integer = spec.type == INT32
    entry: dict[str, Any] = {
        "name": spec.name,
        "type": "Int32" if integer else "Float",
        "shortDesc": spec.description,
        "group": spec.name.split("_", 1)[0],
        "default": int(spec.default) if integer else spec.default,
        "min": int(spec.min) if integer else spec.min,
        "max": int(spec.max) if integer else spec.max,
    }
    if spec.unit:
        entry["units"] = spec.unit
    if not integer:
        entry["decimalPlaces"] = _DECIMALS
    return entry


class ComponentMetadata:
    """The metadata files of one FC (path → bytes) and the COMPONENT_METADATA that names them."""

    def __init__(self, specs: Sequence[ParamSpec]) -> None:
        parameters = _dump(
            {"version": _PARAMETER_FILE_VERSION, "parameters": [_parameter(s) for s in specs]}
        )
        major, minor, patch = FOLLOWS_PX4
        general = _dump(
            {
                "version": 1,
                "vendorName": "OctoGCS",
                "modelName": "octo fc: passive-hinge tilt-rotor octocopter (SITL)",
                "firmwareVersion": f"{major}.{minor}.{patch}",
                "metadataTypes": [
                    {
                        "type": M.COMP_METADATA_TYPE_PARAMETER,
                        "uri": f"mftp://{PARAMETER_PATH}",
                        "fileCrc": zlib.crc32(parameters),
                    }
                ],
            }
        )
        self.files = {GENERAL_PATH: general, PARAMETER_PATH: parameters}
        self._general_crc = zlib.crc32(general)

    def message(self, time_boot_ms: int) -> Any:
        """COMPONENT_METADATA: the general file's URI and CRC32."""
        uri = f"mftp://{GENERAL_PATH}".encode()
        return M.MAVLink_component_metadata_message(time_boot_ms, self._general_crc, uri)


def _dump(content: dict[str, Any]) -> bytes:
    """Compact, key-ordered JSON: the same table always gives the same bytes (and CRC)."""
    return json.dumps(content, separators=(",", ":"), sort_keys=True, allow_nan=False).encode()
