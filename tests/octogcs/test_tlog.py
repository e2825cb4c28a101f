"""tlogs: `record --tlog` writes the frames received; `export` re-packs the MCAP into the same."""

from __future__ import annotations

import struct
import subprocess
import sys
from pathlib import Path

import pytest

from octogcs.dialect import mavlink

from .fake_vehicle import FakeVehicle

pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]


def _frames(path: Path) -> list[tuple[int, bytes]]:
    """(µs stamp, frame) pairs of a tlog, each frame checked by the dialect's parser."""
    data, frames, offset = path.read_bytes(), [], 0
    parser = mavlink.MAVLink(None)
    while offset < len(data):
        (stamp_us,) = struct.unpack_from(">Q", data, offset)
        length = data[offset + 9] + 12  # MAVLink 2: 10-byte header, payload, 2-byte CRC
        assert data[offset + 8] == mavlink.PROTOCOL_MARKER_V2
        frame = data[offset + 8 : offset + 8 + length]
        msg = parser.decode(bytearray(frame))  # raises on a bad CRC or an unknown id
        assert msg.get_msgbuf() == frame
        frames.append((stamp_us, frame))
        offset += 8 + length
    return frames


def _octogcs(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "octogcs", *args], capture_output=True, text=True, timeout=60
    )


def test_exported_tlog_has_the_very_frames_record_tlog_received(
    vehicle: FakeVehicle, gcs_port: int, tmp_path: Path
) -> None:
    log, live, exported = tmp_path / "f.mcap", tmp_path / "live.tlog", tmp_path / "export.tlog"
    done = _octogcs(
        "record", str(log), "--tlog", str(live), "--duration", "3",
        "--connect", f"udpin:127.0.0.1:{gcs_port}", "--timeout", "10",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "MAVLink frames to" in done.stderr
    done = _octogcs("export", str(log), "--tlog", str(exported))
    assert done.returncode == 0, done.stderr
    received, repacked = _frames(live), _frames(exported)
    assert len(received) > 100
    types = {mavlink.MAVLink(None).decode(bytearray(frame)).get_type() for _, frame in received}
    assert {"HEARTBEAT", "ATTITUDE_QUATERNION", "OCTO_CONTROL_STEP", "PARAM_VALUE"} <= types
    # The recorder listens a moment longer at both ends; in between, byte for byte the same.
    start = repacked.index(received[0])
    assert repacked[start : start + len(received)] == received
    assert len(repacked) - len(received) < 20
    stamps = [stamp for stamp, _ in repacked]
    assert stamps == sorted(stamps)
    assert f"exported {len(repacked)} MAVLink frames" in done.stderr


def test_export_of_an_unfinished_log_says_recover_it_first(tmp_path: Path) -> None:
    broken = tmp_path / "broken.mcap"
    broken.write_bytes(b"\x89MCAP0\r\n" + b"\x01" * 200)
    target = tmp_path / "x.tlog"
    done = _octogcs("export", str(broken), "--tlog", str(target))
    assert done.returncode == 1
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert "octogcs recover" in done.stderr
    assert not target.exists()


def test_export_of_a_missing_log_writes_no_tlog(tmp_path: Path) -> None:
    target = tmp_path / "x.tlog"
    done = _octogcs("export", str(tmp_path / "missing.mcap"), "--tlog", str(target))
    assert done.returncode == 1 and "cannot read" in done.stderr
    assert not target.exists()
