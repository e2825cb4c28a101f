"""The read-only MAVLink FTP server and the component metadata it serves: opens, reads, burst
reads to the end, CRC32 and listing work; writes, unknown paths and stale sessions are refused."""

from __future__ import annotations

import json
import struct
import zlib

import pytest

from sitl.fc.mavlink.ftp import FtpServer
from sitl.fc.mavlink.metadata import GENERAL_PATH, PARAMETER_PATH, ComponentMetadata
from sitl.fc.param_table import param_table
from sitl.link import mavlink

M = mavlink
_HEADER = struct.Struct("<HBBBBBBI")
_ACK, _NAK = 128, 129


def _request(opcode: int, data: bytes = b"", offset: int = 0, size: int | None = None, seq=7):
    return _HEADER.pack(seq, 0, opcode, len(data) if size is None else size, 0, 0, 0, offset) + data


def _parse(reply: bytes):
    seq, _session, opcode, size, req, burst, _pad, offset = _HEADER.unpack_from(reply)
    return seq, opcode, req, burst, offset, reply[_HEADER.size : _HEADER.size + size]


@pytest.fixture
def metadata(vehicle):
    return ComponentMetadata(param_table(vehicle))


@pytest.fixture
def server(metadata):
    return FtpServer(metadata.files)


def _get(server: FtpServer, path: str) -> bytes:
    """Open, burst-read to the end, terminate: the file's bytes."""
    (opened,) = server.handle(_request(4, path.encode()))
    _, opcode, _, _, _, data = _parse(opened)
    assert opcode == _ACK
    (size,) = struct.unpack("<I", data)
    replies = [_parse(r) for r in server.handle(_request(15, size=239))]
    assert [r[3] for r in replies] == [0] * (len(replies) - 1) + [1]  # burst_complete on the last
    assert [r[0] for r in replies] == list(range(8, 8 + len(replies)))  # one seq each
    content = b"".join(r[5] for r in replies)
    assert len(content) == size
    server.handle(_request(1))
    return content


def test_the_general_file_names_the_parameter_file_with_its_crc(server, metadata):
    general = json.loads(_get(server, GENERAL_PATH))
    (entry,) = general["metadataTypes"]
    assert entry["type"] == M.COMP_METADATA_TYPE_PARAMETER
    assert entry["uri"] == f"mftp://{PARAMETER_PATH}"
    assert entry["fileCrc"] == zlib.crc32(_get(server, PARAMETER_PATH))
    announced = metadata.message(1234)
    assert announced.uri == f"mftp://{GENERAL_PATH}"
    assert announced.file_crc == zlib.crc32(_get(server, GENERAL_PATH))


def test_every_parameter_is_described_with_its_type_unit_default_and_range(server, vehicle):
    described = {p["name"]: p for p in json.loads(_get(server, PARAMETER_PATH))["parameters"]}
    table = param_table(vehicle)
    assert list(described) == [spec.name for spec in table]
    ca = described["CA_METHOD"]
    assert ca["type"] == "Int32" and ca["min"] == 0 and ca["max"] == 5
    assert "MMX" in ca["shortDesc"]  # this FC's allocators, not PX4's CA_METHOD
    spec = next(s for s in table if s.name == "MPC_TKO_SPEED")
    tko = described["MPC_TKO_SPEED"]
    assert (tko["type"], tko["units"], tko["default"]) == ("Float", spec.unit, spec.default)


def test_read_crc_and_list(server, metadata):
    server.handle(_request(4, PARAMETER_PATH.encode()))
    _, opcode, _, _, offset, data = _parse(server.handle(_request(5, offset=100, size=50))[0])
    assert (opcode, offset, data) == (_ACK, 100, metadata.files[PARAMETER_PATH][100:150])
    end = len(metadata.files[PARAMETER_PATH])
    _, opcode, _, _, _, error = _parse(server.handle(_request(5, offset=end, size=50))[0])
    assert (opcode, error) == (_NAK, bytes([6]))  # end of file
    _, _, _, _, _, crc = _parse(server.handle(_request(14, GENERAL_PATH.encode()))[0])
    assert struct.unpack("<I", crc)[0] == zlib.crc32(metadata.files[GENERAL_PATH])
    _, opcode, _, _, _, listing = _parse(server.handle(_request(3, b"octo"))[0])
    names = [entry.split(b"\t")[0] for entry in listing.rstrip(b"\0").split(b"\0")]
    assert opcode == _ACK and names == [b"Fgeneral.json", b"Fparameters.json"]


@pytest.mark.parametrize(
    ("request_bytes", "error"),
    [
        (_request(4, b"@PARAM/param.pck"), 10),  # MAVProxy's: not found, it falls back at once
        (_request(6, b"octo/new.txt"), 9),  # a write: the files are protected
        (_request(99), 7),  # no such opcode
        (_request(5, size=10), 4),  # a read with no session open
    ],
)
def test_what_it_cannot_do_is_naked_with_why(server, request_bytes, error):
    seq, opcode, _, _, _, data = _parse(server.handle(request_bytes)[0])
    assert (seq, opcode, data) == (8, _NAK, bytes([error]))


def test_a_burst_of_tiny_chunks_cannot_flood_the_link(server, metadata):
    server.handle(_request(4, PARAMETER_PATH.encode()))
    replies = server.handle(_request(15, size=1))
    assert len(replies) == -(-len(metadata.files[PARAMETER_PATH]) // 80)


def test_a_short_payload_is_ignored(server):
    assert server.handle(b"\x01\x02") == []
