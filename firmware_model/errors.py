"""The root of firmware_model's errors, so a caller catches one type."""

from __future__ import annotations

__all__ = ["FirmwareModelError"]


class FirmwareModelError(Exception):
    """Something firmware_model was given cannot be used; the message says why in one line."""
