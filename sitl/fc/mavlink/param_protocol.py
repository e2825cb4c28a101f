"""The MAVLink parameter protocol on the vehicle's side: list, read by name or index, set.

A set is refused by the commander (a parameter that changes only disarmed) or the store (range,
type, the checks across packages); a refusal gets PARAM_ERROR and a STATUSTEXT, and every set
is echoed to every GCS link with the value it leaves (as PX4 does).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ...link import mavlink
from ..commander.commander import Commander
from ..params import ParamStore, encode_value
from .links import Origin

__all__ = ["PARAM_LIST_S", "ParamProtocol"]

M = mavlink
PARAM_LIST_S = 0.5  # one PARAM_REQUEST_LIST answered per this much wall time (its reply is ~60x)


class ParamProtocol:
    """Answers PARAM_REQUEST_LIST, PARAM_REQUEST_READ and PARAM_SET; `say` sends a STATUSTEXT,
    `drop` counts a message dropped for its content, `broadcast` sends on every GCS link."""

    def __init__(
        self,
        commander: Commander,
        params: ParamStore,
        say: Callable[[int, str], None],
        drop: Callable[[Any, float, str], None],
        broadcast: Callable[[Any], None],
    ) -> None:
        self.cmd = commander
        self.params = params
        self.say = say
        self.drop = drop
        self.broadcast = broadcast
        self._list_wall: float | None = None

    def handlers(self) -> dict[int, Callable[[Any, float, Origin], None]]:
        """The message ids this answers, with their handlers."""
        return {
            M.MAVLINK_MSG_ID_PARAM_REQUEST_LIST: self._param_list,
            M.MAVLINK_MSG_ID_PARAM_REQUEST_READ: self._param_read,
            M.MAVLINK_MSG_ID_PARAM_SET: self._param_set,
        }

    def param_value(self, index: int) -> Any:
        """PARAM_VALUE of one index."""
        spec = self.params.specs[index]
        return M.MAVLink_param_value_message(
            spec.name.encode(),
            encode_value(spec, self.params[spec.name]),
            spec.type,
            len(self.params.specs),
            index,
        )

    def _param_list(self, msg: Any, wall: float, origin: Origin) -> None:
        last = self._list_wall
        if last is not None and wall - last < PARAM_LIST_S:
            # A flood of requests must not become a flood sixty times its size; a peer
            # missing some values asks for them by index (PARAM_REQUEST_READ).
            self.drop(msg, wall, f"a parameter list went out less than {PARAM_LIST_S:g} s ago")
            return
        self._list_wall = wall
        for index in range(len(self.params.specs)):
            origin.send(self.param_value(index))

    def _param_error(self, msg: Any, origin: Origin, index: int, error: int) -> None:
        """PARAM_ERROR to the peer whose request failed (MAV_PARAM_ERROR `error`)."""
        origin.send(
            M.MAVLink_param_error_message(
                msg.get_srcSystem(),
                msg.get_srcComponent(),
                _name(msg.param_id).encode(),
                index,
                error,
            )
        )

    def _param_read(self, msg: Any, wall: float, origin: Origin) -> None:
        name = _name(msg.param_id)
        index = msg.param_index if msg.param_index >= 0 else self.params.index.get(name)
        if index is None or not 0 <= index < len(self.params.specs):
            self.say(M.MAV_SEVERITY_WARNING, f"Unknown parameter {name or msg.param_index}")
            self._param_error(msg, origin, msg.param_index, M.MAV_PARAM_ERROR_DOES_NOT_EXIST)
            return
        origin.send(self.param_value(index))

    def _param_set(self, msg: Any, wall: float, origin: Origin) -> None:
        """Set and echo; a refusal also gets PARAM_ERROR (so a peer need not time out) and a
        STATUSTEXT with the reason, and the echo carries the unchanged value (QGC shows it)."""
        name = _name(msg.param_id)
        index = self.params.index.get(name)
        if index is None:
            self.say(M.MAV_SEVERITY_WARNING, f"Unknown parameter {name}")
            self._param_error(msg, origin, -1, M.MAV_PARAM_ERROR_DOES_NOT_EXIST)
            return
        refusal = self.cmd.refuse_param(name)
        reason = refusal or self.params.set(name, msg.param_value, msg.param_type)
        if reason is not None:
            self.say(M.MAV_SEVERITY_WARNING, f"Param refused: {reason}")
            error = (
                M.MAV_PARAM_ERROR_PERMISSION_DENIED
                if refusal is not None
                else M.MAV_PARAM_ERROR_VALUE_OUT_OF_RANGE
            )
            self._param_error(msg, origin, index, error)
        else:
            self.cmd.param_changed(name)
        self.broadcast(self.param_value(index))  # the echo: the new value, or the unchanged one


def _name(raw: Any) -> str:
    text = raw.decode(errors="replace") if isinstance(raw, bytes) else str(raw)
    return text.split("\x00", 1)[0]
