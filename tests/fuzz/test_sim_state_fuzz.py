"""Hostile state from the simulator link at the FC's control step and telemetry, in process.

What `octo fc` does with each frame's HIL_STATE_QUATERNION and OCTO_UNIT_STATE: the estimate
goes to the commander (and FlightCore when armed), then every stream is built from it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from .budget import examples, survived, thrown
from .harness import InProcessFc, level_estimate
from .strategies import hostile_floats

_SIZES = {
    "pos_ned_m": 3,
    "vel_ned_mps": 3,
    "q_wb": 4,
    "rates_body_rps": 3,
    "unit_tilt_rad": 4,
    "unit_rate_rps": 4,
}
_STEP_S = 0.004
pytestmark = [
    pytest.mark.filterwarnings("ignore::RuntimeWarning"),  # NaN arithmetic, expected
    pytest.mark.xdist_group("test_sim_state_fuzz"),  # its module fixture, built on one worker
]


@pytest.fixture(scope="module")
def fc(vehicle):
    return InProcessFc(vehicle)


def _hostile_fields():
    """Some estimate fields replaced by hostile values."""
    arrays = {
        name: st.lists(hostile_floats(), min_size=size, max_size=size).map(np.array)
        for name, size in _SIZES.items()
    }
    return st.fixed_dictionaries({}, optional=arrays)


def _flying(fc: InProcessFc) -> float:
    """Armed and taking off from the ground; returns the sim time reached."""
    cmd = fc.fc.commander
    cmd.simulator_connected(keep_home=True)  # a new run: landed, disarmed
    fc.make_ready()
    assert cmd.arm() is None
    assert cmd.takeoff(2.0) is None
    time_s = cmd.snapshot.time_s
    for _ in range(3):
        time_s += _STEP_S
        cmd.on_estimate(time_s, level_estimate())
    return time_s


@settings(max_examples=examples(200))
@given(
    st.booleans().flatmap(
        lambda armed: st.tuples(st.just(armed), st.lists(_hostile_fields(), min_size=1, max_size=5))
    ),
    st.integers(0, 2**64 - 1),
)
def test_hostile_estimates_never_raise_and_every_stream_still_packs(fc, armed_states, time_us):
    armed, states = armed_states
    thrown("fc-sim", len(states))
    cmd = fc.fc.commander
    if armed:
        _flying(fc)
    for fields in states:
        throttle = cmd.on_estimate(time_us / 1e6, level_estimate(**fields))
        assert throttle.shape == (8,)
        msgs = [build() for build in fc.fc.telemetry.builders.values()]
        assert fc.packs([m for m in msgs if m is not None])
    cmd.simulator_connected(keep_home=True)
    survived("fc-sim", len(states))


@pytest.mark.parametrize("tilt", [math.inf, -math.inf])
def test_an_infinite_unit_tilt_while_flying_does_not_raise(fc, tilt):
    time_s = _flying(fc) + _STEP_S
    held = fc.fc.commander.snapshot.throttle
    try:
        throttle = fc.fc.commander.on_estimate(
            time_s, level_estimate(unit_tilt_rad=np.full(4, tilt))
        )
        assert np.array_equal(throttle, held)  # the sample is skipped: the motors hold
    finally:
        fc.fc.commander.simulator_connected(keep_home=True)


@settings(max_examples=examples(20))
@given(st.sampled_from(sorted(_SIZES)), st.sampled_from([math.nan, math.inf, -math.inf]))
def test_one_non_finite_sample_neither_stops_the_motors_nor_poisons_the_controller(fc, name, value):
    cmd = fc.fc.commander
    time_s = _flying(fc)
    bad = level_estimate(**{name: np.full(_SIZES[name], value)})
    time_s += _STEP_S
    assert np.all(np.isfinite(cmd.on_estimate(time_s, bad)))
    for _ in range(3):
        time_s += _STEP_S
        throttle = cmd.on_estimate(time_s, level_estimate())
    assert np.all(np.isfinite(throttle))
