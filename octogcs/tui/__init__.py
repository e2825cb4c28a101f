"""The Textual front end: `run_tui` opens it on a link URL."""

from __future__ import annotations

import os
import signal
from collections.abc import Callable
from pathlib import Path
from types import FrameType

from ..link import GCS_COMPONENT_ID, GCS_SYSTEM_ID
from ..session import DEFAULT_URL, GcsSession
from .app import OctoGcsApp

__all__ = ["OctoGcsApp", "run_session", "run_tui"]


def run_tui(
    url: str = DEFAULT_URL,
    system_id: int = GCS_SYSTEM_ID,
    record: Path | None = None,
    signing_key: bytes | None = None,
    on_session: Callable[[GcsSession], None] | None = None,
) -> int:
    """Open the TUI on `url` until the user quits (raises LinkError for a bad URL,
    PortInUseError for a busy port); `on_session` sees the session first (the Foxglove live
    view attaches there)."""
    session = GcsSession(url, system_id, GCS_COMPONENT_ID, signing_key).start()
    if on_session is not None:
        on_session(session)
    return run_session(session, record)


def run_session(
    session: GcsSession, record: Path | None = None, on_hang_up: Callable[[], None] | None = None
) -> int:
    """The TUI on an open session until the user quits or SIGTERM comes; closes the session.

    SIGHUP (the terminal closed) closes the session, calls `on_hang_up` and exits at once,
    status 0: Textual cannot shut down on a terminal that is gone (its output thread dies on
    the first failed write and the next ones block for ever), and nothing is left to draw on.
    """

    def hang_up(signum: int, frame: FrameType | None) -> None:
        session.stop()
        if on_hang_up is not None:
            on_hang_up()
        os._exit(0)

    previous = signal.signal(signal.SIGHUP, hang_up)
    try:
        result = OctoGcsApp(session, record=record, stop_on_signals=True).run()
    finally:
        signal.signal(signal.SIGHUP, previous)
        session.stop()
    return int(result or 0)
