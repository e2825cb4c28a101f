"""docs/foxglove/octogcs-layout.json names only topics and fields that octogcs publishes."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

from octogcs.recorder import FOXGLOVE_SCHEMAS, TOPIC_SCHEMAS

_LAYOUT = Path(__file__).parents[2] / "docs" / "foxglove" / "octogcs-layout.json"
_STEP = re.compile(r"\.?([A-Za-z_]\w*)((?:\[\d+\])*)")


def _layout() -> dict[str, Any]:
    layout: dict[str, Any] = json.loads(_LAYOUT.read_text())
    return layout


def _resolve(path: str) -> dict[str, Any]:
    """The JSON Schema of the field a Foxglove message path (`/topic.a[0].b`) names."""
    topic, _, fields = path.partition(".")
    schema: dict[str, Any] = json.loads(FOXGLOVE_SCHEMAS[TOPIC_SCHEMAS[topic]])
    position = 0
    fields = "." + fields
    while position < len(fields):
        match = _STEP.match(fields, position)
        assert match is not None, f"{path}: cannot read {fields[position:]!r}"
        schema = schema["properties"][match.group(1)]
        for _ in re.findall(r"\[\d+\]", match.group(2)):
            schema = schema["items"]
        position = match.end()
    return schema


def _plot_paths() -> list[str]:
    return [
        entry["value"]
        for panel_id, config in _layout()["configById"].items()
        if panel_id.startswith("Plot!")
        for entry in config["paths"]
    ]


def test_the_layout_has_a_3d_view_three_plots_and_the_log() -> None:
    panels = sorted(panel_id.split("!")[0] for panel_id in _layout()["configById"])
    assert panels == ["3D", "Plot", "Plot", "Plot", "RosOut"]


@pytest.mark.parametrize("path", _plot_paths())
def test_every_plotted_path_is_a_number_octogcs_publishes(path: str) -> None:
    assert "number" in _resolve(path)["type"]


def test_the_3d_view_follows_the_body_and_draws_the_urdf_topic() -> None:
    config = _layout()["configById"]["3D!octogcs"]
    assert config["followTf"] == "body"
    assert set(config["topics"]) <= set(TOPIC_SCHEMAS)
    assert "/robot_description" in config["topics"]


def test_the_log_panel_shows_the_log_topic() -> None:
    config = _layout()["configById"]["RosOut!log"]
    assert TOPIC_SCHEMAS[config["topicToRender"]] == "foxglove.Log"
