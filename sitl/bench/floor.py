"""The lockstep's floor: `octo physics` answered at once by an FC that does no work.

The stand-in FC parses each frame with the FC's own codec, polls as the FC does and replies
with the FC's own HIL_ACTUATOR_CONTROLS, replaying a recorded flight's throttles open loop
(as `octo bench physics` does), so the physics flies what it flies in the real run. A frame
then costs the physics' step, its framing and both hand-overs: what the lockstep costs with
an FC that costs nothing, and the most that a faster FC could gain.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from firmware_model import Vehicle
from firmware_model.rotation import Vec

from ..fc.simulator.sim_link import SIM_MESSAGES, actuator_reply
from ..link import Codec, Endpoint, TcpStream, connect_tcp, mavlink, wait_readable
from ..physics.world import World
from ..processes.launcher import SitlProcesses
from ..runs.lockstep import airborne_args

__all__ = ["FLOOR_CONTENT", "lockstep_floor"]

FLOOR_CONTENT = "octo physics answered at once: the FC's codec and reply, no FC work"
_FRAME_SPIN_S = 0.001  # as the FC polls for the next frame
_FRAME_TIMEOUT_S = 5.0
_CONNECT_TIMEOUT_S = 5.0


def lockstep_floor(
    vehicle: Vehicle,
    world: World,
    throttles: Sequence[Vec],
    hold_pos_ned_m: tuple[float, float, float],
    seed: int = 0,
) -> float:
    """Wall seconds for `octo physics` (compiled core, full speed, in `world`, from the
    airborne start at `hold_pos_ned_m`) to fly one frame per throttle, answered at once;
    RuntimeError if the physics stops answering or closes the link first."""
    physics_args, _ = airborne_args(vehicle, "fd", seed, hold_pos_ned_m, 0)
    with tempfile.TemporaryDirectory() as logs:
        processes = SitlProcesses(
            [*physics_args, "--physics-core", "compiled"], [], log_dir=Path(logs), world=world
        )
        try:
            stream = _connect(processes.start_physics())
            try:
                return _replay(stream, throttles)
            finally:
                stream.close()
        finally:
            processes.stop()


def _connect(port: int) -> TcpStream:
    """The simulator link, as the FC opens it."""
    deadline = time.monotonic() + _CONNECT_TIMEOUT_S
    while time.monotonic() < deadline:
        sock = connect_tcp(Endpoint("tcp", "127.0.0.1", port), timeout_s=0.2)
        if sock is not None:
            return TcpStream(sock, Codec(1, mavlink.MAV_COMP_ID_AUTOPILOT1, fast=SIM_MESSAGES))
        time.sleep(0.05)
    raise RuntimeError(f"the physics did not accept a connection on port {port}")


def _replay(stream: TcpStream, throttles: Sequence[Vec]) -> float:
    """Answer one frame per throttle, armed; seconds from the first answer to the frame
    after the last."""
    answered = 0
    started = time.perf_counter()
    while True:
        if not wait_readable([stream], _FRAME_SPIN_S, _FRAME_TIMEOUT_S):
            raise RuntimeError(f"the physics sent no frame for {_FRAME_TIMEOUT_S:g} s")
        for msg in stream.receive():
            if msg.get_msgId() != mavlink.MAVLINK_MSG_ID_HIL_SENSOR or msg.id != 0:
                continue
            if answered == len(throttles):
                return time.perf_counter() - started
            if answered == 0:
                started = time.perf_counter()
            throttle = throttles[answered].tolist()  # as the FC passes its throttles
            stream.send(actuator_reply(stream.codec, msg.time_usec, throttle, True))
            answered += 1
        if stream.closed:
            raise RuntimeError(f"the physics closed the link after {answered} frames")
