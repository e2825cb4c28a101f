"""Home as the commander keeps it: where it is in the local frame, its geodetic frame (for
mission items), and whether it counts now (a lost simulator unsets it until frames resume)."""

from __future__ import annotations

import numpy as np

from ...geo import GeoOrigin

__all__ = ["Home"]


class Home:
    """The commander's home: set when the process finds it, unset while the simulator is lost."""

    def __init__(self) -> None:
        self.known = False
        self.ned_m = np.zeros(3)  # home in the local frame
        self.origin: GeoOrigin | None = None  # home's geodetic frame, for mission items

    def found(self, ned_m: tuple[float, float, float], origin: GeoOrigin | None) -> None:
        """Home is at `ned_m` in the local frame, `origin` its geodetic frame."""
        self.known = True
        self.ned_m = np.array(ned_m, dtype=float)
        self.origin = origin
