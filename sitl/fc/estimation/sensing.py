"""The simulator link's sensor messages decoded into the estimator's SensorFrame.

HIL_GPS and OCTO_UNIT_SENSOR arrive before the HIL_SENSOR that closes a frame; GPS is kept
until that frame takes it. Positions come out in the local NED frame of the FC's origin.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from firmware_model.sensing import (
    BaroSample,
    GpsSample,
    ImuSample,
    MagSample,
    SensorFrame,
    UnitSample,
)

from ...geo import GeoOrigin, isa_altitude_m

__all__ = ["SensorDecoder"]

_MAG_BITS = 0b111 << 6  # HIL_SENSOR fields_updated: xmag, ymag, zmag
_BARO_BIT = 1 << 9  # abs_pressure


class SensorDecoder:
    """Assembles one SensorFrame per HIL_SENSOR from the messages of its frame."""

    def __init__(self, origin: GeoOrigin) -> None:
        self.origin = origin
        self._gps: GpsSample | None = None
        self._units: Any = None

    def reset(self) -> None:
        """Forget a previous run's messages."""
        self._gps = self._units = None

    def on_gps(self, msg: Any) -> None:
        """Keep a HIL_GPS for the frame it arrives in (lat/lon 1e-7 deg, alt mm, cm/s)."""
        north, east, down = self.origin.to_local(msg.lat / 1e7, msg.lon / 1e7, msg.alt / 1000.0)
        self._gps = GpsSample(
            pos_ned_m=np.array([north, east, down]),
            vel_ned_mps=np.array([msg.vn, msg.ve, msg.vd]) / 100.0,
            fix_type=int(msg.fix_type),
        )

    def on_units(self, msg: Any) -> None:
        """Keep an OCTO_UNIT_SENSOR for the frame with its time."""
        self._units = msg

    def frame(self, msg: Any) -> SensorFrame | None:
        """The frame a HIL_SENSOR closes (None while its units' sample is missing)."""
        units = self._units
        if units is None or units.time_usec != msg.time_usec:
            return None
        gps, self._gps = self._gps, None
        baro = None
        if msg.fields_updated & _BARO_BIT and msg.abs_pressure > 0.0:
            baro = BaroSample(height_m=isa_altitude_m(msg.abs_pressure) - self.origin.alt_m)
        mag = None
        if msg.fields_updated & _MAG_BITS == _MAG_BITS:
            mag = MagSample(field_body_gauss=np.array([msg.xmag, msg.ymag, msg.zmag]))
        return SensorFrame(
            time_s=msg.time_usec * 1e-6,
            imu=ImuSample(
                accel_body_mps2=np.array([msg.xacc, msg.yacc, msg.zacc]),
                gyro_body_rps=np.array([msg.xgyro, msg.ygyro, msg.zgyro]),
            ),
            units=UnitSample(tilt_rad=np.array(units.tilt), rate_rps=np.array(units.unit_rate)),
            mag=mag,
            baro=baro,
            gps=gps,
        )
