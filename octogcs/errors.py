"""The root of octogcs's errors, so a caller (the TUI, the CLI) catches one type."""

from __future__ import annotations

__all__ = ["OctoGcsError"]


class OctoGcsError(Exception):
    """A failure the user can act on, told in one line; `octogcs` exits with `exit_code`."""

    exit_code: int = 1
