"""MAVSDK on the launched processes: one system on a free loopback port, and polling."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator
from typing import Any

from mavsdk import ComponentType, Configuration, ConnectionResult, Mavsdk

from sitl.physics.world import World
from sitl.processes.launcher import SitlProcesses, free_udp_port


def until(predicate: Callable[[], Any], timeout_s: float, what: str) -> Any:
    """Poll every 0.1 s until `predicate` is truthy; its value, or AssertionError at timeout."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


@contextlib.contextmanager
def mavsdk_system(
    world: World | None = None, fc_args: tuple[str, ...] = (), speed: str = "2"
) -> Iterator[Any]:
    """Physics at `speed` and FC streaming to MAVSDK; both stopped on the way out. Paced by
    default: MAVSDK reads the last value streamed, and the FC paces its streams on wall time,
    so at `max` a reading taken in motion is many sim seconds old. A test that reads only
    steady states may fly at `max`."""
    port = free_udp_port()
    processes = SitlProcesses(
        ["--speed", speed], ["--udp-out", f"127.0.0.1:{port}", *fc_args], world=world
    )
    mavsdk = None
    try:
        processes.__enter__()
        config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
        mavsdk = Mavsdk(config)
        assert mavsdk.add_any_connection(f"udpin://127.0.0.1:{port}") == ConnectionResult.SUCCESS
        system = mavsdk.first_autopilot(15.0)
        assert system is not None, "MAVSDK found no autopilot"
        yield system
    finally:
        if mavsdk is not None:
            mavsdk.destroy()
        processes.stop()
