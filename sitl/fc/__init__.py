"""The FC process: scheduler, modes, parameters, failsafes and MAVLink around FlightCore."""

from .process import FcConfig, FlightController

__all__ = ["FcConfig", "FlightController"]
