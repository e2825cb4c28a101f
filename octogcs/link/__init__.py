"""Transport layer: one pymavlink connection in a thread, with reconnects and link statistics."""

from .connection import GCS_COMPONENT_ID, GCS_SYSTEM_ID, Link, LinkError, Listener
from .stats import LinkState, LinkStats, RateMeter, SequenceCounter

__all__ = [
    "GCS_COMPONENT_ID",
    "GCS_SYSTEM_ID",
    "Link",
    "LinkError",
    "LinkState",
    "LinkStats",
    "Listener",
    "RateMeter",
    "SequenceCounter",
]
