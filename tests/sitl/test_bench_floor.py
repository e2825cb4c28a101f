"""The lockstep floor: the physics process answered at once, frame by frame, then stopped."""

import subprocess

import numpy as np
import pytest

from sitl.bench.floor import lockstep_floor
from sitl.physics import load_world

pytestmark = pytest.mark.processes


def _physics_processes() -> list[str]:
    listed = subprocess.run(["ps", "-eo", "args"], capture_output=True, text=True).stdout
    return [line for line in listed.splitlines() if "-m sitl physics" in line]


@pytest.mark.timeout(120)
def test_the_floor_flies_its_frames_and_leaves_no_process(vehicle):
    before = _physics_processes()
    hover = [np.full(8, 0.55)] * 250
    wall_s = lockstep_floor(vehicle, load_world("ideal"), hover, (0.0, 0.0, -2.0))
    assert 0.0 < wall_s < 30.0  # 1 s of flight; a bound on a loaded host, not a speed target
    assert _physics_processes() == before


@pytest.mark.timeout(120)
def test_no_throttles_is_one_frame_waited_for(vehicle):
    assert lockstep_floor(vehicle, load_world("ideal"), [], (0.0, 0.0, -2.0)) < 30.0
