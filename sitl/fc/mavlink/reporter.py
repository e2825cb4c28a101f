"""Where the FC's packages report in the process: STATUSTEXT and COMMAND_ACK to every GCS
link (through the handler), STATUSTEXT mirrored to the log."""

from __future__ import annotations

from typing import TextIO

from .gcs import GcsHandler

__all__ = ["GcsReporter"]


class GcsReporter:
    """STATUSTEXT and ACKs to the GCS links, STATUSTEXT mirrored to the log."""

    def __init__(self, log: TextIO) -> None:
        self.log = log
        self.gcs: GcsHandler | None = None

    def say(self, severity: int, text: str) -> None:
        """STATUSTEXT to every GCS link (once there is a handler) and a line in the log."""
        self.log.write(f"octo fc: {text}\n")
        self.log.flush()
        if self.gcs is not None:
            self.gcs.say(severity, text)

    def ack(self, command: int, result: int, progress: int = 0) -> None:
        """COMMAND_ACK to every GCS link (once there is a handler)."""
        if self.gcs is not None:
            self.gcs.ack(command, result, progress)
