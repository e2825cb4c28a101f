"""The world loader: the shipped worlds load, every problem is one readable line."""

import re

import pytest

from sitl.errors import SitlError
from sitl.physics.world import WORLD_NAMES, WorldFileError, load_world, world_path


def test_the_shipped_worlds_load_with_their_estimators():
    worlds = {name: load_world(name) for name in WORLD_NAMES}
    assert {name: w.estimator for name, w in worlds.items()} == {
        "ideal": "truth",
        "calm": "ekf",
        "outdoor": "ekf",
    }
    assert all(w.name == name and len(w.sha256) == 64 for name, w in worlds.items())
    assert worlds["outdoor"].wind.turbulence_w20_kt == 15.0
    assert worlds["outdoor"].wind.mean_speed_mps == 3.0
    assert worlds["calm"].wind.mean_speed_mps == 0.0
    assert worlds["ideal"].actuators.time_constant_up_s is None  # the vehicle's


def test_the_worlds_gps_latency_is_ekf2s_default_delay():
    for name in ("calm", "outdoor"):
        assert load_world(name).gps.latency_s == pytest.approx(0.110)  # EKF2_GPS_DELAY 110 ms


def test_every_shipped_world_is_listed_and_every_value_of_a_real_world_says_its_source():
    shipped = {p.stem for p in world_path("ideal").parent.glob("*.toml")}
    assert shipped == set(WORLD_NAMES)
    for name in ("calm", "outdoor"):
        for line in world_path(name).read_text().splitlines():
            if re.match(r"^\w+ = ", line):
                assert "#" in line, f"{name}: {line}"


def test_the_world_files_ship_as_package_data():
    pyproject = (world_path("ideal").parents[3] / "pyproject.toml").read_text()
    assert '"physics/worlds/*.toml"' in pyproject


def _write(tmp_path, text):
    path = tmp_path / "w.toml"
    path.write_text(text)
    return str(path)


def _ideal_text():
    return world_path("ideal").read_text()


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda t: t + "\n[[broken", "is not valid TOML"),
        (lambda t: t.replace("[baro]", "[baro]\nnoise_pa = 1.0"), "unknown key"),
        (lambda t: t.replace("latency_s = 0.0\nhoriz", "horiz"), "[gps] is missing latency_s"),
        (lambda t: t.replace("rate_hz = 10.0", "rate_hz = 0.0"), "must be positive"),
        (lambda t: t.replace("noise_m = 0.0", "noise_m = -1.0"), "must be finite and not neg"),
        (lambda t: t.replace("noise_m = 0.0", 'noise_m = "small"'), "must be a number"),
        (lambda t: t.replace('estimator = "truth"', 'estimator = "magic"'), "estimator must be"),
        (lambda t: t.replace("[aero]", "[aero2]"), "unknown key(s) or section(s)"),
        (lambda t: t.replace("mean_from_deg = 0.0", "mean_from_deg = 360.0"), "below 360"),
        (lambda t: t.replace("error_max_frac = 0.0", "error_max_frac = 1.5"), "in [0, 1)"),
        (lambda t: t.replace("[0.216, 0.015, 0.428]", "[0.2, 0.4]"), "a list of 3 numbers"),
    ],
)
def test_a_bad_world_file_is_one_line_naming_the_problem(tmp_path, edit, message):
    text = edit(_ideal_text())
    assert text != _ideal_text()
    with pytest.raises(WorldFileError) as caught:
        load_world(_write(tmp_path, text))
    text = str(caught.value)
    assert message in text and "\n" not in text
    assert isinstance(caught.value, SitlError) and isinstance(caught.value, ValueError)


def test_a_missing_world_names_the_shipped_ones():
    with pytest.raises(WorldFileError, match=r"cannot read world file .*ideal, calm, outdoor"):
        load_world("windy")
