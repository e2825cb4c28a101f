"""The compiled physics core against the plain-Python reference it is the twin of."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sitl.physics import OctoPhysics, SensorModel, layout, load_world
from sitl.physics.core import compiled_kernels, resolve_core
from sitl.runs import inprocess
from sitl.runs.scenarios import get_scenario
from sitl.vehicle_file import load_vehicle

pytestmark = pytest.mark.timeout(600)  # a fresh clone compiles the kernels once

RTOL = 1e-12
"""The issue's bound; the cores compute in the same order, so they agree bit for bit."""
CORES = ("reference", "compiled")


@pytest.fixture(scope="module", autouse=True)
def _compiled_available() -> None:
    """These tests need numba (a base dependency); one outdoor frame compiles (or loads) every
    kernel once for the module."""
    if compiled_kernels() is None:
        pytest.fail("numba is a dependency: the compiled core must import")
    vehicle, world = load_vehicle(), load_world("outdoor")
    physics = OctoPhysics(vehicle, 0, world, core="compiled")
    physics.reset_hover(np.array([0.0, 0.0, -2.0]))
    sensors = SensorModel(world, vehicle, 0, 0.004, core="compiled")
    sensors.sample(physics)
    sensors.measure(physics.truth())
    physics.advance(physics.hover_throttle(), 4)


def _pair(world: str, seed: int = 3) -> tuple[OctoPhysics, OctoPhysics]:
    vehicle, flown = load_vehicle(), load_world(world)
    return (
        OctoPhysics(vehicle, seed, flown, core="reference"),
        OctoPhysics(vehicle, seed, flown, core="compiled"),
    )


def _assert_same(reference: OctoPhysics, compiled: OctoPhysics) -> None:
    np.testing.assert_allclose(compiled.state, reference.state, rtol=RTOL, atol=0.0)
    assert compiled.time_s == reference.time_s
    a, b = reference.truth(), compiled.truth()
    np.testing.assert_allclose(
        b.specific_force_body_mps2, a.specific_force_body_mps2, rtol=RTOL, atol=0.0
    )
    np.testing.assert_array_equal(b.wind_ned_mps, a.wind_ned_mps)


@pytest.mark.parametrize("world", ["ideal", "outdoor"])
def test_one_frame_from_random_states_is_the_reference(world: str) -> None:
    rng = np.random.default_rng(17)
    reference, compiled = _pair(world)
    for trial in range(40):
        state = reference.state.copy()
        state[:3] = rng.normal(0.0, 1.0, 3) + [0.0, 0.0, -rng.uniform(0.0, 0.05)]
        state[3:6] = rng.normal(0.0, 2.0, 3)
        q = rng.normal(size=4)
        state[6:10] = q / np.linalg.norm(q)
        state[10:13] = rng.normal(0.0, 1.5, 3)
        state[13:17] = rng.uniform(-1.4, 1.4, 4)
        state[17:21] = rng.normal(0.0, 3.0, 4)
        state[21:] = rng.uniform(0.0, 900.0, 8)
        for physics in (reference, compiled):
            physics.state = state.copy()
            if trial % 5 == 1:
                physics.fail_rotor(trial % 8)
        throttle = rng.uniform(-0.2, 1.2, 8)
        throttle[trial % 8] = np.nan
        ground = 0.0 if trial % 2 else None  # the ground at z = 0 touches the low states
        for physics in (reference, compiled):
            physics.advance(throttle, 4, ground)
        _assert_same(reference, compiled)
        assert compiled.truth().finite


def test_ground_contact_and_hold_are_the_reference() -> None:
    reference, compiled = _pair("outdoor")
    for physics in (reference, compiled):
        physics.reset_hover(np.array([0.0, 0.0, -0.01]))
        physics.spin_down()
        physics.hold(8)
    _assert_same(reference, compiled)
    throttle = reference.hover_throttle() * 0.5
    for _ in range(50):  # sinks onto the ground and sits there
        for physics in (reference, compiled):
            physics.advance(throttle, 4, 0.0)
        _assert_same(reference, compiled)
    assert compiled.rest_on_ground() and reference.rest_on_ground()
    assert compiled.truth().specific_force_body_mps2[2] == pytest.approx(-9.80665, rel=1e-3)


