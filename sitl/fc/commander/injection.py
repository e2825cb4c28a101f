"""Injected failures (MAV_CMD_INJECT_FAILURE): motors off and the units that shut down, or the
GPS receiver silenced; each handed on as an order for the simulator, where it happens."""

from __future__ import annotations

import numpy as np

from firmware_model import ROTOR_COUNT, UNIT_COUNT

from ...link import mavlink
from ..topics.failures import FailureOrder
from ..topics.reporter import SEV_CRITICAL, SEV_INFO, Reporter

__all__ = ["FailureInjection"]

_ROTORS_PER_UNIT = ROTOR_COUNT // UNIT_COUNT


class FailureInjection:
    """What has been failed on purpose, and the orders that tell the simulator (where the
    rotor stops, or the receiver goes quiet), queued for its next frame."""

    def __init__(self, report: Reporter) -> None:
        self.report = report
        self._off: set[int] = set()  # 0-based motor indices
        self._outbox: list[FailureOrder] = []

    def inject_motors(self, motors: list[int], failed: bool) -> tuple[bool, ...]:
        """Fail (or restore) `motors` (0-based); returns the unit health that follows."""
        for motor in motors:
            if failed:
                self._off.add(motor)
            else:
                self._off.discard(motor)
        instance = 0 if len(motors) > 1 else motors[0] + 1
        self._forward(mavlink.FAILURE_UNIT_SYSTEM_MOTOR, failed, instance)
        health = self.unit_health()
        out = [i + 1 for i, ok in enumerate(health) if not ok]
        which = "every motor" if instance == 0 else f"motor {instance}"
        self.report.say(
            SEV_CRITICAL if failed else SEV_INFO,
            f"{which} {'failed' if failed else 'restored'}: "
            + (f"unit {', '.join(map(str, out))} shut down" if out else "all units flying"),
        )
        return health

    def inject_gps(self, failed: bool) -> None:
        """Silence (or restore) the GPS receiver; the estimator finds out as a real one would,
        from the fixes that stop coming."""
        self._forward(mavlink.FAILURE_UNIT_SENSOR_GPS, failed, 0)
        self.report.say(
            SEV_CRITICAL if failed else SEV_INFO, f"GPS {'failed' if failed else 'restored'}"
        )

    def _forward(self, unit: int, failed: bool, instance: int) -> None:
        self._outbox.append(FailureOrder(unit, failed, instance))

    def unit_health(self) -> tuple[bool, ...]:
        """A unit is healthy while none of its rotors has failed (its hinge needs both)."""
        return tuple(
            all(_ROTORS_PER_UNIT * unit + k not in self._off for k in range(_ROTORS_PER_UNIT))
            for unit in range(UNIT_COUNT)
        )

    def rotors_running(self) -> np.ndarray:
        """1.0 for each rotor of a healthy unit, 0.0 for both rotors of a unit shut down."""
        return np.repeat(np.array(self.unit_health(), dtype=float), _ROTORS_PER_UNIT)

    def take_outbox(self) -> tuple[FailureOrder, ...]:
        """The orders for the simulator since the last call, in order."""
        outbox = tuple(self._outbox)
        self._outbox.clear()
        return outbox

    def clear(self) -> None:
        """A new physics run starts with every rotor turning (and, its own, a working GPS)."""
        self._off.clear()
        self._outbox.clear()
