"""The Textual front end: `run_tui` opens it on a link URL."""

from __future__ import annotations

from pathlib import Path

from ..link import GCS_COMPONENT_ID, GCS_SYSTEM_ID
from ..session import DEFAULT_URL, GcsSession
from .app import OctoGcsApp

__all__ = ["OctoGcsApp", "run_session", "run_tui"]


def run_tui(
    url: str = DEFAULT_URL,
    system_id: int = GCS_SYSTEM_ID,
    record: Path | None = None,
    signing_key: bytes | None = None,
) -> int:
    """Open the TUI on `url` until the user quits (raises LinkError for a bad URL,
    PortInUseError for a busy port)."""
    return run_session(GcsSession(url, system_id, GCS_COMPONENT_ID, signing_key).start(), record)


def run_session(session: GcsSession, record: Path | None = None) -> int:
    """The TUI on an open session until the user quits, or SIGTERM or SIGHUP; closes it."""
    try:
        result = OctoGcsApp(session, record=record, stop_on_signals=True).run()
    finally:
        session.stop()
    return int(result or 0)
