"""The signing timestamp store: per key, never lowered, never holding the key, where the user
keeps state."""

from __future__ import annotations

from pathlib import Path

import pytest

from octogcs.link import SigningKeyError
from octogcs.link.signing_store import STATE_DIR_ENV, TimestampStore, state_dir

KEY_A = bytes(range(32))
KEY_B = bytes(range(1, 33))


def test_each_key_keeps_its_own_timestamp_and_a_save_never_lowers_it(tmp_path: Path) -> None:
    a, b = TimestampStore(KEY_A, tmp_path), TimestampStore(KEY_B, tmp_path)
    assert a.load() == 0
    a.save(500)
    a.save(400)
    b.save(7)
    assert (a.load(), b.load()) == (500, 7)
    text = a.path.read_text()
    assert KEY_A.hex() not in text and KEY_B.hex() not in text


def test_a_damaged_file_is_one_readable_error(tmp_path: Path) -> None:
    store = TimestampStore(KEY_A, tmp_path)
    store.path.write_text("{not json")
    with pytest.raises(SigningKeyError, match="is damaged: delete it"):
        store.load()


def test_the_state_directory_follows_the_override_then_xdg(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.delenv(STATE_DIR_ENV)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path))
    assert state_dir() == tmp_path / "octogcs"
    monkeypatch.setenv(STATE_DIR_ENV, str(tmp_path / "mine"))
    assert state_dir() == tmp_path / "mine"
