"""The uncertain values of a resolved assembly and a sample of them applied to it.

A value is addressed by its library path: ``subsystems.<role>.parameters.<name>`` (the subsystem's own
override and range when it has one, else its template's), ``subsystems.<role>.parts.<part>.mass_kg`` (the
part's inertia scales with its mass: same shape) and ``materials.<name>.<field>`` /
``materials.<name>.impact.<field>``. Applying a sample gives a new ``ResolvedAssembly`` (pure), whose
``resolved_hash`` also covers the sampled values, so every sample is its own reproducible design.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Iterator, Mapping
from typing import Any, cast

from telasto.library.canonical import combined_hash
from telasto.library.resolve import ResolvedAssembly, ResolvedSubsystem, SpecSource
from telasto.library.specs import MaterialSpec, SubsystemSpec
from telasto.library.specs.common import Quantity
from telasto.uncertainty.sampling import Dimension

MATERIAL_FIELDS = ("mu_static", "mu_dynamic", "stiction_velocity_m_s", "friction_velocity_m_s")
IMPACT_FIELDS = ("stiffness_n_per_m", "exponent", "max_damping_ns_per_m", "penetration_depth_mm")


def _subsystem_dimensions(source: SpecSource, role: str, sub: ResolvedSubsystem) -> Iterator[Dimension]:
    spec = cast(SubsystemSpec, source.get("subsystems", sub.name, sub.revision).spec)
    for name, definition in sub.template.parameters.items():
        own = spec.parameters.get(name)
        span = own.range if own is not None else definition.range
        if span is not None:
            yield Dimension(f"subsystems.{role}.parameters.{name}", sub.parameters[name], span)
    for name, part in sub.template.parts.items():
        if part.range is not None:
            yield Dimension(f"subsystems.{role}.parts.{name}.mass_kg", part.mass_kg, part.range)


def _material_dimensions(name: str, material: MaterialSpec) -> Iterator[Dimension]:
    quantities: list[tuple[str, Quantity]] = [(f, getattr(material, f)) for f in MATERIAL_FIELDS]
    quantities += [(f"impact.{f}", getattr(material.impact, f)) for f in IMPACT_FIELDS]
    for field, quantity in quantities:
        if quantity.range is not None:
            yield Dimension(f"materials.{name}.{field}", quantity.value, quantity.range)


def ranged_values(source: SpecSource, resolved: ResolvedAssembly) -> list[Dimension]:
    """Every value of the assembly that carries a range (sampled or not), in a fixed order."""
    found: list[Dimension] = []
    for role, sub in sorted(resolved.subsystems.items()):
        found.extend(_subsystem_dimensions(source, role, sub))
    for name in sorted(resolved.materials):
        found.extend(_material_dimensions(name, resolved.materials[name]))
    return found


def ensemble_dimensions(
    source: SpecSource,
    resolved: ResolvedAssembly,
    build: Callable[[ResolvedAssembly], Any],
    exclude: frozenset[str] = frozenset(),
) -> list[Dimension]:
    """The values an ensemble samples: ranged, ``ensemble`` true, not excluded, and reaching the built rig.

    A value the rig builder never reads (e.g. the chassis mass on the type-1 rig) is left out: sampling it
    would only add noise to the sensitivity ranking.
    """
    nominal = _dumped(build(resolved))
    chosen = []
    for dim in ranged_values(source, resolved):
        if not dim.span.ensemble or dim.name in exclude:
            continue
        probe = dim.span.high if dim.span.high != dim.nominal else dim.span.low
        if _dumped(build(apply_values(resolved, {dim.name: probe}))) != nominal:
            chosen.append(dim)
    return chosen


def _dumped(rig: Any) -> str:
    data = rig.model_dump(mode="json")
    data.pop("assembly_hash", None)
    return json.dumps(data, sort_keys=True)


def apply_values(resolved: ResolvedAssembly, values: Mapping[str, float]) -> ResolvedAssembly:
    """The assembly with the given values replaced (paths as in the module docstring); KeyError names a bad path."""
    subsystems = dict(resolved.subsystems)
    materials = dict(resolved.materials)
    for path, value in values.items():
        head, name, *rest = path.split(".")
        if head == "subsystems":
            subsystems[name] = _with_subsystem_value(subsystems[name], rest, float(value), path)
        elif head == "materials":
            materials[name] = _with_material_value(materials[name], rest, float(value), path)
        else:
            raise KeyError(f"{path}: not a subsystems.* or materials.* path")
    payload = json.dumps({k: float(v) for k, v in sorted(values.items())})
    digest = combined_hash([resolved.resolved_hash, payload]) if values else resolved.resolved_hash
    return dataclasses.replace(resolved, subsystems=subsystems, materials=materials, resolved_hash=digest)


def _with_subsystem_value(sub: ResolvedSubsystem, rest: list[str], value: float, path: str) -> ResolvedSubsystem:
    if rest[:1] == ["parameters"] and len(rest) == 2 and rest[1] in sub.parameters:
        return dataclasses.replace(sub, parameters={**sub.parameters, rest[1]: value})
    if rest[:1] == ["parts"] and len(rest) == 3 and rest[2] == "mass_kg" and rest[1] in sub.template.parts:
        part = sub.template.parts[rest[1]]
        scale = value / part.mass_kg
        inertia = part.inertia.model_copy(update={k: v * scale for k, v in part.inertia.model_dump().items()})
        parts = {**sub.template.parts, rest[1]: part.model_copy(update={"mass_kg": value, "inertia": inertia})}
        return dataclasses.replace(sub, template=sub.template.model_copy(update={"parts": parts}))
    raise KeyError(f"{path}: no such parameter or part mass")


def _with_material_value(material: MaterialSpec, rest: list[str], value: float, path: str) -> MaterialSpec:
    if len(rest) == 1 and rest[0] in MATERIAL_FIELDS:
        quantity = getattr(material, rest[0])
        return material.model_copy(update={rest[0]: quantity.model_copy(update={"value": value})})
    if len(rest) == 2 and rest[0] == "impact" and rest[1] in IMPACT_FIELDS:
        quantity = getattr(material.impact, rest[1])
        impact = material.impact.model_copy(update={rest[1]: quantity.model_copy(update={"value": value})})
        return material.model_copy(update={"impact": impact})
    raise KeyError(f"{path}: no such material value")
