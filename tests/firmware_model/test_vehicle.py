import pytest

from firmware_model import KGF_N, VehicleFileError, default_vehicle_path
from sitl.vehicle_file import load_vehicle


def _variant(tmp_path, old, new):
    text = default_vehicle_path().read_text()
    assert old in text
    path = tmp_path / "vehicle.toml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_default_vehicle_loads_with_its_derived_numbers(vehicle):
    assert vehicle.body.mass_kg == 8.8
    assert vehicle.rotor.max_thrust_kgf == 1.7
    assert vehicle.motor_limit_n == pytest.approx(1.7 * KGF_N)
    assert vehicle.rotor.max_speed_rps == pytest.approx(750.5, abs=0.1)
    assert len(vehicle.sha256) == 64


def test_with_motor_cap_lowers_the_limit_but_never_above_design(vehicle):
    assert vehicle.with_motor_cap(1.4).motor_limit_n == pytest.approx(1.4 * KGF_N)
    with pytest.raises(VehicleFileError, match="must be in"):
        vehicle.with_motor_cap(2.0)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("mass_kg = 8.8", "mass_kg = -8.8", "mass_kg must be positive"),
        ("mass_kg = 8.8", "mass_kg = 'heavy'", "mass_kg must be a number"),
        ("mass_kg = 8.8", "mass_kilos = 8.8", "unknown key"),
        ("inertia_kgm2 = [0.23, 0.23, 0.42]", "inertia_kgm2 = [0.23, 0.23]", "list of 3"),
        ("motor_thrust_cap_kgf = 1.7", "motor_thrust_cap_kgf = 1.9", "exceeds the design"),
        ("control_hz = 250.0", "control_hz = 300.0", "whole multiple"),
        ("mass_kg = 8.8", "mass_kg = 15.0", "cannot hover"),
        ("spin = [1, -1, -1, 1, 1, -1, -1, 1]", "spin = [1, -1, 2, 1, 1, -1, -1, 1]", "spin"),
        ("[rates]", "[ratez]", "unknown section|missing section"),
        ("mass_kg = 8.8", "mass_kg = 8.8 8", "not valid TOML"),
    ],
)
def test_bad_vehicle_files_are_refused_in_one_readable_line(tmp_path, old, new, message):
    with pytest.raises(VehicleFileError, match=message) as info:
        load_vehicle(_variant(tmp_path, old, new))
    assert "\n" not in str(info.value)


def test_missing_key_and_missing_file_are_named(tmp_path):
    with pytest.raises(VehicleFileError, match=r"\[body\] is missing mass_kg"):
        load_vehicle(_variant(tmp_path, "mass_kg = 8.8 ", "# mass_kg = 8.8 "))
    with pytest.raises(VehicleFileError, match="cannot read vehicle file"):
        load_vehicle(tmp_path / "nope.toml")


def test_every_number_in_the_shipped_file_says_where_it_comes_from():
    for line in default_vehicle_path().read_text().splitlines():
        if "=" in line and not line.lstrip().startswith("#"):
            assert "#" in line, f"uncommented value: {line}"
