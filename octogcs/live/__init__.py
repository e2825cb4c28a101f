"""Live view: `octogcs --foxglove [HOST:]PORT` serves the flight to Foxglove as it happens."""

from .address import (
    DEFAULT_HOST,
    DEFAULT_PORT,
    LiveAddressError,
    check_live_host,
    parse_address,
)
from .server import LiveView, LiveViewError, live_view

__all__ = [
    "DEFAULT_HOST",
    "DEFAULT_PORT",
    "LiveAddressError",
    "LiveView",
    "LiveViewError",
    "check_live_host",
    "live_view",
    "parse_address",
]
