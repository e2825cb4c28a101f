"""`sitl.bench.recorder`: the synthetic stream reaches the MCAP file whole."""

from __future__ import annotations

from sitl.bench.recorder import bench_recorder


def test_bench_recorder_writes_every_message() -> None:
    report = bench_recorder(seconds_of_stream=2)
    assert report["errors"] == 0
    assert report["records_written"] > report["mavlink_messages"] > 600