@pytest.mark.parametrize("world", ["ideal", "outdoor"])
def test_sampled_frames_are_the_reference_bit_for_bit(world: str) -> None:
    """Truth and measurements, the flat array the lockstep encodes: 700 frames pass two blocks
    of draws, GNSS frames and an injected GNSS failure."""
    vehicle, flown = load_vehicle(), load_world(world)
    dt_s = 1.0 / vehicle.rates.control_hz
    reference, compiled = _pair(world)
    mixed = OctoPhysics(vehicle, 3, flown, core="reference")  # measured by compiled sensors
    runs = [
        (physics, SensorModel(flown, vehicle, 5, dt_s, core=core))
        for physics, core in ((reference, "reference"), (compiled, "compiled"), (mixed, "compiled"))
    ]
    for physics, _ in runs:
        physics.reset_hover(np.array([0.0, 0.0, -3.0]))
    throttle = reference.hover_throttle() * 1.01
    fixes = 0
    for frame in range(700):
        values = []
        for physics, sensors in runs:
            sensors.gps_failed = 300 <= frame < 340
            values.append(sensors.sample(physics).values)
            physics.advance(throttle, 4)
        np.testing.assert_array_equal(values[1], values[0])
        np.testing.assert_array_equal(values[2], values[0])
        fixes += bool(values[0][layout.GPS_FIX])
    assert 0 < fixes < 700 - 40 and not np.isnan(values[0][: layout.GPS_POS]).any()


def test_a_given_truth_is_measured_as_the_reference_measures_it() -> None:
    """`measure` of a truth (not sampled from a physics) goes through the same kernel."""
    vehicle, world = load_vehicle(), load_world("outdoor")
    dt_s = 1.0 / vehicle.rates.control_hz
    physics = OctoPhysics(vehicle, 3, world, core="reference")
    physics.reset_hover(np.array([0.0, 0.0, -3.0]))
    sensors = {core: SensorModel(world, vehicle, 5, dt_s, core=core) for core in CORES}
    for _ in range(300):
        truth = physics.truth()
        a, b = (sensors[core].measure(truth) for core in CORES)
        assert (a.gps is None) == (b.gps is None)
        for x, y in (
            (a.imu.accel_body_mps2, b.imu.accel_body_mps2),
            (a.imu.gyro_body_rps, b.imu.gyro_body_rps),
            (a.units.tilt_rad, b.units.tilt_rad),
            (a.units.rate_rps, b.units.rate_rps),
        ):
            np.testing.assert_array_equal(y, x)
        assert a.baro == b.baro and a.mag is not None and b.mag is not None
        np.testing.assert_array_equal(b.mag.field_body_gauss, a.mag.field_body_gauss)
        if a.gps is not None and b.gps is not None:
            np.testing.assert_array_equal(b.gps.pos_ned_m, a.gps.pos_ned_m)
            np.testing.assert_array_equal(b.gps.vel_ned_mps, a.gps.vel_ned_mps)
        physics.advance(physics.hover_throttle(), 4)


class _Recorded(OctoPhysics):
    """OctoPhysics that keeps its state after every frame, for the flight comparison."""

    states: list[np.ndarray]

    def advance(self, throttle: np.ndarray, steps: int, ground_z_m: float | None = None) -> None:
        super().advance(throttle, steps, ground_z_m)
        self.states.append(np.append(self.state, self.truth().specific_force_body_mps2))


def _flight(world: str, core: str, monkeypatch: pytest.MonkeyPatch) -> np.ndarray:
    states: list[np.ndarray] = []

    class Flight(_Recorded):
        def __init__(self, *args: object) -> None:
            super().__init__(*args)  # type: ignore[arg-type]
            self.states = states

    monkeypatch.setattr(inprocess, "OctoPhysics", Flight)
    report = inprocess.run(
        get_scenario("pitch45"), load_vehicle(), "mn", 0, world=load_world(world), physics_core=core
    )
    assert report["end_reason"] == "completed"
    return np.array(states)


