"""Home as the commander hands it on: where it was found in the local frame, and that frame's
geodetic origin (for telemetry, guided commands and mission items)."""

from __future__ import annotations

from dataclasses import dataclass

from ...geo import GeoOrigin

__all__ = ["HomePosition"]


@dataclass(frozen=True)
class HomePosition:
    """Where the run's home was found."""

    origin: GeoOrigin  # geodetic point of local (0, 0, 0)
    ned_m: tuple[float, float, float]  # home in the local frame
