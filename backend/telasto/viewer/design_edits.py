"""Pure edits of a subsystem spec from the 3D view, and their immediate effect on the displayed rig.

An edit changes a parameter value, a hardpoint or a contact's material of one subsystem (spec units: mm). The
saved revision is resolved by the design library as usual; for the instant preview the same edit is applied to
the current rig here, so the track re-wraps without a round trip (the names are the template's, see
``telasto.library.specs.templates``).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from telasto.frames import MM
from telasto.sim_contract import pitch
from telasto.sim_contract.rig import Type1Rig

EDIT_NOTE = "changed interactively in the 3D view"

# Template parameter -> which wheels of the rig (by role) take the radius.
WHEEL_RADIUS_ROLES: dict[str, tuple[str, ...]] = {
    "f_wheel_radius_mm": ("front_wheel",),
    "supportwheel_radius_mm": ("support_wheel",),
    "armwheel_radius_mm": ("arm_wheel",),
    "r_wheel_radius_mm": ("rear_idler",),
}
# Template hardpoint -> rig wheel role when the wheel's name does not tell (the thesis template's names).
HARDPOINT_ROLES: dict[str, str] = {"hpl_f_wheel": "front_wheel", "hpl_r_wheel": "rear_idler"}


@dataclass(frozen=True)
class Editable:
    """One value a user may change: ``parameter`` (a number), ``hardpoint`` (x, z in mm) or ``material``."""

    kind: Literal["parameter", "hardpoint", "material"]
    name: str
    value: Any
    unit: str = ""
    minimum: float | None = None
    maximum: float | None = None
    integer: bool = False

    @property
    def label(self) -> str:
        suffix = {"parameter": "", "hardpoint": " (hardpoint)", "material": " (material)"}[self.kind]
        return f"{self.name}{suffix}"


def editables(template: Mapping[str, Any], subsystem: Mapping[str, Any]) -> list[Editable]:
    """The parameters, hardpoints and contact materials of a subsystem, with its current values."""
    found: list[Editable] = []
    values = subsystem.get("parameters") or {}
    for name, definition in sorted((template.get("parameters") or {}).items()):
        value = (values.get(name) or {}).get("value", definition.get("value"))
        found.append(
            Editable(
                "parameter",
                name,
                value,
                str(definition.get("unit", "")),
                definition.get("min"),
                definition.get("max"),
                bool(definition.get("integer", False)),
            )
        )
    overrides = subsystem.get("hardpoints") or {}
    for name, point in sorted((template.get("hardpoints") or {}).items()):
        current = overrides.get(name, point)
        found.append(Editable("hardpoint", name, (current["x_mm"], current["y_mm"], current["z_mm"]), "mm"))
    for name, contact in sorted((template.get("contacts") or {}).items()):
        found.append(Editable("material", name, contact.get("material"), ""))
    return found


def edited_subsystem(subsystem: Mapping[str, Any], edit: Editable, value: Any) -> dict[str, Any]:
    """A copy of the subsystem spec with ``edit`` set to ``value``, its provenance saying it was edited here.

    Materials are chosen by the template's contacts, not by subsystem values: see :func:`edited_template`.
    """
    spec = copy.deepcopy(dict(subsystem))
    if edit.kind == "parameter":
        number = int(round(float(value))) if edit.integer else float(value)
        spec.setdefault("parameters", {})[edit.name] = {"value": number, "estimate": EDIT_NOTE}
    elif edit.kind == "hardpoint":
        x, y, z = (float(c) for c in value)
        spec.setdefault("hardpoints", {})[edit.name] = {
            "x_mm": x,
            "y_mm": y,
            "z_mm": z,
            "estimate": EDIT_NOTE,
        }
    else:
        raise ValueError("a contact material is set on the template, not on a subsystem")
    return spec


def edited_template(template: Mapping[str, Any], contact: str, material: str) -> dict[str, Any]:
    """A copy of the template spec with ``contact`` using ``material``."""
    spec = copy.deepcopy(dict(template))
    spec["contacts"][contact]["material"] = material
    return spec


def _with(model: Any, **changes: Any) -> Any:
    return type(model).model_validate({**model.model_dump(), **changes})


def preview_rig(rig: Type1Rig, template_kind: str, edit: Editable, value: Any) -> Type1Rig:
    """The rig as it will look after the edit (the drawn geometry only; the library resolves the rest)."""
    if edit.kind == "material" and "rail" in edit.name:
        return _with(rig, rail=_with(rig.rail, material=str(value)))
    if edit.kind == "hardpoint":
        return _moved_point(rig, edit.name, (float(value[0]) * MM, float(value[2]) * MM))
    if edit.kind != "parameter":
        return rig
    number = float(value)
    if template_kind == "drive_sprocket" and edit.name == "teeth":  # the pitch radius follows from the teeth
        teeth = int(round(number))
        radius = pitch.pitch_radius_m(rig.track.pitch_m, teeth)
        return _with(rig, sprocket=_with(rig.sprocket, teeth=teeth, pitch_radius_m=radius))
    if edit.name in WHEEL_RADIUS_ROLES:
        roles = WHEEL_RADIUS_ROLES[edit.name]
        wheels = tuple(_with(w, radius_m=number * MM) if w.role in roles else w for w in rig.wheels)
        return _with(rig, wheels=wheels)
    if edit.name == "track_tension_n":
        return _with(rig, tensioner=_with(rig.tensioner, target_tension_n=number))
    if edit.name == "rail_front_tip_radius_mm":
        return _with(rig, rail=_with(rig.rail, front_tip_radius_m=number * MM))
    if template_kind == "track" and edit.name == "pitch_mm":
        return _with(rig, track=_with(rig.track, pitch_m=number * MM))
    if template_kind == "track" and edit.name == "width_mm":
        return _with(rig, track=_with(rig.track, width_m=number * MM))
    if template_kind == "track" and edit.name == "n_segments":
        return _with(rig, track=_with(rig.track, n_segments=int(round(number))))
    return rig


def _moved_point(rig: Type1Rig, hardpoint: str, point: tuple[float, float]) -> Type1Rig:
    """Move the wheel, rail end or sprocket that sits at ``hardpoint`` to ``point`` (x_m, z_m)."""
    if hardpoint == "hps_sprocket_loc_single":
        return _with(rig, sprocket=_with(rig.sprocket, center=point))
    if hardpoint == "hps_rail_front":
        return _with(rig, rail=_with(rig.rail, front=point))
    if hardpoint == "hps_rail_rear":
        return _with(rig, rail=_with(rig.rail, rear=point))
    part = hardpoint.removeprefix("hpl_").removeprefix("hps_")
    role = HARDPOINT_ROLES.get(hardpoint)
    matches = [w for w in rig.wheels if w.name == part or w.name == f"{part}s"]
    if not matches and role:
        matches = [w for w in rig.wheels if w.role == role][:1]
    if not matches:
        return rig
    moved = tuple(_with(w, center=point) if w in matches else w for w in rig.wheels)
    return _with(rig, wheels=moved)
