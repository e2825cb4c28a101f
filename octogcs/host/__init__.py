"""What the programs need from the host OS: a child that dies with its parent, and naming
the process that holds a port."""

from .lifeline import child_env, die_with, follow_parent, interrupt_on_stop_signals
from .ports import PortInUseError, port_in_use

__all__ = [
    "PortInUseError",
    "child_env",
    "die_with",
    "follow_parent",
    "interrupt_on_stop_signals",
    "port_in_use",
]
