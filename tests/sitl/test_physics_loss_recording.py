"""Physics killed mid-flight: the ground station's MCAP recording stays valid and complete."""

from __future__ import annotations

import json
import subprocess
import sys

import jsonschema
import pytest
from mcap.reader import make_reader

from octogcs.recorder import iter_log
from sitl.link import MavClient, mavlink
from sitl.processes.launcher import SitlProcesses, free_udp_port

M = mavlink
pytestmark = [pytest.mark.processes, pytest.mark.timeout(90)]
_RECORD_S = 8.0


def _text(fragment):
    return lambda m: m.get_type() == "STATUSTEXT" and fragment in m.text


def test_recording_survives_the_physics_killed_in_flight(tmp_path):
    log = tmp_path / "flight.mcap"
    client, gcs_port = MavClient(), free_udp_port()
    fc_args = ["--allocator", "fd", "--udp-out", f"127.0.0.1:{client.port}"]
    processes = SitlProcesses(
        ["--speed", "2"], [*fc_args, "--udp-out", f"127.0.0.1:{gcs_port}"], log_dir=tmp_path
    )
    recorder = None
    try:
        with processes:
            client.wait(lambda m: m.get_type() == "HOME_POSITION", 15, "home")
            recorder = subprocess.Popen(
                [sys.executable, "-m", "octogcs", "record", str(log), "--duration",
                 str(_RECORD_S), "--connect", f"udpin:127.0.0.1:{gcs_port}", "--timeout", "20"],
                stdin=subprocess.DEVNULL, stderr=subprocess.PIPE,
            )  # fmt: skip
            assert recorder.stderr is not None
            assert "recording to" in recorder.stderr.readline().decode()
            assert client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == 0
            assert client.command(M.MAV_CMD_NAV_TAKEOFF, *[0] * 6, 2.0).result == 0
            client.wait(_text("Takeoff complete"), 20, "takeoff")
            processes.kill("physics")
            client.wait(_text("simulator lost (connection closed)"), 3, "the loss")
            _, stderr = recorder.communicate(timeout=_RECORD_S + 15)
            assert recorder.returncode == 0, stderr.decode()[-800:]
    finally:
        if recorder is not None and recorder.poll() is None:
            recorder.kill()
        client.close()
    with log.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        validators = {}
        counted = 0
        for schema, _channel, message in reader.iter_messages():
            assert schema is not None
            if schema.id not in validators:
                validators[schema.id] = jsonschema.Draft202012Validator(json.loads(schema.data))
            validators[schema.id].validate(json.loads(message.data))
            counted += 1
        assert summary.statistics.message_count == counted
    texts = list(iter_log(log, {"/mavlink/STATUSTEXT"}))
    lost = [r for r in texts if "simulator lost" in r.data["text"]]
    assert lost, [r.data["text"] for r in texts]
    beats = iter_log(log, {"/mavlink/HEARTBEAT"})
    later = [r for r in beats if r.log_time_ns > lost[0].log_time_ns]
    assert later, "the recording stopped with the physics"
    assert any(r.data["system_status"] == M.MAV_STATE_CRITICAL for r in later)
