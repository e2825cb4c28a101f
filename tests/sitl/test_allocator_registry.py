"""One allocator registry: CA_METHOD ids, the dialect's OCTO_ALLOCATOR enum and firmware_model."""

from __future__ import annotations

import importlib.util
import xml.etree.ElementTree as ET
from pathlib import Path
from types import ModuleType

import octogcs.dialect
from firmware_model import ALLOCATORS
from octogcs.dialect import octo
from octogcs.dialect._generate import generate_unformatted
from sitl.fc.control.allocators import ALLOCATOR_IDS, ALLOCATOR_NAMES, default_allocator
from sitl.link import mavlink

_XML = Path(octogcs.dialect.__file__).with_name("octo.xml")


def test_every_built_allocator_has_its_dialect_id_and_no_other():
    assert set(ALLOCATOR_IDS) == set(ALLOCATORS)
    for name, value in ALLOCATOR_IDS.items():
        assert getattr(mavlink, f"OCTO_ALLOCATOR_{name.upper()}") == value


_MESSAGE_ATTRIBUTES = (
    "id", "msgname", "fieldnames", "ordered_fieldnames", "fieldtypes", "fielddisplays_by_name",
    "fieldenums_by_name", "fieldunits_by_name", "native_format", "orders", "lengths",
    "array_lengths", "crc_extra", "instance_field", "instance_offset",
)  # fmt: skip
"""What a message class carries onto the wire and into a decoder (crc_extra, format, fields)."""


def _wire_contents(module: ModuleType) -> dict[str, object]:
    """Every message's wire attributes, every enum's entries and every module-level constant."""
    contents: dict[str, object] = {}
    for msgid, cls in module.mavlink_map.items():
        wire = {key: getattr(cls, key, None) for key in _MESSAGE_ATTRIBUTES}
        contents[f"message {msgid}"] = {**wire, "unpacker": cls.unpacker.format}
    for name, enum in module.enums.items():
        contents[f"enum {name}"] = (
            enum.bitmask,
            {value: (e.name, e.description, e.param, e.label) for value, e in enum.items()},
        )
    for name, value in vars(module).items():
        if name.isupper() and isinstance(value, int | float | str | bytes):
            contents[name] = value
    return contents


def test_the_generated_dialect_matches_the_xml_it_came_from(tmp_path):
    """mavgen run again on octo.xml (into a scratch directory) gives the committed module's
    every message, field, CRC extra, enum and constant: a stale octo.py fails until `make
    dialect` is run."""
    enum = ET.parse(_XML).find(".//enum[@name='OCTO_ALLOCATOR']")
    assert enum is not None
    in_xml = {e.get("name"): int(e.get("value", "-1")) for e in enum.iter("entry")}
    assert in_xml == {f"OCTO_ALLOCATOR_{name.upper()}": v for name, v in ALLOCATOR_IDS.items()}
    path = generate_unformatted(tmp_path)
    assert path is not None, "mavgen failed on octo.xml"
    spec = importlib.util.spec_from_file_location("_regenerated_octo", path)
    assert spec is not None and spec.loader is not None
    regenerated = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(regenerated)
    fresh, committed = _wire_contents(regenerated), _wire_contents(octo)
    assert len(fresh) > 300  # common.xml's messages and enums came along
    stale = sorted(
        key for key in fresh.keys() | committed.keys() if fresh.get(key) != committed.get(key)
    )
    assert not stale, f"octogcs/dialect/octo.py is stale (run `make dialect`): {stale[:10]}"


def test_names_and_ids_are_inverse_and_the_default_is_mn():
    assert {ALLOCATOR_IDS[name]: name for name in ALLOCATOR_IDS} == ALLOCATOR_NAMES
    assert default_allocator() == "mn"
