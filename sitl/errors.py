"""The root of sitl's errors, so a caller catches one type."""

from __future__ import annotations

__all__ = ["SitlError"]


class SitlError(Exception):
    """A failure the user can act on, told in one line; `octo` exits with `exit_code`."""

    exit_code: int = 1
