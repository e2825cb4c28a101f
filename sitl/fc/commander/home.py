"""Home's one owner: where it was found this run, and whether it counts now (a lost simulator
unsets it until frames resume; telemetry still reports where it was found)."""

from __future__ import annotations

import numpy as np

from ...geo import GeoOrigin
from ..topics.home import HomePosition

__all__ = ["Home"]


class Home:
    """The commander's home: found once a run, unset while the simulator is lost."""

    def __init__(self) -> None:
        self.position: HomePosition | None = None
        self.known = False  # a pre-arm check: found, and the simulator not lost since

    @property
    def ned_m(self) -> np.ndarray:
        """Home in the local frame (the local origin before it is found)."""
        return np.zeros(3) if self.position is None else np.array(self.position.ned_m, float)

    @property
    def origin(self) -> GeoOrigin | None:
        """The local frame's geodetic origin (None before home is found)."""
        return None if self.position is None else self.position.origin

    def found(self, position: HomePosition) -> None:
        """Home is found: it counts from now on."""
        self.position = position
        self.known = True

    def lost(self) -> None:
        """The simulator is lost: home does not count until frames resume."""
        self.known = False

    def resumed(self) -> None:
        """Frames again after a silence: home counts again if it was found."""
        self.known = self.position is not None

    def forget(self) -> None:
        """A new run: home is found anew."""
        self.position = None
        self.known = False
