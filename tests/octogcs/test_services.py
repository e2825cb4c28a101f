"""Services against the scripted vehicle: parameters, commands and refusals, the profile."""

from __future__ import annotations

from pathlib import Path

import pytest

from octogcs.services import (
    CommandError,
    ParamError,
    ProfileError,
    ProfileSpec,
    read_param_file,
    write_param_file,
)
from octogcs.session import GcsSession
from octogcs.vehicle import decode_param, encode_param
from octogcs.vehicle.params import ParamEncoding

from .fake_vehicle import FakeVehicle, M


def test_int32_params_travel_bytewise() -> None:
    wire = encode_param(3, 6, ParamEncoding.BYTEWISE)
    assert wire != 3.0
    assert decode_param(wire, 6, ParamEncoding.BYTEWISE) == 3.0
    assert encode_param(3, 6, ParamEncoding.C_CAST) == 3.0


def test_fetch_all_get_and_set_with_echo(session: GcsSession) -> None:
    params = session.params.fetch_all(timeout_s=5.0)
    assert set(params) == {"CA_METHOD", "MOT_CAP_KGF", "MIS_TAKEOFF_ALT"}
    assert params["CA_METHOD"].is_integer
    assert session.params.set("CA_METHOD", 2).value == 2.0
    assert session.params.get("CA_METHOD").text() == "2"
    assert session.params.set("MOT_CAP_KGF", 1.4).text() == "1.4"


def test_refused_param_set_says_why_and_keeps_the_value(session: GcsSession) -> None:
    session.params.fetch_all(timeout_s=5.0)
    with pytest.raises(ParamError, match=r"outside \[1.2, 1.7\].*it is 1.7"):
        session.params.set("MOT_CAP_KGF", 3.0)


def test_integer_param_refuses_fraction_before_sending(session: GcsSession) -> None:
    session.params.fetch_all(timeout_s=5.0)
    with pytest.raises(ParamError, match="not an integer"):
        session.params.set("CA_METHOD", 1.5)


def test_param_file_round_trip_and_load(
    session: GcsSession, vehicle: FakeVehicle, tmp_path: Path
) -> None:
    """Every value the vehicle holds comes back from the file with its type, the bytewise
    int32 among them (3, not the 4e-45 a float cast of its wire bits would give), and a loaded
    file changes the vehicle's own values (as the scripted vehicle decodes them)."""
    held = {p.name: p for p in vehicle.params}
    held["CA_METHOD"].value = 3  # nonzero: 0 has the same bits as an int32 and as a float
    values = session.params.fetch_all(timeout_s=5.0).values()
    path = tmp_path / "params.txt"
    assert write_param_file(path, values) == 3
    expected = {name: pytest.approx(p.value, rel=1e-7) for name, p in held.items()}
    assert read_param_file(path) == expected
    rows = [line.split("\t") for line in path.read_text().splitlines() if not line.startswith("#")]
    assert {row[2]: (row[3], int(row[4])) for row in rows} == {
        "CA_METHOD": ("3", M.MAV_PARAM_TYPE_INT32),
        "MIS_TAKEOFF_ALT": ("2.5", M.MAV_PARAM_TYPE_REAL32),
        "MOT_CAP_KGF": ("1.7", M.MAV_PARAM_TYPE_REAL32),
    }
    path.write_text("MIS_TAKEOFF_ALT 4.0\nCA_METHOD 1\n")
    assert sorted(session.params.load(path)) == ["CA_METHOD", "MIS_TAKEOFF_ALT"]
    assert session.model.params["MIS_TAKEOFF_ALT"].value == 4.0
    assert session.model.params["CA_METHOD"].value == 1.0
    assert (held["CA_METHOD"].value, held["MIS_TAKEOFF_ALT"].value) == (1.0, 4.0)
    assert held["MOT_CAP_KGF"].value == 1.7  # a value the file does not name is left alone


def test_bad_param_file_line_is_one_readable_error(tmp_path: Path) -> None:
    path = tmp_path / "bad.txt"
    path.write_text("A B C\n")
    with pytest.raises(ParamError, match=r"bad\.txt:1"):
        read_param_file(path)


def test_refused_command_carries_the_vehicles_reason(session: GcsSession) -> None:
    with pytest.raises(CommandError, match=r"NAV_TAKEOFF refused \(DENIED\): arm first") as err:
        session.actions.takeoff()
    assert err.value.reason == "arm first"


def test_unanswered_command_retries_then_fails(session: GcsSession, vehicle: FakeVehicle) -> None:
    vehicle.stop()
    session.commands.ack_timeout_s = 0.2
    with pytest.raises(CommandError, match="no COMMAND_ACK after 3 tries"):
        session.actions.arm()


def test_profile_commander_arms_takes_off_flies_and_lands(session: GcsSession) -> None:
    said: list[str] = []
    events: list[str] = []
    session.events.subscribe(lambda e: events.append(f"{e.kind}:{e.name}"))
    commander = session.profile_commander(say=said.append)
    commander.run(ProfileSpec("pitch", 20.0, 1.0, 1.0, 1.0), allocator="mm", timeout_s=20.0)
    assert said[:4] == ["allocator MM", "armed", "taking off", "holding position"]
    assert "profile done" in said and said[-1] == "landed"
    assert "profile:start" in events and "profile:end" in events
    assert session.model.params["CA_METHOD"].value == 2.0


def test_profile_spec_rejects_bad_values() -> None:
    with pytest.raises(ValueError, match="axis"):
        ProfileSpec("sideways", 10, 1, 1, 1)
    with pytest.raises(ValueError, match="hold_s"):
        ProfileSpec("roll", 10, 1, -1, 1)
    with pytest.raises(ValueError, match="amplitude"):
        ProfileSpec("roll", 120, 1, 1, 1)


def test_refused_profile_ends_the_run_with_the_reason(
    session: GcsSession, vehicle: FakeVehicle
) -> None:
    vehicle.refuse_profile = "amplitude beyond the envelope"
    with pytest.raises(ProfileError, match=r"USER_1 refused.*amplitude beyond the envelope"):
        session.profile_commander(say=lambda _t: None).run(
            ProfileSpec("roll", 10, 1, 1, 1), timeout_s=10.0
        )
