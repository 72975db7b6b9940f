"""Resolve an assembly into its subsystems, effective parameters and hardpoints, materials and mounts.

Pure: specs come from a ``SpecSource`` (the seed files or the database). Hardpoints stay in mm in the template
frame here; ``telasto.library.to_rig`` converts to SI.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, cast

from telasto.frames import mirror_y
from telasto.library.canonical import combined_hash
from telasto.library.specs import AssemblySpec, MaterialSpec, Spec, SubsystemRef, SubsystemSpec, TemplateBase
from telasto.library.specs.common import ParameterDef, Quantity, check_parameter_value


class ResolutionError(ValueError):
    """A reference or a value that does not resolve; ``path`` names where (e.g. ``subsystems.track``)."""

    def __init__(self, path: str, reason: str) -> None:
        super().__init__(f"{path}: {reason}")
        self.path = path
        self.reason = reason


class MissingSpecError(ResolutionError):
    """A referenced spec (or revision) does not exist."""


@dataclass(frozen=True)
class StoredSpec:
    spec: Spec
    revision: int
    content_hash: str


class SpecSource(Protocol):
    def get(self, kind: str, name: str, revision: int | None = None) -> StoredSpec:
        """The spec of ``kind`` (templates, subsystems, ...) named ``name``; raise ``MissingSpecError``."""
        ...


@dataclass(frozen=True)
class ResolvedSubsystem:
    role: str
    name: str
    revision: int
    content_hash: str
    template: TemplateBase
    template_revision: int
    template_hash: str
    parameters: dict[str, float]
    hardpoints_mm: dict[str, tuple[float, float, float]]

    @property
    def kind(self) -> str:
        return self.template.kind()

    def points_mm(self, hardpoint: str) -> tuple[tuple[float, float, float], ...]:
        """The 3D point(s) of a hardpoint, mm: (left, right) for ``hpl_`` (mirrored y -> -y), else one."""
        point = self.hardpoints_mm[hardpoint]
        return (point, mirror_y(point)) if hardpoint.startswith("hpl_") else (point,)


@dataclass(frozen=True)
class ResolvedAssembly:
    name: str
    revision: int
    content_hash: str
    rig: str
    subsystems: dict[str, ResolvedSubsystem]
    test_rig: ResolvedSubsystem
    materials: dict[str, MaterialSpec] = field(default_factory=dict)
    resolved_hash: str = ""

    def of_kind(self, kind: str) -> ResolvedSubsystem:
        """The one subsystem built on a template of ``kind``; a clear error when there is none or several."""
        found = [sub for sub in self.subsystems.values() if sub.kind == kind]
        if len(found) != 1:
            raise ResolutionError("subsystems", f"needs exactly one {kind} subsystem, found {len(found)}")
        return found[0]


def resolve_subsystem(source: SpecSource, spec: SubsystemSpec, role: str = "subsystem") -> ResolvedSubsystem:
    """Apply a subsystem's values to its template (bounds, known names); raises ``ResolutionError``."""
    stored_template = source.get("templates", spec.based_on, spec.based_on_revision)
    template = cast(TemplateBase, stored_template.spec)
    if template.kind() != spec.template:
        raise ResolutionError(
            f"{role}.template",
            f"'{spec.template}' does not match template '{spec.based_on}' ({template.kind()})",
        )
    parameters = {name: definition.value for name, definition in template.parameters.items()}
    for name, quantity in spec.parameters.items():
        if name not in template.parameters:
            raise ResolutionError(f"{role}.parameters.{name}", f"not a parameter of template '{spec.based_on}'")
        try:
            check_parameter_value(template.parameters[name], quantity.value)
        except ValueError as exc:
            raise ResolutionError(f"{role}.parameters.{name}", str(exc)) from exc
        _check_range_bounds(template.parameters[name], quantity, f"{role}.parameters.{name}.range")
        parameters[name] = quantity.value
    hardpoints = {name: point.xyz_mm() for name, point in template.hardpoints.items()}
    for name, point in spec.hardpoints.items():
        if name not in template.hardpoints:
            raise ResolutionError(f"{role}.hardpoints.{name}", f"not a hardpoint of template '{spec.based_on}'")
        if name.startswith("hpl_") and point.y_mm > 0:
            raise ResolutionError(f"{role}.hardpoints.{name}.y_mm", f"a left point has y <= 0, got {point.y_mm}")
        hardpoints[name] = point.xyz_mm()
    return ResolvedSubsystem(
        role=role,
        name=spec.name,
        revision=0,
        content_hash="",
        template=template,
        template_revision=stored_template.revision,
        template_hash=stored_template.content_hash,
        parameters=parameters,
        hardpoints_mm=hardpoints,
    )


