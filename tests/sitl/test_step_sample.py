"""StepSample: an in-process step sent as OCTO_CONTROL_STEP decodes to the same record."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from firmware_model import AllocationFlags, ProfilePhase
from firmware_model.rotation import rot_to_quat
from sitl.fc.control.allocators import ALLOCATOR_IDS
from sitl.link import Codec, mavlink
from sitl.runs import inprocess
from sitl.runs.scenarios import get_scenario
from sitl.runs.step import StepSample
from sitl.vehicle_file import load_vehicle

# Its module-scoped fixture is built once, on one worker.
pytestmark = pytest.mark.xdist_group("test_step_sample")

M = mavlink
_VECTORS = (
    "q_wb",
    "pos_ned_m",
    "R_sp_wb",
    "pos_sp_ned_m",
    "u_d",
    "Z_n",
    "thrust_sp_n",
    "tilt_sp_rad",
    "tilt_rad",
    "motor_thrust_n",
)


def _as_fc_sends(sample: StepSample) -> bytes:
    """The frame the FC's telemetry packs for this step (field order of the dialect)."""
    saturated = sum(1 << m for m, flag in enumerate(sample.motor_saturated) if flag)
    phase = M.OCTO_PROFILE_NONE if sample.profile_phase is None else int(sample.profile_phase)
    msg = M.MAVLink_octo_control_step_message(
        round(sample.time_s * 1e6),
        sample.q_wb.tolist(),
        sample.pos_ned_m.tolist(),
        rot_to_quat(sample.R_sp_wb).tolist(),
        sample.pos_sp_ned_m.tolist(),
        sample.u_d.tolist(),
        sample.Z_n.tolist(),
        sample.thrust_sp_n.tolist(),
        sample.tilt_sp_rad.tolist(),
        sample.tilt_rad.tolist(),
        sample.motor_thrust_n.tolist(),
        sample.alloc_time_us,
        int(sample.flags),
        saturated,
        ALLOCATOR_IDS[sample.allocator],
        phase,
    )
    return Codec(1, 1).pack(msg)


def _flown(scenario: str, allocator: str, duration_s: float) -> list[StepSample]:
    samples: list[StepSample] = []
    short = dataclasses.replace(get_scenario(scenario), duration_s=duration_s)
    inprocess.run(short, load_vehicle(), allocator, observer=samples.append)
    return samples


@pytest.fixture(scope="module")
def samples() -> list[StepSample]:
    """Hover, then the first of pitch45's ramp (a profile phase on every step)."""
    flown = _flown("hover", "fd", 0.05) + _flown("pitch45", "mmx", 1.2)
    # Bits the short flights leave clear: every rotor but one saturated, two flags.
    odd = dataclasses.replace(
        flown[-1],
        motor_saturated=np.array([True] * 7 + [False]),
        flags=AllocationFlags.FALLBACK | AllocationFlags.UNIT_OUT,
    )
    return [*flown, odd]


def test_in_process_sample_survives_octo_control_step_to_float32_precision(samples):
    codec = Codec(255, 190)
    for sample in samples:
        (msg,) = codec.parse(_as_fc_sends(sample))
        decoded = StepSample.from_message(msg)
        assert decoded.time_s == pytest.approx(sample.time_s, abs=1e-6)
        for name in _VECTORS:
            np.testing.assert_allclose(
                getattr(decoded, name), getattr(sample, name), rtol=1e-6, atol=1e-6, err_msg=name
            )
        np.testing.assert_array_equal(decoded.motor_saturated, sample.motor_saturated)
        assert decoded.alloc_time_us == pytest.approx(sample.alloc_time_us, rel=1e-6)
        assert (decoded.flags, decoded.allocator, decoded.profile_phase) == (
            sample.flags,
            sample.allocator,
            sample.profile_phase,
        )


def test_samples_carry_the_profile_phase_only_when_a_profile_runs(samples):
    phases = {sample.profile_phase for sample in samples}
    assert None in phases and {ProfilePhase.BEFORE, ProfilePhase.RAMP_UP} <= phases
