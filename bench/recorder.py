"""Benchmark the octogcs MCAP recorder: synthetic throughput, optionally a live sim at max speed.

    .venv/bin/python bench/recorder.py [--seconds 60] [--live S] [--json]

--live S flies a pitch45 profile on `octo physics` + `octo fc` at --speed max for up to S s,
recording with `octogcs profile`, and reports the stream rate, what was written and the link's
sequence-number drops.
"""

from __future__ import annotations

import argparse
import itertools
import json
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from octogcs.recorder import iter_log
from sitl.bench.recorder import bench_recorder


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def bench_live(timeout_s: float) -> dict[str, float]:
    """pitch45 at --speed max, recorded by `octogcs profile`."""
    from sitl.processes.launcher import SitlProcesses

    port = _free_udp_port()
    with tempfile.TemporaryDirectory() as scratch:
        log = Path(scratch) / "live.mcap"
        physics = ["--speed", "max", "--airborne", "--start", "0,0,-2"]
        fc = ["--allocator", "mm", "--udp-out", f"127.0.0.1:{port}"]
        with SitlProcesses(physics, fc, log_dir=Path(scratch)):
            start = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "octogcs", "profile", "--preset", "pitch45"]
                + ["--offboard", "0,0,-2", "--start-delay", "1", "--then", "hold"]
                + ["--record", str(log), "--connect", f"udpin:127.0.0.1:{port}"]
                + ["--timeout", str(timeout_s)],
                check=True,
            )
            elapsed = time.perf_counter() - start
        steps = [r.data["time_usec"] for r in iter_log(log, {"/mavlink/OCTO_CONTROL_STEP"})]
        gaps = sum(1 for a, b in itertools.pairwise(steps) if b - a != steps[1] - steps[0])
        link = list(iter_log(log, {"/gcs/link"}))[-1].data
        times = [r.log_time_ns for r in iter_log(log) if r.topic.startswith("/mavlink/")]
        span_s = (max(times) - min(times)) / 1e9
    return {
        "wall_s": round(elapsed, 2),
        "mavlink_messages": len(times),
        "recorded_span_s": round(span_s, 2),
        "mavlink_msgs_per_s": round(len(times) / span_s),
        "control_steps": len(steps),
        "control_step_gaps": gaps,
        "link_dropped": link["dropped"],
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=int, default=60, help="seconds of stream to write")
    parser.add_argument("--live", type=float, metavar="S", help="also fly the sim (timeout S)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    report: dict[str, object] = {"synthetic": bench_recorder(args.seconds)}
    if args.live:
        report["live"] = bench_live(args.live)
    if args.json:
        print(json.dumps(report))
    else:
        for section, values in report.items():
            print(section)
            for key, value in values.items():  # type: ignore[attr-defined]
                print(f"  {key:<24} {value}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
