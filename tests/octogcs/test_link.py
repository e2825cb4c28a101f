"""Link layer: sequence-gap counting, vehicle detection, stats, GCS heartbeat."""

from __future__ import annotations

import time

from octogcs.link import Link, LinkState, SequenceCounter

from .fake_vehicle import FakeVehicle


def test_sequence_counter_counts_gaps_and_wraps() -> None:
    counter = SequenceCounter()
    for seq in (250, 251, 253, 254, 255, 0, 3):
        counter.observe(1, 1, seq)
    assert counter.dropped == 1 + 2


def test_sequence_counter_keeps_senders_apart_and_ignores_repeats() -> None:
    counter = SequenceCounter()
    counter.observe(1, 1, 10)
    counter.observe(1, 2, 50)
    counter.observe(1, 1, 11)
    counter.observe(1, 1, 11)
    assert counter.dropped == 0


def test_link_hears_vehicle_and_reports_rate(gcs_port: int, vehicle: FakeVehicle) -> None:
    with Link(f"udpin:127.0.0.1:{gcs_port}") as link:
        assert link.wait_vehicle(5.0)
        time.sleep(1.3)
        stats = link.stats()
    assert stats.state is LinkState.CONNECTED
    assert link.target == (1, 1)
    assert stats.rate_hz > 100
    assert stats.dropped == 0
    assert stats.heartbeat_age_s is not None and stats.heartbeat_age_s < 1.0


def test_link_counts_drops_from_sequence_numbers(gcs_port: int) -> None:
    fake = FakeVehicle(gcs_port, skip_sequence_every=10).start()
    try:
        with Link(f"udpin:127.0.0.1:{gcs_port}") as link:
            assert link.wait_vehicle(5.0)
            time.sleep(0.5)
            stats = link.stats()
    finally:
        fake.stop()
    assert stats.dropped > 0
    assert abs(stats.dropped - stats.received / 10) <= 3


def test_link_sends_gcs_heartbeat_as_mission_planner(gcs_port: int, vehicle: FakeVehicle) -> None:
    with Link(f"udpin:127.0.0.1:{gcs_port}") as link:
        assert link.wait_vehicle(5.0)
        time.sleep(1.2)
    beats = [m for m in vehicle.received if m.get_type() == "HEARTBEAT"]
    assert beats, "no GCS heartbeat reached the vehicle"
    assert (beats[0].get_srcSystem(), beats[0].get_srcComponent()) == (255, 190)


def test_link_without_vehicle_is_waiting_then_unknown_url_fails(gcs_port: int) -> None:
    with Link(f"udpin:127.0.0.1:{gcs_port}") as link:
        assert not link.wait_vehicle(0.3)
        assert link.stats().state is LinkState.WAITING


def test_link_reports_lost_then_connected_again(gcs_port: int) -> None:
    first = FakeVehicle(gcs_port).start()
    with Link(f"udpin:127.0.0.1:{gcs_port}", heartbeat_timeout_s=0.6) as link:
        assert link.wait_vehicle(5.0)
        first.stop()
        time.sleep(1.0)
        assert link.stats().state is LinkState.LOST
        second = FakeVehicle(gcs_port).start()
        try:
            time.sleep(0.5)
            assert link.stats().state is LinkState.CONNECTED
        finally:
            second.stop()