@pytest.mark.parametrize("world", ["ideal", "outdoor"])
def test_pitch45_flight_is_the_reference_at_every_frame(
    world: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    reference = _flight(world, "reference", monkeypatch)
    compiled = _flight(world, "compiled", monkeypatch)
    assert reference.shape == compiled.shape and len(reference) > 5000
    np.testing.assert_allclose(compiled, reference, rtol=RTOL, atol=0.0)


@pytest.mark.processes
def test_a_second_process_loads_the_kernels_from_the_cache() -> None:
    """cache=True: after the module's first compile, a new process compiles nothing."""
    script = (  # what `octo physics` runs before it listens: every kernel once
        "from sitl.physics.warmup import warm_up\n"
        "from sitl.vehicle_file import load_vehicle\n"
        "assert warm_up(load_vehicle())\n"
    )
    env = {**os.environ, "NUMBA_DEBUG_CACHE": "1"}
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    pattern = r"data loaded from .*/_compiled(?:_sensors|_hil)?\.(\w+)-"
    loaded = set(re.findall(pattern, done.stdout))
    assert {
        "advance_frame",
        "truth_into",
        "sample_frame",
        "measure_into",
        "turbulence_step",
        "pack_frame",
    } <= loaded
    assert "data saved" not in done.stdout


@pytest.mark.processes
def test_after_the_warm_up_a_flight_compiles_nothing(tmp_path: Path) -> None:
    """The physics process warms up before it listens: from an empty cache, warm_up compiles
    every kernel a flight calls, so none compiles inside a lockstep (the FC would fail safe)."""
    script = (
        "import numpy as np\n"
        "from sitl.physics import OctoPhysics, load_world\n"
        "from sitl.physics.warmup import warm_up\n"
        "from sitl.runs import inprocess\n"
        "from sitl.runs.scenarios import get_scenario\n"
        "from sitl.vehicle_file import load_vehicle\n"
        "v = load_vehicle()\n"
        "assert warm_up(v)\n"
        "print('WARMED', flush=True)\n"
        "inprocess.run(get_scenario('hover'), v, 'mn', world=load_world('outdoor'))\n"
        "p = OctoPhysics(v, 0, load_world('calm'), 'compiled')\n"
        "p.reset_hover(np.zeros(3))\n"
        "p.spin_down()\n"
        "p.advance([0.0] * 8, 4, 0.0)\n"
        "p.truth()\n"
        "from sitl.geo import DEFAULT_HOME\n"
        "from sitl.link import Codec\n"
        "from sitl.physics.battery import LipoPack\n"
        "from sitl.physics.hil import HilEncoder, battery_status\n"
        "from sitl.physics.sensors import SensorModel\n"
        "frame = SensorModel(load_world('outdoor'), v, 0, 0.004).sample(p)\n"
        "hil = HilEncoder(DEFAULT_HOME, 9.81, with_truth=False, core='compiled')\n"
        "reading = battery_status(LipoPack(load_world('outdoor').battery).reading)\n"
        "hil.encode(frame, Codec(1, 1).main_sender, reading)\n"
    )
    env = {**os.environ, "NUMBA_DEBUG_CACHE": "1", "NUMBA_CACHE_DIR": str(tmp_path)}
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr[-2000:]
    before, marker, after = done.stdout.partition("WARMED")
    assert marker and "data saved" in before  # the cache was empty: the warm-up compiled
    assert "data saved" not in after, after


def test_unknown_core_is_refused() -> None:
    with pytest.raises(ValueError, match="physics core must be one of"):
        resolve_core("fast")


@pytest.mark.processes
def test_without_numba_the_reference_runs_and_says_so_once(tmp_path: Path) -> None:
    (tmp_path / "sitecustomize.py").write_text(
        "import sys\n"
        "class _NoNumba:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name == 'numba' or name.startswith('numba.'):\n"
        "            raise ImportError('numba blocked by the test')\n"
        "sys.meta_path.insert(0, _NoNumba())\n"
    )
    script = (
        "from sitl.physics import OctoPhysics\n"
        "from sitl.vehicle_file import load_vehicle\n"
        "v = load_vehicle()\n"
        "print(OctoPhysics(v).core, OctoPhysics(v, core='compiled').core)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["reference", "reference"]
    notices = [line for line in done.stderr.splitlines() if "numba not importable" in line]
    assert len(notices) == 1
    assert "plain-Python reference core" in notices[0]
