"""The design panel of one client: pick a subsystem, change a key value, see the track re-wrap, save, run; then
the run's progress and its torque and power beside the previous revision's (``viewer/run_follow.py``)."""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Any, Protocol

import viser

from telasto.sim_contract.rig import Type1Rig
from telasto.viewer.design_edits import Editable, editables, edited_subsystem, edited_template, preview_rig
from telasto.viewer.hardpoints import ArmLink
from telasto.viewer.run_follow import follow, progress_line
from telasto.viewer.source import ApiSource, SourceError


class PanelHost(Protocol):
    """What the panel needs of its client's session (``viewer.session.ClientSession``): the API source, the rig
    shown, its arm links, drawing a previewed rig and opening a submitted job."""

    source: ApiSource

    @property
    def rig(self) -> Type1Rig | None: ...

    @property
    def arms(self) -> list[ArmLink]: ...

    def show_rig(self, rig: Type1Rig, arms: list[ArmLink] | None = None) -> bool: ...

    def open_job(self, job_id: str) -> None: ...


# The key values of the brief come first in the value list; the rest follow alphabetically.
KEY_FIRST = (
    "teeth",
    "pitch_radius_mm",
    "r_wheel_radius_mm",
    "f_wheel_radius_mm",
    "supportwheel_radius_mm",
    "armwheel_radius_mm",
    "track_tension_n",
    "rails_track",
    "hpl_r_wheel",
    "hpl_f_wheel",
    "hps_rail_front",
)


@dataclass
class PendingChanges:
    """Specs changed in this view and not saved yet, by (kind, name) -> (base revision, new spec)."""

    specs: dict[tuple[str, str], tuple[int, dict[str, Any]]] = field(default_factory=dict)

    def put(self, kind: str, name: str, base_revision: int, spec: dict[str, Any]) -> None:
        self.specs[(kind, name)] = (base_revision, spec)

    def get(self, kind: str, name: str) -> dict[str, Any] | None:
        entry = self.specs.get((kind, name))
        return entry[1] if entry else None


def _key_order(edit: Editable) -> tuple[int, str]:
    return (KEY_FIRST.index(edit.name) if edit.name in KEY_FIRST else len(KEY_FIRST), edit.label)


