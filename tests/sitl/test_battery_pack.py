"""The physics' LiPo pack: OCV curve, the sag's closed form, drain by coulombs, the ideal pack."""

from __future__ import annotations

import dataclasses
import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from sitl.physics.battery import LipoPack, cell_ocv_v
from sitl.physics.model import OctoPhysics
from sitl.physics.world import load_world
from sitl.vehicle_file import load_vehicle


@pytest.fixture
def pack_params():
    return load_world("outdoor").battery


def test_ocv_runs_from_full_to_empty_monotonically():
    socs = np.linspace(0.0, 1.0, 101)
    volts = [cell_ocv_v(s) for s in socs]
    assert volts[0] == pytest.approx(3.27) and volts[-1] == pytest.approx(4.20)
    assert all(b > a for a, b in itertools.pairwise(volts))


def test_terminal_voltage_satisfies_v_equals_e_minus_i_r(pack_params):
    pack = LipoPack(pack_params)
    reading = pack.draw(800.0, 0.0)
    emf = 6 * 4.20
    r = pack_params.internal_resistance_ohm
    assert reading.voltage_v == pytest.approx(emf - r * reading.current_a, rel=1e-12)
    motor_a = reading.current_a - pack_params.avionics_current_a
    assert motor_a * reading.voltage_v == pytest.approx(800.0 / 0.8, rel=1e-9)


def test_beyond_the_maximum_power_the_voltage_sits_at_half_the_emf(pack_params):
    pack = LipoPack(pack_params)
    emf = 6 * 4.20 - pack_params.internal_resistance_ohm * pack_params.avionics_current_a
    reading = pack.draw(1e6, 0.0)
    assert reading.voltage_v == pytest.approx(emf / 2)


def test_charge_falls_by_the_coulombs_drawn(pack_params):
    pack = LipoPack(pack_params)
    current = pack.draw(800.0, 0.0).current_a
    for _ in range(1000):
        pack.draw(800.0, 0.036)  # 36 s in all
    drawn_mah = current * 36.0 / 3.6
    assert 1.0 - pack.charge_frac == pytest.approx(drawn_mah / 16000.0, rel=0.01)


def test_ideal_pack_never_drains_nor_sags():
    pack = LipoPack(load_world("ideal").battery)
    reading = pack.draw(800.0, 3600.0)
    assert pack.charge_frac == 1.0 and reading.voltage_v == pytest.approx(25.2)
    assert reading.current_a == pytest.approx(800.0 / 0.8 / 25.2 + 0.5)


def test_hover_shaft_power_is_k_q_omega_cubed_and_momentum_theory_agrees():
    vehicle = load_vehicle()
    physics = OctoPhysics(vehicle, 0, load_world("ideal"))
    physics.reset_hover(np.zeros(3), 0.0, 0.0)
    power_w = physics.shaft_power_w()
    rotor_thrust_n = vehicle.body.mass_kg * vehicle.body.gravity_mps2 / 8
    omega = math.sqrt(rotor_thrust_n / vehicle.rotor.thrust_coefficient_n_s2)
    assert power_w == pytest.approx(8 * vehicle.rotor.drag_coefficient_nm_s2 * omega**3, rel=0.05)
    # Ideal induced power T^1.5 / sqrt(2 rho A) of a 13" prop: a figure of merit of ~0.75.
    ideal_w = 8 * rotor_thrust_n**1.5 / math.sqrt(2 * 1.17 * math.pi * 0.165**2)
    assert 0.6 < ideal_w / power_w < 0.9


def test_world_file_refuses_a_fractional_cell_count(tmp_path):
    text = Path(load_world("ideal").source).read_text()
    path = tmp_path / "w.toml"
    path.write_text(text.replace("cells = 6 ", "cells = 6.5 "))
    with pytest.raises(ValueError, match="whole number"):
        load_world(str(path))


def test_all_shipped_worlds_carry_a_pack():
    for name in ("ideal", "calm", "outdoor"):
        assert dataclasses.is_dataclass(load_world(name).battery)
