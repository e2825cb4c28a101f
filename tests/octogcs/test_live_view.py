"""`octogcs --foxglove`: a Foxglove WebSocket client sees the recorder's topics, live and valid."""

from __future__ import annotations

import json
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import jsonschema
import pytest
from websockets.sync.client import ClientConnection, connect

from octogcs.cli import main
from octogcs.tui import OctoGcsApp

from .fake_vehicle import FakeVehicle
from .foxglove_schemas import BY_NAME

pytestmark = pytest.mark.timeout(90)

# The Foxglove WebSocket protocol (foxglove.websocket.v1's ops and frames); servers built on
# foxglove-sdk accept only its newer name, so a client offers both, as the Foxglove app does.
_SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
_MESSAGE_DATA = 0x01  # server binary opcode: subscription id u32, log time u64, payload


def _start_recording_with_live_view(gcs_port: int, log: Path) -> tuple[subprocess.Popen[str], str]:
    """`octogcs record --foxglove 127.0.0.1:0` on the fake vehicle; its WebSocket URL."""
    process = subprocess.Popen(
        [sys.executable, "-m", "octogcs", "record", str(log), "--foxglove", "127.0.0.1:0"]
        + ["--connect", f"udpin:127.0.0.1:{gcs_port}", "--timeout", "10", "--duration", "60"],
        stderr=subprocess.PIPE,
        text=True,
    )
    assert process.stderr is not None
    line = process.stderr.readline()
    assert "Foxglove live view on ws://127.0.0.1:" in line, line
    return process, line.split()[-1]


def _advertised(ws: ClientConnection, topics: set[str], deadline_s: float) -> dict[str, Any]:
    """Channels by topic, from `advertise` ops, until every one of `topics` is in."""
    channels: dict[str, Any] = {}
    while not topics <= channels.keys():
        message = ws.recv(timeout=max(0.1, deadline_s - time.monotonic()))
        if isinstance(message, str):
            op = json.loads(message)
            if op["op"] == "advertise":
                channels.update({channel["topic"]: channel for channel in op["channels"]})
        assert time.monotonic() < deadline_s, f"advertised only {sorted(channels)}"
    return channels


_TF_FRAMES = {"local_ned", "body", "unit_1", "unit_2", "unit_3", "unit_4"}


def _enough(received: dict[str, list[dict[str, Any]]]) -> bool:
    """Every topic heard, and `/tf` has carried the body and its four units."""
    frames = {transform["child_frame_id"] for transform in received["/tf"]}
    return all(received.values()) and frames >= _TF_FRAMES


@pytest.mark.processes
def test_a_foxglove_client_gets_valid_live_pose_tf_and_urdf(
    vehicle: FakeVehicle, gcs_port: int, tmp_path: Path
) -> None:
    process, url = _start_recording_with_live_view(gcs_port, tmp_path / "live.mcap")
    try:
        with connect(url, subprotocols=_SUBPROTOCOLS, open_timeout=10) as ws:  # type: ignore[arg-type]
            assert ws.subprotocol in _SUBPROTOCOLS
            server_info = json.loads(ws.recv(timeout=10))
            assert server_info["op"] == "serverInfo" and server_info["name"] == "octogcs"
            wanted = {"/vehicle/pose", "/tf", "/robot_description", "/mavlink/HEARTBEAT"}
            channels = _advertised(ws, wanted, time.monotonic() + 20)
            by_subscription = dict(enumerate((channels[topic] for topic in sorted(wanted)), 1))
            ws.send(
                json.dumps(
                    {
                        "op": "subscribe",
                        "subscriptions": [
                            {"id": sub_id, "channelId": channel["id"]}
                            for sub_id, channel in by_subscription.items()
                        ],
                    }
                )
            )
            received: dict[str, list[dict[str, Any]]] = {topic: [] for topic in wanted}
            deadline = time.monotonic() + 20
            while not _enough(received):
                message = ws.recv(timeout=max(0.1, deadline - time.monotonic()))
                assert time.monotonic() < deadline, {k: len(v) for k, v in received.items()}
                if isinstance(message, str) or message[0] != _MESSAGE_DATA:
                    continue
                sub_id, log_time_ns = struct.unpack_from("<IQ", message, 1)
                channel = by_subscription[sub_id]
                assert abs(log_time_ns - time.time_ns()) < 10 * 10**9  # the receive time
                received[channel["topic"]].append(json.loads(message[13:]))
    finally:
        process.send_signal(signal.SIGTERM)
        try:
            _, stderr = process.communicate(timeout=15)
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
    assert process.returncode == 0, stderr
    for topic, messages in received.items():
        channel = next(c for c in by_subscription.values() if c["topic"] == topic)
        assert channel["encoding"] == "json" and channel["schemaEncoding"] == "jsonschema"
        validator = jsonschema.Draft202012Validator(json.loads(channel["schema"]))
        for data in messages:
            validator.validate(data)  # the schema the server advertised
            if channel["schemaName"] in BY_NAME:  # and Foxglove's own, written out apart
                jsonschema.validate(data, BY_NAME[channel["schemaName"]])
    assert channels["/vehicle/pose"]["schemaName"] == "foxglove.PoseInFrame"
    assert channels["/tf"]["schemaName"] == "foxglove.FrameTransform"
    assert "unit_1_hinge" in received["/robot_description"][0]["data"]


def test_the_live_view_without_foxglove_sdk_is_one_line_and_exit_2(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], gcs_port: int
) -> None:
    monkeypatch.setitem(sys.modules, "foxglove", None)  # import foxglove now raises ImportError
    url = f"udpin:127.0.0.1:{gcs_port}"
    assert main(["record", "x.mcap", "--foxglove", "--connect", url, "--timeout", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        "octogcs: error: the Foxglove live view needs foxglove-sdk: pip install 'octogcs[foxglove]'"
    )


def test_a_busy_port_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        assert main(["record", "x.mcap", "--foxglove", str(port), "--timeout", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert err.startswith(f"octogcs: error: cannot serve Foxglove on 127.0.0.1:{port}: ")


def test_the_tui_serves_its_session_live(
    vehicle: FakeVehicle,
    gcs_port: int,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """`octogcs --foxglove`: the TUI's own session feeds the live view while the app runs."""
    advertised: dict[str, Any] = {}

    def run_app(app: OctoGcsApp) -> int:
        url = capsys.readouterr().err.split()[-1]
        with connect(url, subprotocols=_SUBPROTOCOLS, open_timeout=10) as ws:  # type: ignore[arg-type]
            wanted = {"/vehicle/pose", "/mavlink/HEARTBEAT"}
            advertised.update(_advertised(ws, wanted, time.monotonic() + 20))
        app.session.stop()
        return 0

    monkeypatch.setattr(OctoGcsApp, "run", run_app)
    assert main(["--foxglove", "127.0.0.1:0", "--connect", f"udpin:127.0.0.1:{gcs_port}"]) == 0
    assert advertised["/vehicle/pose"]["schemaName"] == "foxglove.PoseInFrame"