class DesignPanel:
    """Interactive design of the shown assembly; saving goes through the library API, running through jobs."""

    def __init__(self, gui: viser.GuiApi, session: PanelHost, assembly: str) -> None:
        self._gui, self._session, self._assembly = gui, session, assembly
        self._pending = PendingChanges()
        self._specs: dict[str, dict[str, Any]] = {}  # subsystem name -> public item (latest)
        self._templates: dict[str, dict[str, Any]] = {}
        self._editables: list[Editable] = []
        self._assembly_item: dict[str, Any] = {}
        self._busy = False
        self._subsystem = gui.add_dropdown("Subsystem", ("–",), hint="subsystem of this assembly to change")
        self._value_name = gui.add_dropdown("Value", ("–",))
        self._number = gui.add_number("Number", 0.0, step=0.1)
        self._point = gui.add_vector2("x, z (mm)", (0.0, 0.0), step=0.5)
        self._material = gui.add_dropdown("Material", ("–",))
        self._state = gui.add_markdown("No changes.")
        with gui.add_folder("Run settings"):
            self._speed = gui.add_number("Speed (km/h)", 25.0, min=1.0, max=150.0, step=1.0)
            self._end = gui.add_number("End time (s)", 10.0, min=0.5, max=60.0, step=0.5)
        self._save = gui.add_button("Save revision", icon=viser.Icon.DEVICE_FLOPPY, disabled=True)
        self._run = gui.add_button("Save and run", icon=viser.Icon.PLAYER_PLAY, color="green")
        self._subsystem.on_update(lambda _: self._pick_subsystem())
        self._value_name.on_update(lambda _: self._pick_value())
        for handle in (self._number, self._point, self._material):
            handle.on_update(lambda _: self._value_changed())
        self._save.on_click(lambda _: self._save_and_report())
        self._run.on_click(lambda _: self._save_and_run())

    def load(self, revision: int | None) -> None:
        """Read the assembly, its subsystems and their templates from the library."""
        source = self._session.source
        self._assembly_item = source.item("assemblies", self._assembly, revision)
        refs = self._assembly_item["spec"].get("subsystems") or {}
        for role, ref in refs.items():
            name = ref["name"] if isinstance(ref, dict) else str(ref)
            item = source.item("subsystems", name)
            self._specs[f"{role}: {name}"] = item
            based_on = item["spec"].get("based_on")
            if based_on and based_on not in self._templates:
                self._templates[based_on] = source.item("templates", based_on)
        try:
            self._material.options = tuple(source.names("materials")) or ("–",)
        except SourceError:
            self._material.options = ("–",)
        self._subsystem.options = tuple(self._specs) or ("–",)
        self._pick_subsystem()

    def _current(self) -> tuple[dict[str, Any], dict[str, Any]] | None:
        item = self._specs.get(str(self._subsystem.value))
        if item is None:
            return None
        name = item["spec"]["name"]
        spec = self._pending.get("subsystems", name) or item["spec"]
        template_item = self._templates.get(spec.get("based_on", ""), {})
        template = self._pending.get("templates", template_item.get("name", "")) or template_item.get("spec", {})
        return spec, template

    def _pick_subsystem(self) -> None:
        current = self._current()
        self._editables = sorted(editables(current[1], current[0]), key=_key_order) if current else []
        self._value_name.options = tuple(e.label for e in self._editables) or ("–",)
        self._pick_value()

    def _selected(self) -> Editable | None:
        return next((e for e in self._editables if e.label == self._value_name.value), None)

    def _pick_value(self) -> None:
        edit = self._selected()
        self._busy = True  # filling the inputs must not count as a user change
        try:
            self._number.visible = edit is not None and edit.kind == "parameter"
            self._point.visible = edit is not None and edit.kind == "hardpoint"
            self._material.visible = edit is not None and edit.kind == "material"
            if edit is None:
                return
            if edit.kind == "parameter":
                self._number.label = f"{edit.name} ({edit.unit})" if edit.unit else edit.name
                self._number.step = 1.0 if edit.integer else 0.5
                self._number.value = float(edit.value)  # type: ignore[misc]  # viser's setter is hidden from mypy
            elif edit.kind == "hardpoint":
                self._point.value = (float(edit.value[0]), float(edit.value[2]))  # type: ignore[misc]  # viser's setter is hidden from mypy
            elif edit.value in self._material.options:
                self._material.value = edit.value  # type: ignore[misc]  # viser's setter is hidden from mypy
        finally:
            self._busy = False

    def _value_changed(self) -> None:
        edit, current = self._selected(), self._current()
        if self._busy or edit is None or current is None or self._session.rig is None:
            return
        subsystem, template = current
        value = self._new_value(edit)
        if edit.kind == "material":
            self._pending.put(
                "templates",
                template["name"],
                self._revision_of_template(template),
                edited_template(template, edit.name, str(value)),
            )
        else:
            base = self._specs[str(self._subsystem.value)]["revision"]
            self._pending.put("subsystems", subsystem["name"], base, edited_subsystem(subsystem, edit, value))
        rig = preview_rig(self._session.rig, str(subsystem.get("template", "")), edit, value)
        wrapped = self._session.show_rig(rig, self._session.arms)
        self._refresh_editables(edit.label)
        self._state.content = self._pending_text() + ("" if wrapped else "  \n⚠ the track does not wrap")
        self._save.disabled = not self._pending.specs

    def _new_value(self, edit: Editable) -> Any:
        if edit.kind == "parameter":
            return self._number.value
        if edit.kind == "hardpoint":
            x, z = self._point.value
            return (x, edit.value[1], z)
        return self._material.value

    def _revision_of_template(self, template: dict[str, Any]) -> int:
        return int(self._templates[template["name"]]["revision"])

    def _refresh_editables(self, keep_label: str) -> None:
        current = self._current()
        if current:
            self._editables = sorted(editables(current[1], current[0]), key=_key_order)
        self._value_name.value = keep_label  # type: ignore[misc]  # viser's setter is hidden from mypy

    def _pending_text(self) -> str:
        names = ", ".join(f"{kind[:-1]} {name}" for kind, name in self._pending.specs)
        return f"**Unsaved:** {names}" if names else "No changes."

    def _save_and_report(self) -> None:
        self._save_all()

    def _save_all(self) -> bool:
        """PUT every changed spec with its base revision; a stale base (409) is reported, nothing is lost."""
        source = self._session.source
        try:
            for (kind, name), (base, spec) in list(self._pending.specs.items()):
                saved = source.put_item(kind, name, base, spec)
                del self._pending.specs[(kind, name)]
                self._remember(kind, saved)
        except SourceError as exc:
            self._state.content = f"⚠ Not saved: {exc}"
            return False
        try:
            self._repin_assembly()
        except SourceError as exc:
            self._state.content = f"⚠ Saved, but the assembly still pins the old revision: {exc}"
            return False
        self._state.content = "Saved as new revisions."
        self._save.disabled = True
        return True

    def _repin_assembly(self) -> None:
        """An assembly that pins a subsystem revision gets a new revision pinning the one just saved."""
        spec = self._assembly_item["spec"]
        latest = {item["name"]: int(item["revision"]) for item in self._specs.values()}
        refs = dict(spec.get("subsystems") or {})
        changed = False
        for role, ref in refs.items():
            if isinstance(ref, dict) and ref.get("revision") and latest.get(ref["name"], 0) > int(ref["revision"]):
                refs[role] = {**ref, "revision": latest[ref["name"]]}
                changed = True
        if changed:
            base = int(self._assembly_item["revision"])
            new_spec = {**spec, "subsystems": refs}
            self._assembly_item = self._session.source.put_item("assemblies", self._assembly, base, new_spec)

    def _remember(self, kind: str, saved: dict[str, Any]) -> None:
        if kind == "templates":
            self._templates[saved["name"]] = saved
            return
        for label, item in self._specs.items():
            if item["name"] == saved["name"]:
                self._specs[label] = saved

    def _save_and_run(self) -> None:
        if self._pending.specs and not self._save_all():
            return
        body = {
            "assembly": self._assembly,
            "revision": None,
            "speed_kmh": float(self._speed.value),
            "end_time_s": float(self._end.value),
            "window_s": [min(6.0, float(self._end.value) / 2), float(min(9.0, float(self._end.value)))],
            "priority": 0,
        }
        try:
            job = self._session.source.submit_job(body)
        except SourceError as exc:
            self._state.content = f"⚠ Not started: {exc}"
            return
        self._state.content = progress_line(job)
        self._session.open_job(str(job["id"]))
        # the panel follows the run to its end, then shows its torque and power beside the previous revision's
        threading.Thread(target=self._follow, args=(str(job["id"]),), daemon=True, name=f"follow-{job['id']}").start()

    def _follow(self, job_id: str) -> None:
        def show(text: str) -> None:
            self._state.content = text

        try:
            follow(self._session.source, job_id, show)
        except (SourceError, KeyError, RuntimeError) as exc:  # the API went away, or the view was closed
            show(f"⚠ Run {job_id}: could not follow it ({exc}) · [open its page](/runs/{job_id})")
