"""Local NED ↔ WGS-84 about a home point (flat earth: the flights here span metres), and
altitude ↔ pressure by the ISA troposphere (what a barometer's altitude means)."""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "DEFAULT_HOME",
    "EARTH_RADIUS_M",
    "ISA_EXPONENT",
    "ISA_K_PER_M",
    "ISA_LAPSE_C_PER_M",
    "ISA_SEA_LEVEL_C",
    "SEA_LEVEL_HPA",
    "GeoOrigin",
    "isa_altitude_m",
    "isa_pressure_hpa",
    "isa_temperature_c",
    "origin_from_fix",
]

EARTH_RADIUS_M = 6_371_000.0
SEA_LEVEL_HPA = 1013.25
ISA_K_PER_M = 2.25577e-5  # lapse rate / sea-level temperature
ISA_EXPONENT = 5.25588  # g·M / (R·lapse rate)
ISA_SEA_LEVEL_C = 15.0
ISA_LAPSE_C_PER_M = 0.0065


@dataclass(frozen=True)
class GeoOrigin:
    """The geodetic point at local NED (0, 0, 0)."""

    lat_deg: float
    lon_deg: float
    alt_m: float  # above mean sea level

    def to_global(self, north_m: float, east_m: float, down_m: float) -> tuple[float, float, float]:
        """Latitude (deg), longitude (deg), altitude AMSL (m) of a local point."""
        lat = self.lat_deg + math.degrees(north_m / EARTH_RADIUS_M)
        lon = self.lon_deg + math.degrees(east_m / self.east_m_per_rad)
        return lat, lon, self.alt_m - down_m

    @property
    def east_m_per_rad(self) -> float:
        """Metres east per radian of longitude at the origin's latitude."""
        return EARTH_RADIUS_M * math.cos(math.radians(self.lat_deg))

    def to_local(self, lat_deg: float, lon_deg: float, alt_m: float) -> tuple[float, float, float]:
        """North, east, down (m) of a geodetic point."""
        north = math.radians(lat_deg - self.lat_deg) * EARTH_RADIUS_M
        east = (
            math.radians(lon_deg - self.lon_deg)
            * EARTH_RADIUS_M
            * math.cos(math.radians(self.lat_deg))
        )
        return north, east, self.alt_m - alt_m


DEFAULT_HOME = GeoOrigin(47.397742, 8.545594, 488.0)
"""PX4 SITL's default home (Zurich), so maps in ground stations open somewhere familiar."""


def origin_from_fix(
    lat_deg: float, lon_deg: float, alt_m: float, north_m: float, east_m: float, down_m: float
) -> GeoOrigin:
    """The origin that puts local (north, east, down) at the given fix (inverse of to_global)."""
    guess = GeoOrigin(lat_deg, lon_deg, alt_m + down_m)
    lat, lon, _ = guess.to_global(north_m, east_m, 0.0)
    return GeoOrigin(2.0 * lat_deg - lat, 2.0 * lon_deg - lon, alt_m + down_m)


def isa_pressure_hpa(alt_m: float) -> float:
    """ISA troposphere static pressure at an altitude AMSL."""
    return float(SEA_LEVEL_HPA * (1.0 - ISA_K_PER_M * alt_m) ** ISA_EXPONENT)


def isa_temperature_c(alt_m: float) -> float:
    """ISA troposphere temperature at an altitude AMSL."""
    return ISA_SEA_LEVEL_C - ISA_LAPSE_C_PER_M * alt_m


def isa_altitude_m(pressure_hpa: float) -> float:
    """The altitude AMSL of an ISA pressure (inverse of isa_pressure_hpa)."""
    return float((1.0 - (pressure_hpa / SEA_LEVEL_HPA) ** (1.0 / ISA_EXPONENT)) / ISA_K_PER_M)
