"""A read-only MAVLink FTP server over in-memory files (https://mavlink.io/en/services/ftp.html).

It serves the component metadata files: open, read, burst read, CRC32, list and terminate.
Everything else is refused with a NAK that says why (writes: FileProtected; an unknown opcode:
UnknownCommand), and a path it does not have gets FileNotFound, so MAVProxy, asking for PX4's
@PARAM/param.pck, falls back to PARAM_REQUEST_LIST at once. One session at a time, as PX4.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Mapping

__all__ = ["FtpServer"]

_HEADER = struct.Struct("<HBBBBBBI")  # seq, session, opcode, size, req_opcode, burst, pad, offset
_MAX_DATA = 239  # FILE_TRANSFER_PROTOCOL.payload is 251 bytes, the header 12
_MIN_BURST_CHUNK = 80  # pymavlink's and MAVProxy's default burst read size
_TERMINATE, _RESET, _LIST, _OPEN_RO, _READ = 1, 2, 3, 4, 5
_CRC32, _BURST_READ = 14, 15
_WRITES = frozenset({6, 7, 8, 9, 10, 11, 12, 13})  # create, write, remove, mkdir, …, rename
_ACK, _NAK = 128, 129
_INVALID_SESSION, _EOF, _UNKNOWN, _PROTECTED, _NOT_FOUND = 4, 6, 7, 9, 10
_SESSION = 0


class FtpServer:
    """Answers one request payload with the reply payloads (several for a burst read)."""

    def __init__(self, files: Mapping[str, bytes]) -> None:
        self.files = dict(files)
        self._open: bytes | None = None  # the open session's file

    def handle(self, request: bytes) -> list[bytes]:
        """The replies to one FILE_TRANSFER_PROTOCOL payload."""
        if len(request) < _HEADER.size:
            return []
        seq, session, opcode, size, _, _, _, offset = _HEADER.unpack_from(request)
        data = request[_HEADER.size : _HEADER.size + size]
        reply_seq = (seq + 1) & 0xFFFF
        if opcode in (_TERMINATE, _RESET):
            self._open = None
            return [_reply(reply_seq, session, _ACK, opcode, offset)]
        if opcode in (_OPEN_RO, _CRC32, _LIST):
            path = data.split(b"\0", 1)[0].decode("ascii", "replace").lstrip("/")
            return [self._by_path(reply_seq, opcode, path, offset)]
        if opcode in (_READ, _BURST_READ):
            return self._read(reply_seq, session, opcode, offset, size)
        error = _PROTECTED if opcode in _WRITES else _UNKNOWN
        return [_nak(reply_seq, session, opcode, error)]

    def _by_path(self, seq: int, opcode: int, path: str, offset: int) -> bytes:
        if opcode == _LIST:
            return self._list(seq, path, offset)
        content = self.files.get(path)
        if content is None:
            return _nak(seq, _SESSION, opcode, _NOT_FOUND)
        if opcode == _CRC32:
            return _reply(seq, _SESSION, _ACK, opcode, 0, struct.pack("<I", zlib.crc32(content)))
        self._open = content
        return _reply(seq, _SESSION, _ACK, opcode, 0, struct.pack("<I", len(content)))

    def _list(self, seq: int, path: str, offset: int) -> bytes:
        """The entries of a directory from the `offset`-th: `F<name>\\t<size>` or `D<name>`."""
        prefix = f"{path.rstrip('/')}/" if path else ""
        names = sorted(
            {name[len(prefix) :].split("/", 1)[0] for name in self.files if name.startswith(prefix)}
        )
        if not names and path:
            return _nak(seq, _SESSION, _LIST, _NOT_FOUND)
        entries = b""
        for name in names[offset:]:
            content = self.files.get(prefix + name)
            entry = (f"F{name}\t{len(content)}" if content is not None else f"D{name}").encode()
            if len(entries) + len(entry) + 1 > _MAX_DATA:
                break
            entries += entry + b"\0"
        if not entries:
            return _nak(seq, _SESSION, _LIST, _EOF)
        return _reply(seq, _SESSION, _ACK, _LIST, offset, entries)

    def _read(self, seq: int, session: int, opcode: int, offset: int, size: int) -> list[bytes]:
        """ReadFile: one chunk of `size` at `offset`; BurstReadFile: chunks of `size` (at least
        80 bytes) from `offset` to the end."""
        content = self._open
        if content is None or session != _SESSION:
            return [_nak(seq, session, opcode, _INVALID_SESSION)]
        if offset >= len(content):
            return [_nak(seq, session, opcode, _EOF)]
        if opcode == _READ:
            chunk = content[offset : offset + min(max(size, 1), _MAX_DATA)]
            return [_reply(seq, session, _ACK, opcode, offset, chunk)]
        # The size asked for per packet, but not so small that one request floods the link.
        step = min(max(size, _MIN_BURST_CHUNK), _MAX_DATA)
        replies = []
        for start in range(offset, len(content), step):
            chunk = content[start : start + step]
            last = start + step >= len(content)
            replies.append(_reply(seq, session, _ACK, opcode, start, chunk, burst_complete=last))
            seq = (seq + 1) & 0xFFFF
        return replies


def _reply(
    seq: int,
    session: int,
    opcode: int,
    req_opcode: int,
    offset: int,
    data: bytes = b"",
    burst_complete: bool = False,
) -> bytes:
    header = _HEADER.pack(seq, session, opcode, len(data), req_opcode, burst_complete, 0, offset)
    return header + data


def _nak(seq: int, session: int, req_opcode: int, error: int) -> bytes:
    return _reply(seq, session, _NAK, req_opcode, 0, bytes([error]))
