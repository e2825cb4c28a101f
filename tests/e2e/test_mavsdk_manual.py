"""MAVSDK's ManualControl in POSCTL: a forward stick flies the vehicle forward; when the
inputs stop, COM_RC_LOSS_T later NAV_RCL_ACT 1 holds (HOLD)."""

from __future__ import annotations

import threading
import time

import pytest
from mavsdk.plugins.action import Action
from mavsdk.plugins.manual_control import ManualControl
from mavsdk.plugins.telemetry import FlightMode, Telemetry

from .mavsdk_helpers import mavsdk_system, until

pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]


def _stream(manual: ManualControl, sticks: list[float], stop: threading.Event) -> None:
    """Send the current sticks at 20 Hz until told to stop (a joystick's stream)."""
    while not stop.is_set():
        manual.set_manual_control_input(*sticks)
        time.sleep(0.05)


def test_forward_stick_flies_forward_and_its_loss_holds():
    with mavsdk_system(fc_args=("--param", "NAV_RCL_ACT=1")) as system:
        telemetry, action, manual = Telemetry(system), Action(system), ManualControl(system)
        until(lambda: telemetry.health().is_armable, 30, "armable")
        action.arm()
        action.takeoff()
        until(lambda: telemetry.position_velocity_ned().position.down_m < -2.3, 30, "takeoff")
        time.sleep(1.0)
        start = telemetry.position_velocity_ned().position
        sticks = [0.0, 0.0, 0.5, 0.0]  # x pitch, y roll, z throttle (0.5 centre), r yaw
        stop = threading.Event()
        sender = threading.Thread(target=_stream, args=(manual, sticks, stop), daemon=True)
        sender.start()
        try:
            time.sleep(0.3)
            manual.start_position_control()
            until(lambda: telemetry.flight_mode() == FlightMode.POSCTL, 5, "POSCTL")
            yaw_deg = telemetry.attitude_euler().yaw_deg
            sticks[0] = 0.5  # half forward: 1 m/s along the heading
            time.sleep(2.0)
            sticks[0] = 0.0
            time.sleep(1.0)
        finally:
            stop.set()
            sender.join()
        moved = telemetry.position_velocity_ned().position
        assert abs(yaw_deg) < 10.0  # the takeoff heading is north
        assert moved.north_m - start.north_m > 1.5
        assert abs(moved.east_m - start.east_m) < 0.5
        until(lambda: telemetry.flight_mode() == FlightMode.HOLD, 5, "HOLD after the loss")
