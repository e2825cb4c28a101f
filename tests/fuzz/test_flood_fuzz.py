"""A flood of datagrams at a running FC's GCS port, on a pair of processes of its own.

The requests are PARAM_REQUEST_LIST: each costs the FC a decode, and before the FC answered at
most one list each half second, each cost it sixty PARAM_VALUEs and left it deaf for seconds.
"""

from __future__ import annotations

import time

import pytest

from sitl.link import MavClient, mavlink
from sitl.processes.launcher import SitlProcesses

from .budget import survived, thrown
from .live import answers_timesync, sim_time_s

M = mavlink
pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]
_FLOOD_S = 2.0


@pytest.fixture
def pair(tmp_path):
    client = MavClient()
    processes = SitlProcesses(
        ["--speed", "1"],
        ["--allocator", "fd", "--udp-out", f"127.0.0.1:{client.port}"],
        log_dir=tmp_path,
    )
    with processes:
        client.wait(lambda m: m.get_type() == "HOME_POSITION", 15, "HOME_POSITION")
        yield client, processes
    client.close()


def test_a_flood_of_small_requests_does_not_stall_the_lockstep(pair):
    client, processes = pair
    request = client.codec.pack(M.MAVLink_param_request_list_message(1, 1))  # 12 bytes
    sim_before_s, started = sim_time_s(client), time.monotonic()
    sent = 0
    while time.monotonic() - started < _FLOOD_S:  # decoding one costs more than sending it
        client.sock.sendto(request, client.vehicle)
        sent += 1
    sim_s = sim_time_s(client) - sim_before_s  # asked at once: what ran during the flood
    thrown("fc-gcs flood", sent)
    assert answers_timesync(client) and processes.procs["fc"].poll() is None
    survived("fc-gcs flood", sent)  # it answers again once the flood ends
    # The flood and the FC share two cores with physics: the pace drops (30-60 % here), but a
    # stalled lockstep would not move at all.
    assert sim_s > 0.1 * _FLOOD_S, f"{sim_s:.2f} s simulated in {_FLOOD_S:g} s of flood"
