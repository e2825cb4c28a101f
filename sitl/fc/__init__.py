"""The FC process: scheduler, modes, parameters, failsafes and MAVLink around FlightCore."""

from .config import FcConfig
from .process import FlightController

__all__ = ["FcConfig", "FlightController"]
