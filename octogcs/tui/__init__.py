"""The Textual front end: `run_tui` opens it on a link URL."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ..link import GCS_COMPONENT_ID, GCS_SYSTEM_ID
from ..session import DEFAULT_URL, GcsSession
from .app import OctoGcsApp

__all__ = ["OctoGcsApp", "run_tui"]


def run_tui(
    url: str = DEFAULT_URL,
    system_id: int = GCS_SYSTEM_ID,
    record: Path | None = None,
    signing_key: bytes | None = None,
    on_session: Callable[[GcsSession], None] | None = None,
) -> int:
    """Open the TUI on `url` until the user quits (raises LinkError for a bad URL).

    `on_session` sees the session first (the Foxglove live view attaches there).
    """
    session = GcsSession(url, system_id, GCS_COMPONENT_ID, signing_key).start()
    if on_session is not None:
        on_session(session)
    result = OctoGcsApp(session, record=record).run()
    return int(result or 0)
