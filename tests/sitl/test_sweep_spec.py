"""Sweep specs: every bad spec is one line, ranges and counts expand as written, and a task's
key changes with what decides its flight and nothing else."""

from __future__ import annotations

import dataclasses

import pytest

from firmware_model import ALLOCATORS, Effectiveness
from sitl.sweep.fly import plant_of, world_of
from sitl.sweep.spec import SweepSpecError, load_spec
from sitl.sweep.tasks import expand

from .octo_cli import octo
from .sweep_helpers import SMALL_SPEC, write_spec


def test_the_shipped_specs_expand_to_their_documented_sizes():
    envelope = expand(load_spec("envelope"))
    assert len(envelope) == 2 * len(ALLOCATORS) * 11 * 10
    assert sorted({t.amplitude_deg for t in envelope}) == [20.0 + 5 * i for i in range(11)]
    assert len(expand(load_spec("robustness"))) == len(ALLOCATORS) * 5 * 3 * 3 * 4
    assert len({t.key for t in envelope}) == len(envelope)
    margin = expand(load_spec("margin"))
    assert len(margin) == 3 * 6 * 10 and {t.world for t in margin} == {"outdoor"}
    assert sorted({t.motor_cap_kgf for t in margin}) == [1.4, 1.45, 1.5, 1.55, 1.6, 1.7]


@pytest.mark.processes
@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[axes]\nallocators = ['fd']\n", "scenarios"),
        ("[axes]\nallocators = ['xx']\nscenarios = ['hover']\n", "allocators must be one of"),
        ("mode = 'fast'\n[axes]\nallocators = 'all'\nscenarios = ['hover']\n", "mode"),
        ("[axes]\nallocators = 'all'\nscenarios = ['hover']\namplitude_deg = [30]\n", "profiled"),
        (
            "[axes]\nallocators='all'\nscenarios=['pitch45']\namplitude_deg={from=5,to=1,step=1}\n",
            "to >= from",
        ),
        ("[axes]\nallocators = 'all'\nscenarios = ['hover']\nseeds = -1\n", "whole number"),
        ("[axes]\nallocators = 'all'\nscenarios = ['hover']\nwind = [1]\n", "unknown key"),
        (
            "mode = 'mavlink'\n[axes]\nallocators = 'all'\nscenarios = ['hover']\nmass_pct = [5]\n",
            "need mode inprocess",
        ),
        ("[axes\n", "not valid TOML"),
    ],
)
def test_a_bad_spec_is_one_readable_line(tmp_path, text, message):
    path = write_spec(tmp_path, text)
    with pytest.raises(SweepSpecError, match=message):
        load_spec(str(path))
    done = octo("sweep", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and done.stderr.startswith("octo: error: ")
    assert message in done.stderr


def test_a_range_includes_both_ends_and_a_count_numbers_seeds_from_zero(tmp_path):
    text = (
        "[axes]\nallocators = ['fd']\nscenarios = ['pitch45']\nseeds = 3\n"
        "amplitude_deg = { from = 20, to = 30, step = 2.5 }\n"
    )
    spec = load_spec(str(write_spec(tmp_path, text)))
    assert spec.amplitude_deg == (20.0, 22.5, 25.0, 27.5, 30.0)
    assert spec.seeds == (0, 1, 2)


def test_a_key_follows_the_flight_and_not_the_file_names(tmp_path):
    small = expand(load_spec(str(write_spec(tmp_path))))
    copy = expand(load_spec(str(write_spec(tmp_path, SMALL_SPEC, "elsewhere.toml"))))
    assert [t.key for t in small] == [t.key for t in copy]
    task = small[0]
    assert dataclasses.replace(task, world="./ideal.toml").key == task.key
    for change in ({"seed": 7}, {"mass_pct": 5.0}, {"code_version": "0" * 64}):
        assert dataclasses.replace(task, **change).key != task.key


def test_perturbations_change_the_plant_and_the_world_only(tmp_path, vehicle):
    text = (
        "world = 'outdoor'\n[axes]\nallocators = ['fd']\nscenarios = ['hover']\n"
        "mass_pct = [10]\ncog_offset_cm = [[2, -1, 0]]\nmotor_spread_pct = [5]\nwind_mps = [6]\n"
    )
    (task,) = expand(load_spec(str(write_spec(tmp_path, text))))
    plant = plant_of(task, vehicle)
    assert plant.body.mass_kg == pytest.approx(1.1 * vehicle.body.mass_kg)
    assert plant.body.inertia_kgm2[2] == pytest.approx(1.1 * vehicle.body.inertia_kgm2[2])
    moved = Effectiveness.from_geometry(plant.geometry).joint_pos_m
    nominal = Effectiveness.from_geometry(vehicle.geometry).joint_pos_m
    assert (moved - nominal).ravel() == pytest.approx([-0.02, 0.01, 0.0] * 4)
    world = world_of(task)
    assert world.wind.mean_speed_mps == 6.0 and world.actuators.spread_frac == 0.05
    assert vehicle.geometry.cog_offset_m == (0.0, 0.0, 0.0)
