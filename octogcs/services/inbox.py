"""Reading a `Link.collect` inbox against a deadline: replies and the STATUSTEXTs beside them."""

from __future__ import annotations

import queue
import time
from collections.abc import Iterator
from typing import Any

from ..dialect import mavlink

__all__ = ["arrivals", "await_reply"]

_STATUSTEXT = mavlink.MAVLINK_MSG_ID_STATUSTEXT


def arrivals(inbox: queue.Queue[Any], wait_s: float) -> Iterator[Any]:
    """Messages as they arrive in `inbox`, until `wait_s` has passed."""
    deadline = time.monotonic() + wait_s
    while (left := deadline - time.monotonic()) > 0:
        try:
            yield inbox.get(timeout=left)
        except queue.Empty:
            return


def await_reply(inbox: queue.Queue[Any], wait_s: float) -> tuple[list[Any], Any | None]:
    """The STATUSTEXTs and the first other message (None if none) within `wait_s`: a vehicle's
    reason for a refusal comes as a STATUSTEXT beside the reply."""
    texts: list[Any] = []
    for msg in arrivals(inbox, wait_s):
        if msg.get_msgId() != _STATUSTEXT:
            return texts, msg
        texts.append(msg)
    return texts, None
