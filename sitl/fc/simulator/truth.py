"""The simulator's true state as it arrives on the simulator link: flown on only with
EKF_TYPE truth, and forwarded to the ground stations as OCTO_GROUND_TRUTH for scoring."""

from __future__ import annotations

from typing import Any

import numpy as np

from firmware_model import VehicleEstimate

from ...link import Outgoing, mavlink

__all__ = ["SimTruth"]


class SimTruth:
    """The last HIL_STATE_QUATERNION and OCTO_UNIT_STATE, used only when both are of a frame."""

    def __init__(self) -> None:
        self._state: Any = None
        self._units: Any = None

    def reset(self) -> None:
        """Forget a previous run's state."""
        self._state = self._units = None

    def on_state(self, msg: Any) -> None:
        """Keep a HIL_STATE_QUATERNION."""
        self._state = msg

    def on_units(self, msg: Any) -> None:
        """Keep an OCTO_UNIT_STATE."""
        self._units = msg

    def _of(self, time_us: int) -> tuple[Any, Any] | None:
        state, units = self._state, self._units
        if state is None or units is None or not state.time_usec == units.time_usec == time_us:
            return None
        return state, units

    def estimate(self, time_us: int) -> VehicleEstimate | None:
        """The truth of the frame at `time_us` as the FC's estimate (None: not this frame's)."""
        both = self._of(time_us)
        if both is None:
            return None
        state, units = both
        return VehicleEstimate(
            pos_ned_m=np.array(units.pos_ned),
            vel_ned_mps=np.array(units.vel_ned),
            q_wb=np.array(state.attitude_quaternion),
            rates_body_rps=np.array([state.rollspeed, state.pitchspeed, state.yawspeed]),
            unit_tilt_rad=np.array(units.tilt),
            unit_rate_rps=np.array(units.unit_rate),
        )

    def ground_truth(self, time_us: int) -> Outgoing | None:
        """OCTO_GROUND_TRUTH of the frame at `time_us`, as its class and arguments (None: no
        truth of that frame)."""
        both = self._of(time_us)
        if both is None:
            return None
        state, units = both
        return mavlink.MAVLink_octo_ground_truth_message, (
            time_us,
            state.attitude_quaternion,
            units.pos_ned,
            units.vel_ned,
            [state.rollspeed, state.pitchspeed, state.yawspeed],
            units.tilt,
            units.wind_ned,
        )
