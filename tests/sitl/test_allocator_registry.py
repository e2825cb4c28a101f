"""One allocator registry: CA_METHOD ids, the dialect's OCTO_ALLOCATOR enum and firmware_model."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import octogcs.dialect
from firmware_model import ALLOCATORS
from sitl.fc.control.allocators import ALLOCATOR_IDS, ALLOCATOR_NAMES, default_allocator
from sitl.link import mavlink

_XML = Path(octogcs.dialect.__file__).with_name("octo.xml")


def test_every_built_allocator_has_its_dialect_id_and_no_other():
    assert set(ALLOCATOR_IDS) == set(ALLOCATORS)
    for name, value in ALLOCATOR_IDS.items():
        assert getattr(mavlink, f"OCTO_ALLOCATOR_{name.upper()}") == value


def test_the_generated_dialect_matches_the_xml_it_came_from():
    enum = ET.parse(_XML).find(".//enum[@name='OCTO_ALLOCATOR']")
    assert enum is not None
    in_xml = {e.get("name"): int(e.get("value", "-1")) for e in enum.iter("entry")}
    assert in_xml == {f"OCTO_ALLOCATOR_{name.upper()}": v for name, v in ALLOCATOR_IDS.items()}


def test_names_and_ids_are_inverse_and_the_default_is_mn():
    assert {ALLOCATOR_IDS[name]: name for name in ALLOCATOR_IDS} == ALLOCATOR_NAMES
    assert default_allocator() == "mn"
