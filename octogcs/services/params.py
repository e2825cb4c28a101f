"""The parameter protocol: list (re-requesting gaps), get, set with echo check, file save/load."""

from __future__ import annotations

import queue
import struct
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..dialect import mavlink
from ..errors import OctoGcsError
from ..link import Link, LinkError
from ..vehicle import ParamValue, VehicleModel, encode_param
from .events import EventBus
from .inbox import await_reply

__all__ = ["ParamError", "ParamService", "read_param_file", "write_param_file"]

_PARAM_VALUE = mavlink.MAVLINK_MSG_ID_PARAM_VALUE
_STATUSTEXT = mavlink.MAVLINK_MSG_ID_STATUSTEXT
_FILE_HEADER = "# Onboard parameters (QGroundControl format: sysid compid name value type)"


class ParamError(OctoGcsError, RuntimeError):
    """A parameter operation failed; the message says why in one line."""


def _same_float32(a: float, b: float) -> bool:
    return struct.pack("<f", a) == struct.pack("<f", b)


class ParamService:
    """Parameters of the link's target; values land in `model.params`."""

    def __init__(
        self,
        link: Link,
        model: VehicleModel,
        events: EventBus | None = None,
        retries: int = 3,
        timeout_s: float = 1.0,
    ) -> None:
        self.link = link
        self.model = model
        self.events = events or EventBus()
        self.retries = retries
        self.timeout_s = timeout_s

    def _target(self) -> tuple[int, int]:
        if self.link.target is None:
            raise ParamError("no vehicle heard yet")
        return self.link.target

    def _send(self, msg: Any) -> None:
        try:
            self.link.send(msg)
        except LinkError as exc:
            raise ParamError(str(exc)) from exc

    def fetch_all(self, timeout_s: float = 10.0) -> dict[str, ParamValue]:
        """PARAM_REQUEST_LIST, then PARAM_REQUEST_READ for every missing index."""
        system, component = self._target()
        seen: dict[int, Any] = {}
        count: int | None = None
        deadline = time.monotonic() + timeout_s
        with self.link.collect(lambda m: m.get_msgId() == _PARAM_VALUE) as inbox:
            self._send(mavlink.MAVLink_param_request_list_message(system, component))
            while (count is None or len(seen) < count) and time.monotonic() < deadline:
                try:
                    msg = inbox.get(timeout=min(self.timeout_s, deadline - time.monotonic()))
                except queue.Empty:
                    self._request_missing(seen, count)
                    continue
                seen[msg.param_index] = msg
                count = msg.param_count
        if count is None or len(seen) < count:
            have = len(seen)
            raise ParamError(f"received {have} of {count if count is not None else '?'} params")
        return dict(self.model.params)

    def _request_missing(self, seen: dict[int, Any], count: int | None) -> None:
        system, component = self._target()
        if count is None:
            self._send(mavlink.MAVLink_param_request_list_message(system, component))
            return
        for index in [i for i in range(count) if i not in seen][:20]:
            self._send(mavlink.MAVLink_param_request_read_message(system, component, b"", index))

    def get(self, name: str) -> ParamValue:
        """Read one parameter by name."""
        system, component = self._target()
        with self.link.collect(lambda m: _is_value_of(m, name)) as inbox:
            for _ in range(self.retries):
                self._send(
                    mavlink.MAVLink_param_request_read_message(system, component, name.encode(), -1)
                )
                try:
                    inbox.get(timeout=self.timeout_s)
                except queue.Empty:
                    continue
                return self.model.params[name]
        raise ParamError(f"{name}: no answer (unknown parameter?)")

    def set(self, name: str, value: float) -> ParamValue:
        """Set and check the echo; a refused value raises with the vehicle's reason."""
        current = self.model.params.get(name) or self.get(name)
        try:
            wire = encode_param(value, current.param_type, self.model.param_encoding)
        except ValueError as exc:
            raise ParamError(f"{name}: {exc}") from exc
        system, component = self._target()
        self.events.emit("param", name, value=value)

        def wanted(msg: Any) -> bool:
            return _is_value_of(msg, name) or msg.get_msgId() == _STATUSTEXT

        with self.link.collect(wanted) as inbox:
            for _ in range(self.retries):
                self._send(
                    mavlink.MAVLink_param_set_message(
                        system, component, name.encode(), wire, current.param_type
                    )
                )
                texts, echo = await_reply(inbox, self.timeout_s)
                if echo is None:
                    continue
                result = self.model.params[name]
                if _same_float32(echo.param_value, wire):
                    return result
                reason = texts[-1].text if texts else "the vehicle kept its value"
                raise ParamError(f"{name}={value:g} refused ({reason}); it is {result.text()}")
        raise ParamError(f"{name}: no PARAM_VALUE echo after {self.retries} tries")

    def load(self, path: Path) -> list[str]:
        """Set every parameter in a file that differs; returns the names changed."""
        changed = []
        for name, value in read_param_file(path).items():
            current = self.model.params.get(name) or self.get(name)
            if _same_float32(current.value, value):
                continue
            self.set(name, value)
            changed.append(name)
        return changed


def _is_value_of(msg: Any, name: str) -> bool:
    return bool(msg.get_msgId() == _PARAM_VALUE and msg.param_id == name)


def write_param_file(path: Path, params: Iterable[ParamValue], system_id: int = 1) -> int:
    """Write QGroundControl's tab-separated format; returns the number written."""
    rows = sorted(params, key=lambda p: p.name)
    lines = [_FILE_HEADER]
    lines += [f"{system_id}\t1\t{p.name}\t{p.text()}\t{p.param_type}" for p in rows]
    try:
        path.write_text("\n".join(lines) + "\n")
    except OSError as exc:
        raise ParamError(f"cannot write {path}: {exc.strerror}") from exc
    return len(rows)


def read_param_file(path: Path) -> dict[str, float]:
    """Read QGroundControl's format or `NAME VALUE` lines (MAVProxy's)."""
    try:
        text = path.read_text()
    except OSError as exc:
        raise ParamError(f"cannot read {path}: {exc.strerror}") from exc
    values: dict[str, float] = {}
    for number, line in enumerate(text.splitlines(), start=1):
        fields = line.split("#", 1)[0].replace(",", " ").split()
        if not fields:
            continue
        name, value = (fields[2], fields[3]) if len(fields) >= 4 else (fields[0], fields[-1])
        if len(fields) not in (2, 4, 5):
            raise ParamError(f"{path}:{number}: expected NAME VALUE or QGC's 5 columns")
        try:
            values[name] = float(value)
        except ValueError:
            raise ParamError(f"{path}:{number}: {value!r} is not a number") from None
    return values
