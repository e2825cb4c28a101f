"""The LiPo pack: open-circuit voltage from the state of charge, sag over the internal
resistance, drain by the current the rotors' shaft power asks for (docs/physics.md, Battery)."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

from .world import BatteryParams

__all__ = ["LipoPack", "PackReading", "cell_ocv_v"]

# Resting cell voltage of a LiPo against its state of charge: the usual published chart of
# rested 1C discharges (ours: the mean of common RC-industry tables; 4.20 V full, 3.27 V empty).
_SOC_POINTS = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
_CELL_OCV_V = (3.27, 3.61, 3.69, 3.73, 3.77, 3.79, 3.82, 3.87, 3.93, 4.00, 4.08, 4.20)
_S_PER_H = 3600.0


def cell_ocv_v(charge_frac: float) -> float:
    """Open-circuit voltage of one cell at a state of charge in [0, 1] (linear between points;
    plain floats: it runs every frame, where numpy's per-call cost would dominate)."""
    soc = min(1.0, max(0.0, charge_frac))
    right = min(len(_SOC_POINTS) - 1, max(1, bisect.bisect_right(_SOC_POINTS, soc)))
    s0, s1 = _SOC_POINTS[right - 1], _SOC_POINTS[right]
    v0, v1 = _CELL_OCV_V[right - 1], _CELL_OCV_V[right]
    return v0 + (v1 - v0) * (soc - s0) / (s1 - s0)


@dataclass(frozen=True)
class PackReading:
    """What a power module measures at the pack's terminals, and the true charge left."""

    voltage_v: float
    current_a: float
    charge_frac: float


class LipoPack:
    """E = n·OCV(SoC); V = E − I R with I = P_shaft/(η V) + I_avionics; dSoC/dt = −I/C."""

    def __init__(self, params: BatteryParams) -> None:
        self.params = params
        self.charge_frac = params.initial_charge_frac
        self.reading = self._terminal(0.0)

    def draw(self, shaft_power_w: float, dt_s: float) -> PackReading:
        """Supply `shaft_power_w` to the rotors for `dt_s`; returns the terminal reading."""
        self.reading = self._terminal(max(0.0, shaft_power_w) / self.params.drive_efficiency_frac)
        capacity_mah = self.params.capacity_mah
        if capacity_mah > 0.0:
            used = self.reading.current_a * dt_s / _S_PER_H / (capacity_mah / 1000.0)
            self.charge_frac = max(0.0, self.charge_frac - used)
        return self.reading

    def _terminal(self, motor_power_w: float) -> PackReading:
        """Solve V = E' − R·P/V (E' = E − R·I_avionics), the higher root: the operating point.

        Beyond the pack's maximum power E'²/4R there is no root; the voltage then sits at E'/2,
        the maximum power point, and the motors get less than they ask."""
        p = self.params
        resistance = p.internal_resistance_ohm
        emf_v = p.cells * cell_ocv_v(self.charge_frac) - resistance * p.avionics_current_a
        if resistance == 0.0:
            voltage, motor_current = emf_v, motor_power_w / emf_v
        else:
            discriminant = emf_v * emf_v - 4.0 * resistance * motor_power_w
            voltage = 0.5 * (emf_v + math.sqrt(max(0.0, discriminant)))
            motor_current = (emf_v - voltage) / resistance
        return PackReading(voltage, motor_current + p.avionics_current_a, self.charge_frac)