def _check_range_bounds(definition: ParameterDef, quantity: Quantity, path: str) -> None:
    """A subsystem value's range stays within its template parameter's bounds (e.g. no negative stiffness)."""
    for end in ("low", "high") if quantity.range is not None else ():
        try:
            check_parameter_value(definition, getattr(quantity.range, end), integral=False)
        except ValueError as exc:
            raise ResolutionError(f"{path}.{end}", str(exc)) from exc


def _resolve_ref(source: SpecSource, ref: SubsystemRef, role: str, path: str) -> ResolvedSubsystem:
    try:
        stored = source.get("subsystems", ref.name, ref.revision)
    except MissingSpecError as exc:
        raise ResolutionError(path, exc.reason) from exc
    resolved = resolve_subsystem(source, cast(SubsystemSpec, stored.spec), role=path)
    return ResolvedSubsystem(
        **{
            **resolved.__dict__,
            "role": role,
            "revision": stored.revision,
            "content_hash": stored.content_hash,
        }
    )


def check_mounts(subsystems: list[ResolvedSubsystem]) -> None:
    """Every input mount must meet exactly one equally named output of another subsystem."""
    outputs: dict[str, str] = {}
    for sub in subsystems:
        for name, mount in sub.template.mounts.items():
            if mount.direction == "output":
                if name in outputs:
                    raise ResolutionError(f"mounts.{name}", f"output given twice ({outputs[name]} and {sub.role})")
                outputs[name] = sub.role
    for sub in subsystems:
        for name, mount in sub.template.mounts.items():
            if mount.direction == "input" and outputs.get(name, sub.role) == sub.role:
                raise ResolutionError(
                    f"mounts.{name}", f"input mount of subsystem '{sub.role}' is not resolved by any output"
                )


def _materials(source: SpecSource, subsystems: list[ResolvedSubsystem]) -> dict[str, StoredSpec]:
    materials: dict[str, StoredSpec] = {}
    for sub in subsystems:
        for contact_name, contact in sub.template.contacts.items():
            if contact.material not in materials:
                path = f"subsystems.{sub.role}.contacts.{contact_name}.material"
                try:
                    materials[contact.material] = source.get("materials", contact.material)
                except MissingSpecError as exc:
                    raise ResolutionError(path, exc.reason) from exc
    return materials


def resolve_assembly(source: SpecSource, name: str, revision: int | None = None) -> ResolvedAssembly:
    """Resolve assembly ``name`` (latest revision unless given) with everything it references."""
    stored = source.get("assemblies", name, revision)
    assembly = cast(AssemblySpec, stored.spec)
    subsystems = {
        role: _resolve_ref(source, ref, role, f"subsystems.{role}") for role, ref in assembly.subsystems.items()
    }
    test_rig = _resolve_ref(source, assembly.test_rig, "test_rig", "test_rig")
    if test_rig.kind != "test_rig":
        raise ResolutionError("test_rig", f"'{test_rig.name}' is a {test_rig.kind} subsystem, not a test_rig")
    everything = [*subsystems.values(), test_rig]
    check_mounts(everything)
    materials = _materials(source, everything)
    hashes = [stored.content_hash]
    for sub in everything:
        hashes += [f"{sub.role}={sub.content_hash}", sub.template_hash]
    hashes += [f"{key}={materials[key].content_hash}" for key in sorted(materials)]
    return ResolvedAssembly(
        name=assembly.name,
        revision=stored.revision,
        content_hash=stored.content_hash,
        rig=str(getattr(test_rig.template, "rig")),  # noqa: B009 - a test_rig template has a rig
        subsystems=subsystems,
        test_rig=test_rig,
        materials={key: cast(MaterialSpec, value.spec) for key, value in materials.items()},
        resolved_hash=combined_hash(hashes),
    )
