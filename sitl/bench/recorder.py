"""`octo bench recorder`: octogcs's MCAP recorder, fed a synthetic stream flat out and,
with `bench_live`, recording a live sim flown at `--speed max`."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from firmware_model import ROTOR_COUNT, UNIT_COUNT
from octogcs.dialect import mavlink
from octogcs.host import child_env
from octogcs.recorder import iter_log
from octogcs.recorder.writer import Recorder

from ..errors import SitlError
from ..processes.launcher import SitlProcesses, free_udp_port

__all__ = ["bench_live", "bench_recorder", "sample_stream"]


def sample_stream() -> list[Any]:
    """One second of the FC's stream at its defaults: 250 control steps and the 10–20 Hz rest."""
    mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    out: list[Any] = []
    for step in range(250):
        t = step / 250.0
        q = [math.cos(t / 2), 0.0, math.sin(t / 2), 0.0]
        out.append(
            mavlink.MAVLink_octo_control_step_message(
                int(t * 1e6),
                q,
                [0.0, 0.0, -2.0],
                q,
                [0.0, 0.0, -2.0],
                [0.1] * 6,
                [0.2, 0.3],
                [9.0] * UNIT_COUNT,
                [0.5] * UNIT_COUNT,
                [0.49] * UNIT_COUNT,
                [8.1] * ROTOR_COUNT,
                40.0,
                0,
                0,
                0,
                1,
            )
        )
        if step % 12 == 0:
            ms = int(t * 1000)
            out.append(mavlink.MAVLink_attitude_message(ms, 0.01, t, 0.0, 0, 0, 0))
            out.append(
                mavlink.MAVLink_attitude_quaternion_message(
                    ms, q[0], q[1], q[2], q[3], 0, 0, 0, [0.0] * 4
                )
            )
        if step % 25 == 0:
            ms = int(t * 1000)
            out.append(mavlink.MAVLink_local_position_ned_message(ms, 0, 0, -2, 0, 0, 0))
            out.append(
                mavlink.MAVLink_global_position_int_message(
                    ms, 473977420, 85455940, 488000, 2000, 0, 0, 0, 0
                )
            )
            out.append(
                mavlink.MAVLink_actuator_output_status_message(int(t * 1e6), 255, [0.5] * 32)
            )
    for msg in out:
        msg.pack(mav)
    return out


def bench_recorder(seconds_of_stream: int = 60, path: Path | None = None) -> dict[str, float]:
    """Write `seconds_of_stream` seconds of the sample stream as fast as possible."""
    stream = sample_stream()
    with tempfile.TemporaryDirectory() as scratch:
        target = path or Path(scratch) / "bench.mcap"
        recorder = Recorder(target, {"bench": "recorder"})
        start = time.perf_counter()
        time_ns = time.time_ns()
        for _second in range(seconds_of_stream):
            for msg in stream:
                time_ns += 250_000
                recorder.on_message(msg, time_ns)
        stats = recorder.stop()
        elapsed = time.perf_counter() - start
        size = target.stat().st_size
    mavlink_in = len(stream) * seconds_of_stream
    return {
        "mavlink_messages": mavlink_in,
        "records_written": stats.messages,
        "seconds": round(elapsed, 3),
        "mavlink_msgs_per_s": round(mavlink_in / elapsed),
        "records_per_s": round(stats.messages / elapsed),
        "stream_msgs_per_s_at_1x": len(stream),
        "realtime_factor": round(mavlink_in / elapsed / len(stream), 1),
        "bytes_per_message": round(size / stats.messages, 1),
        "errors": stats.errors,
    }


def bench_live(timeout_s: float) -> dict[str, float]:
    """pitch45 on `octo physics` + `octo fc` at --speed max, flown and recorded by `octogcs
    profile` for up to `timeout_s`: the stream rate, what was written, the link's drops."""
    port = free_udp_port()
    with tempfile.TemporaryDirectory() as scratch:
        log = Path(scratch) / "live.mcap"
        physics = ["--speed", "max", "--airborne", "--start", "0,0,-2"]
        fc = ["--allocator", "mm", "--udp-out", f"127.0.0.1:{port}"]
        with SitlProcesses(physics, fc, log_dir=Path(scratch)):
            start = time.perf_counter()
            profile = subprocess.run(
                [sys.executable, "-m", "octogcs", "profile", "--preset", "pitch45"]
                + ["--offboard", "0,0,-2", "--start-delay", "1", "--then", "hold"]
                + ["--record", str(log), "--connect", f"udpin:127.0.0.1:{port}"]
                + ["--timeout", f"{timeout_s:g}"],
                stdout=subprocess.DEVNULL,  # its report would break --json; its stderr is shown
                env=child_env(),
                check=False,
            )
            elapsed = time.perf_counter() - start
        if profile.returncode != 0:
            raise SitlError(f"octogcs profile exited with code {profile.returncode}")
        return _live_report(log, elapsed)


def _live_report(log: Path, wall_s: float) -> dict[str, float]:
    steps = [r.data["time_usec"] for r in iter_log(log, {"/mavlink/OCTO_CONTROL_STEP"})]
    links = [r.data for r in iter_log(log, {"/gcs/link"})]
    times = [r.log_time_ns for r in iter_log(log) if r.topic.startswith("/mavlink/")]
    if len(steps) < 2 or not links:
        raise SitlError(f"the live run recorded {len(steps)} control steps: nothing to measure")
    period_us = steps[1] - steps[0]
    span_s = (max(times) - min(times)) / 1e9
    return {
        "wall_s": round(wall_s, 2),
        "mavlink_messages": len(times),
        "recorded_span_s": round(span_s, 2),
        "mavlink_msgs_per_s": round(len(times) / span_s),
        "control_steps": len(steps),
        "control_step_gaps": sum(1 for a, b in itertools.pairwise(steps) if b - a != period_us),
        "link_dropped": links[-1]["dropped"],
    }
