"""COMMAND_LONG with retries and COMMAND_ACK handling; a refusal carries the vehicle's reason."""

from __future__ import annotations

import queue
from dataclasses import dataclass
from typing import Any

from ..dialect import mavlink
from ..errors import OctoGcsError
from ..link import Link, LinkError
from ..vehicle import MAV_RESULT_CANCELLED, VehicleModel, enum_label
from .events import EventBus
from .inbox import arrivals, await_reply

__all__ = ["CommandError", "CommandOutcome", "CommandService", "command_name", "result_name"]

_ACK = mavlink.MAVLINK_MSG_ID_COMMAND_ACK
_STATUSTEXT = mavlink.MAVLINK_MSG_ID_STATUSTEXT
_OK = (mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_IN_PROGRESS)
_REASON_WAIT_S = 0.5


def command_name(command: int) -> str:
    """`NAV_TAKEOFF` for 22."""
    return enum_label("MAV_CMD", command)


def result_name(result: int) -> str:
    """`DENIED` for 2."""
    return "CANCELLED" if result == MAV_RESULT_CANCELLED else enum_label("MAV_RESULT", result)


class CommandError(OctoGcsError, RuntimeError):
    """A command was refused or never answered; the message says why in one line."""

    def __init__(self, message: str, result: int | None = None, reason: str | None = None):
        super().__init__(message)
        self.result = result
        self.reason = reason


@dataclass(frozen=True)
class CommandOutcome:
    """An accepted command's ACK."""

    command: int
    result: int
    progress: int
    attempts: int


class CommandService:
    """Sends COMMAND_LONG to the link's target, resending until a COMMAND_ACK arrives."""

    def __init__(
        self,
        link: Link,
        model: VehicleModel,
        events: EventBus | None = None,
        retries: int = 3,
        ack_timeout_s: float = 1.0,
    ) -> None:
        self.link = link
        self.model = model
        self.events = events or EventBus()
        self.retries = retries
        self.ack_timeout_s = ack_timeout_s

    def send(self, command: int, *params: float) -> CommandOutcome:
        """Send and wait for the ACK; raises CommandError unless ACCEPTED or IN_PROGRESS."""
        if self.link.target is None:
            raise CommandError(f"{command_name(command)}: no vehicle heard yet")
        values = [float(p) for p in params] + [0.0] * (7 - len(params))
        name = command_name(command)
        self.events.emit("command", name, command=command, params=values)

        def wanted(msg: Any) -> bool:
            msg_id = msg.get_msgId()
            return bool((msg_id == _ACK and msg.command == command) or msg_id == _STATUSTEXT)

        with self.link.collect(wanted) as inbox:
            ack, texts, attempts = self._exchange(command, values, inbox)
            if ack is None:
                raise CommandError(f"{name}: no COMMAND_ACK after {attempts} tries")
            self.events.emit("ack", name, command=command, result=result_name(ack.result))
            if ack.result in _OK:
                return CommandOutcome(command, ack.result, ack.progress, attempts)
            reason = _reason(texts) or _reason(_drain(inbox, _REASON_WAIT_S))
        message = f"{name} refused ({result_name(ack.result)})"
        raise CommandError(
            f"{message}: {reason}" if reason else message, result=ack.result, reason=reason
        )

    def _exchange(
        self, command: int, values: list[float], inbox: queue.Queue[Any]
    ) -> tuple[Any | None, list[Any], int]:
        target_system, target_component = self.link.target or (1, 1)
        texts: list[Any] = []
        for attempt in range(self.retries):
            try:
                self.link.send(
                    mavlink.MAVLink_command_long_message(
                        target_system, target_component, command, attempt, *values
                    )
                )
            except LinkError as exc:
                raise CommandError(f"{command_name(command)}: {exc}") from exc
            new_texts, reply = await_reply(inbox, self.ack_timeout_s)
            texts += new_texts
            if reply is not None:
                return reply, texts, attempt + 1
        return None, texts, self.retries


def _drain(inbox: queue.Queue[Any], wait_s: float) -> list[Any]:
    """The first STATUSTEXT arriving within `wait_s` (a reason may follow its ACK)."""
    text = next((m for m in arrivals(inbox, wait_s) if m.get_msgId() == _STATUSTEXT), None)
    return [] if text is None else [text]


def _reason(texts: list[Any]) -> str | None:
    """The most severe STATUSTEXT (lowest severity number), latest first."""
    if not texts:
        return None
    worst = min(texts, key=lambda msg: msg.severity)
    return str(worst.text)
