"""What the ground station itself did (commands sent, ACKs, profile phases), for the recorder."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = ["EventBus", "GcsEvent"]


@dataclass(frozen=True)
class GcsEvent:
    """One event: `kind` is command, ack, profile or param; `fields` are JSON-able."""

    kind: str
    name: str
    fields: dict[str, Any] = field(default_factory=dict)
    time_ns: int = field(default_factory=time.time_ns)


class EventBus:
    """Fan-out of GcsEvents to any thread's listeners."""

    def __init__(self) -> None:
        self._listeners: list[Callable[[GcsEvent], None]] = []
        self._lock = threading.Lock()

    def subscribe(self, listener: Callable[[GcsEvent], None]) -> None:
        """Call `listener` with every event from now on."""
        with self._lock:
            self._listeners = [*self._listeners, listener]

    def unsubscribe(self, listener: Callable[[GcsEvent], None]) -> None:
        """Stop calling `listener`."""
        with self._lock:
            self._listeners = [item for item in self._listeners if item is not listener]

    def emit(self, kind: str, name: str, **fields: Any) -> GcsEvent:
        """Publish one event and return it."""
        event = GcsEvent(kind, name, fields)
        for listener in self._listeners:
            listener(event)
        return event
