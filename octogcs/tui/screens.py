"""Modal screens: confirmation, the profile form, the allocator choice, the parameter editor."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import ClassVar

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Grid, Horizontal, Vertical
from textual.screen import ModalScreen, Screen
from textual.widgets import Button, DataTable, Footer, Input, Label, OptionList, Select

from ..services import PRESETS, ProfileSpec
from ..services.actions import ALLOCATORS
from ..services.profile import AXES
from ..vehicle import ParamValue

__all__ = ["AllocatorScreen", "ConfirmScreen", "ParamsScreen", "ProfileScreen"]


class ConfirmScreen(ModalScreen[bool]):
    """Yes or no, by key (y/n) or button."""

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("y", "answer(True)", "Yes"),
        Binding("n,escape", "answer(False)", "No"),
    ]

    def __init__(self, question: str) -> None:
        super().__init__()
        self.question = question

    def compose(self) -> ComposeResult:
        with Vertical(id="dialog"):
            yield Label(self.question, id="question")
            with Horizontal(classes="buttons"):
                yield Button("Yes (y)", variant="error", compact=True, id="yes")
                yield Button("No (n)", variant="primary", compact=True, id="no")

    def action_answer(self, answer: bool) -> None:
        """Close with the answer."""
        self.dismiss(answer)

    @on(Button.Pressed)
    def _pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id == "yes")


_FIELDS = (
    ("amplitude", "amplitude °", "amplitude_deg"),
    ("ramp", "ramp s", "ramp_up_s"),
    ("hold", "hold s", "hold_s"),
    ("ramp_down", "ramp-down s", "ramp_down_s"),
)


class ProfileScreen(ModalScreen[ProfileSpec | None]):
    """The trapezoid profile form, with the paper's two scenarios as presets."""

    AUTO_FOCUS = "#amplitude"
    BINDINGS: ClassVar[list[BindingType]] = [Binding("escape", "cancel", "Cancel")]

    def compose(self) -> ComposeResult:
        preset = PRESETS["pitch45"]
        with Vertical(id="dialog"):
            yield Label("Trapezoid profile (Enter runs, Esc cancels)", id="question")
            with Grid(id="form"):
                yield Label("preset")
                yield Select(
                    [(name, name) for name in PRESETS],
                    value="pitch45",
                    allow_blank=False,
                    id="preset",
                    compact=True,  # one grid row: a bordered Select shows no value in it
                )
                yield Label("axis")
                yield Select(
                    [(a, a) for a in AXES],
                    value=preset.axis,
                    allow_blank=False,
                    id="axis",
                    compact=True,
                )
                for field_id, label, attr in _FIELDS:
                    yield Label(label)
                    yield Input(
                        str(getattr(preset, attr)), id=field_id, type="number", compact=True
                    )
            yield Label("", id="error")
            with Horizontal(classes="buttons"):
                yield Button("Run", variant="success", compact=True, id="run")
                yield Button("Cancel", compact=True, id="cancel")

    @on(Select.Changed, "#preset")
    def _preset(self, event: Select.Changed) -> None:
        spec = PRESETS[str(event.value)]
        self.query_one("#axis", Select).value = spec.axis
        for field_id, _label, attr in _FIELDS:
            self.query_one(f"#{field_id}", Input).value = str(getattr(spec, attr))

    def spec(self) -> ProfileSpec:
        """The form's values (ValueError when one is not valid)."""
        values: dict[str, float] = {}
        for field_id, label, attr in _FIELDS:
            text = self.query_one(f"#{field_id}", Input).value
            try:
                values[attr] = float(text)
            except ValueError:
                raise ValueError(f"{label}: {text!r} is not a number") from None
        return ProfileSpec(axis=str(self.query_one("#axis", Select).value), **values)

    @on(Input.Submitted)
    @on(Button.Pressed, "#run")
    def _run(self) -> None:
        try:
            spec = self.spec()
        except ValueError as exc:
            self.query_one("#error", Label).update(str(exc))
            return
        self.dismiss(spec)

    @on(Button.Pressed, "#cancel")
    def action_cancel(self) -> None:
        """Close without running."""
        self.dismiss(None)


class AllocatorScreen(ModalScreen[str | None]):
    """Choose the allocator (CA_METHOD)."""

    BINDINGS: ClassVar[list[BindingType]] = [Binding("escape", "cancel", "Cancel")]

    def __init__(self, current: str | None) -> None:
        super().__init__()
        self.current = current

    def compose(self) -> ComposeResult:
        with Vertical(id="dialog"):
            yield Label(f"Allocator (now {self.current or '?'})", id="question")
            yield OptionList(*ALLOCATORS, id="allocators")

    @on(OptionList.OptionSelected)
    def _chosen(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(ALLOCATORS[event.option_index])

    def action_cancel(self) -> None:
        """Close without a change."""
        self.dismiss(None)


ParamsSource = Callable[[], dict[str, ParamValue]]
ParamCommand = Callable[[str, list[str]], None]


class ParamsScreen(Screen[None]):
    """All parameters: filter, select a row to edit, `save FILE` / `load FILE`."""

    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("escape", "app.pop_screen", "Back"),
        Binding("ctrl+r", "refresh_params", "Refresh"),
    ]

    def __init__(self, source: ParamsSource, command: ParamCommand) -> None:
        super().__init__()
        self.source = source
        self.command = command
        self._shown: list[tuple[str, str]] = []

    def compose(self) -> ComposeResult:
        yield Input(placeholder="filter by name", id="filter")
        yield DataTable(id="table", cursor_type="row", zebra_stripes=True)
        yield Input(placeholder="NAME=VALUE sets · save FILE · load FILE", id="edit")
        yield Footer()

    def on_mount(self) -> None:
        """Columns, rows, and a refresh while the list is still arriving."""
        table = self.query_one(DataTable)
        table.add_columns("name", "value", "type")
        self.set_interval(0.5, self._fill)
        self._fill()

    def _fill(self) -> None:
        needle = self.query_one("#filter", Input).value.strip().upper()
        params = sorted(self.source().values(), key=lambda p: p.name)
        rows = [(p.name, p.text()) for p in params if needle in p.name]
        if rows == self._shown:
            return
        self._shown = rows
        table = self.query_one(DataTable)
        table.clear()
        kinds = {p.name: ("int" if p.is_integer else "float") for p in params}
        for name, value in rows:
            table.add_row(name, value, kinds[name], key=name)

    @on(Input.Changed, "#filter")
    def _filter(self) -> None:
        self._fill()

    @on(DataTable.RowSelected)
    def _edit(self, event: DataTable.RowSelected) -> None:
        name = str(event.row_key.value)
        value = dict(self._shown).get(name, "")
        edit = self.query_one("#edit", Input)
        edit.value = f"{name}={value}"
        edit.focus()

    @on(Input.Submitted, "#edit")
    def _submit(self, event: Input.Submitted) -> None:
        text = event.value.strip()
        if "=" in text:
            name, value = (part.strip() for part in text.split("=", 1))
            self.command("set", [name.upper(), value])
        elif text.split(maxsplit=1)[0:1] in (["save"], ["load"]) and len(text.split()) == 2:
            verb, path = text.split()
            self.command(verb, [str(Path(path).expanduser())])
        else:
            self.app.notify("type NAME=VALUE, save FILE or load FILE", severity="warning")
            return
        event.input.value = ""

    def action_refresh_params(self) -> None:
        """Fetch the whole list again."""
        self.command("refresh", [])
