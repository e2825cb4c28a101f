"""The MCAP recorder: full summary, valid messages, Foxglove channels, kill -9 and recover."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import jsonschema
import pytest
from mcap.reader import make_reader

from octogcs.dialect import mavlink
from octogcs.recorder import iter_log, message_json, message_schema, read_metadata, recover
from octogcs.services import ProfileSpec
from octogcs.session import GcsSession

from .fake_vehicle import FakeVehicle
from .foxglove_schemas import BY_NAME


def _record_flight(session: GcsSession, path: Path) -> None:
    session.start_recording(path, ["octogcs", "test"])
    session.params.fetch_all(timeout_s=5.0)
    session.record_parameters()
    session.profile_commander(say=lambda _t: None).run(
        ProfileSpec("pitch", 45.0, 0.3, 0.3, 0.3), timeout_s=20.0
    )
    session.stop_recording()


@pytest.fixture
def flight(session: GcsSession, tmp_path: Path) -> Path:
    path = tmp_path / "flight.mcap"
    _record_flight(session, path)
    return path


def test_summary_is_complete(flight: Path) -> None:
    with flight.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        counted = sum(1 for _ in reader.iter_messages())
        topics = {channel.topic for channel in summary.channels.values()}
        assert summary.statistics.message_count == counted > 200
        assert summary.chunk_indexes and all(
            index.compression == "zstd" for index in summary.chunk_indexes
        )
    for topic in (
        "/mavlink/HEARTBEAT",
        "/mavlink/OCTO_CONTROL_STEP",
        "/mavlink/COMMAND_ACK",
        "/vehicle/pose",
        "/tf",
        "/vehicle/fix",
        "/log",
        "/gcs/event",
        "/robot_description",
        "/vehicle/attitude",
        "/vehicle/units",
    ):
        assert topic in topics


def test_every_message_validates_against_its_channel_schema(flight: Path) -> None:
    validators: dict[int, jsonschema.protocols.Validator] = {}
    with flight.open("rb") as stream:
        for schema, channel, message in make_reader(stream).iter_messages():
            assert schema is not None and schema.encoding == "jsonschema"
            assert channel.message_encoding == "json"
            if schema.id not in validators:
                definition = json.loads(schema.data)
                jsonschema.Draft202012Validator.check_schema(definition)
                validators[schema.id] = jsonschema.Draft202012Validator(definition)
            validators[schema.id].validate(json.loads(message.data))


def test_foxglove_channels_validate_against_foxglove_schemas(flight: Path) -> None:
    seen: dict[str, int] = {}
    children: set[str] = set()
    with flight.open("rb") as stream:
        for schema, _channel, message in make_reader(stream).iter_messages():
            assert schema is not None
            reference = BY_NAME.get(schema.name)
            if reference is None:
                continue
            data = json.loads(message.data)
            jsonschema.validate(data, reference)
            seen[schema.name] = seen.get(schema.name, 0) + 1
            if schema.name == "foxglove.FrameTransform":
                children.add(data["child_frame_id"])
    assert set(seen) == set(BY_NAME)
    assert {"body", "unit_1", "unit_2", "unit_3", "unit_4"} <= children


def test_mavlink_json_keeps_field_names_units_and_times(flight: Path) -> None:
    steps = list(iter_log(flight, {"/mavlink/OCTO_CONTROL_STEP"}))
    assert steps
    first = steps[0]
    assert set(first.data) >= {"time_usec", "motor_thrust", "tilt_sp", "alloc_time"}
    assert first.publish_time_ns == first.data["time_usec"] * 1000
    assert abs(first.log_time_ns / 1e9 - time.time()) < 600
    schema = json.loads(message_schema(mavlink.MAVLink_octo_control_step_message))
    assert "units: N" in schema["properties"]["motor_thrust"]["description"]
    assert schema["properties"]["motor_thrust"]["maxItems"] == 8


def test_nan_fields_become_null() -> None:
    msg = mavlink.MAVLink_command_long_message(1, 1, 22, 0, 0, 0, 0, math.nan, 0, 0, math.inf)
    msg.pack(mavlink.MAVLink(None, 255, 190))
    data = json.loads(message_json(msg))
    assert data["param4"] is None and data["param7"] is None
    jsonschema.validate(data, json.loads(message_schema(type(msg))))


def test_metadata_and_profile_events(flight: Path) -> None:
    meta = read_metadata(flight)
    assert meta["octogcs"]["command_line"] == "octogcs test"
    assert meta["octogcs"]["version"]
    assert meta["parameters"]["MOT_CAP_KGF"] == "1.7"
    events = [r.data for r in iter_log(flight, {"/gcs/event"})]
    profile = [(e["name"], e["fields"]) for e in events if e["kind"] == "profile"]
    names = [name for name, _ in profile]
    assert names[0] == "start" and names[-1] == "end"
    assert profile[0][1]["amplitude_deg"] == 45.0
    assert profile[-1][1]["result"] == "ACCEPTED"


@pytest.mark.processes
def test_sigkill_loses_at_most_the_last_second(
    vehicle: FakeVehicle, gcs_port: int, tmp_path: Path
) -> None:
    broken, fixed = tmp_path / "killed.mcap", tmp_path / "fixed.mcap"
    proc = subprocess.Popen(
        [sys.executable, "-m", "octogcs", "record", str(broken)]
        + ["--connect", f"udpin:127.0.0.1:{gcs_port}", "--timeout", "10"],
        stdin=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline().decode()
        assert "recording to" in line, line
        time.sleep(2.5)
        killed_ns = time.time_ns()
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=5)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    with broken.open("rb") as stream, pytest.raises(Exception):  # noqa: B017
        make_reader(stream).get_summary()
    unfinished = list(iter_log(broken))
    assert unfinished, "the reader found nothing in the unfinished file"
    report = recover(broken, fixed)
    assert report.messages == len(unfinished)
    assert report.last_log_time_ns is not None
    assert killed_ns - report.last_log_time_ns <= 1_000_000_000
    with fixed.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        assert summary.statistics.message_count == report.messages
        assert "parameters" in {m.name for m in reader.iter_metadata()}
