"""MAVLink telemetry logs (.tlog): every frame after its receive time, 8 bytes big-endian in µs.

pymavlink's `mavlogdump.py`, MAVExplorer and QGroundControl's log replay read them.
`TlogWriter` writes the frames as they arrive; `export_tlog` packs an octogcs MCAP log's
`/mavlink/<NAME>` JSON (the fields and the header) back into the same frames.
"""

from __future__ import annotations

import itertools
import math
import struct
import threading
import time
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import IO, Any

from ..dialect import mavlink
from ..recorder import iter_log
from ..recorder.schemas import HEADER_KEY

__all__ = ["TlogExport", "TlogWriter", "export_tlog", "pack_frame"]

_STAMP = struct.Struct(">Q")
_FLUSH_PERIOD_S = 0.5
_MAVLINK_PREFIX = "/mavlink/"


class TlogWriter:
    """Writes frames to `path` until `close()`; as a Link listener, every frame received."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        try:
            self._file: IO[bytes] = self.path.open("wb")
        except OSError as exc:
            raise OSError(f"cannot write {self.path}: {exc.strerror}") from exc
        self._lock = threading.Lock()
        self._next_flush_s = time.monotonic() + _FLUSH_PERIOD_S
        self.frames = 0

    def __enter__(self) -> TlogWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def on_message(self, msg: Any, time_ns: int) -> None:
        """Write one received message's frame as it came (a signature included)."""
        self.write(time_ns, bytes(msg.get_msgbuf()))

    def write(self, time_ns: int, frame: bytes) -> None:
        """Write one frame stamped with `time_ns` (ns since the Unix epoch); flushed every 0.5 s."""
        with self._lock:
            if self._file.closed:
                return
            self._file.write(_STAMP.pack(time_ns // 1000) + frame)
            self.frames += 1
            if time.monotonic() >= self._next_flush_s:  # a killed GCS loses at most this
                self._file.flush()
                self._next_flush_s = time.monotonic() + _FLUSH_PERIOD_S

    def close(self) -> None:
        """Flush and close the file."""
        with self._lock:
            self._file.close()


@cache
def _classes() -> dict[str, Any]:
    return {cls.msgname: cls for cls in mavlink.mavlink_map.values()}


def _field(value: Any, field_type: str) -> Any:
    if field_type == "char":
        return str(value).encode("ascii", errors="replace")
    if field_type in ("float", "double"):  # the log writes NaN and ±inf as null
        if isinstance(value, list):
            return [math.nan if item is None else item for item in value]
        return math.nan if value is None else value
    return value


def pack_frame(name: str, fields: dict[str, Any]) -> bytes | None:
    """The MAVLink 2 frame of one logged message (unsigned), or None for a name not in the dialect.

    Sender ids and sequence come from the logged header, so the frame is the one received
    (less any signature).
    """
    cls = _classes().get(name)
    if cls is None:
        return None
    header = fields[HEADER_KEY]
    msg = cls(
        *(
            _field(fields[field], field_type.split("_mavlink_version")[0])
            for field, field_type in zip(cls.fieldnames, cls.fieldtypes, strict=True)
        )
    )
    packer = mavlink.MAVLink(None, header["system_id"], header["component_id"])
    packer.seq = header["sequence"]
    return bytes(msg.pack(packer))


@dataclass(frozen=True)
class TlogExport:
    """What `export_tlog` wrote: frames, and logged messages the dialect does not know."""

    frames: int
    skipped: int


def export_tlog(log: Path, target: Path) -> TlogExport:
    """Write every `/mavlink/<NAME>` message of `log` to `target` as a tlog, in log order.

    A damaged or unfinished log raises LogFileError (`octogcs recover` it first); `target` is
    created only once the log has been opened, and removed again if the log fails midway.
    """
    records = iter_log(log, strict=True)
    first = next(records, None)  # opens and checks the log before anything is written
    frames = skipped = 0
    try:
        with TlogWriter(target) as writer:
            for record in itertools.chain([] if first is None else [first], records):
                if not record.topic.startswith(_MAVLINK_PREFIX):
                    continue
                frame = pack_frame(record.topic.removeprefix(_MAVLINK_PREFIX), record.data)
                if frame is None:
                    skipped += 1
                    continue
                writer.write(record.log_time_ns, frame)
                frames += 1
    except BaseException:
        Path(target).unlink(missing_ok=True)  # no half tlog that looks like a whole one
        raise
    return TlogExport(frames, skipped)
