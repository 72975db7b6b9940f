"""Resolved assembly -> ``telasto.sim_contract.rig.Type1Rig`` (SI, side-view x-z plane), and the seeded thesis rig.

The 3D template hardpoints (mm, ``telasto.frames``) are projected onto the x-z plane (y dropped). A wheel
part centred on a left (``hpl_``) hardpoint stands for a left/right pair: one ``Wheel`` with ``count=2``
and the mass, inertia and bearing torque of both. The support wheels are copies of one part at the hardpoints
of the template's layout for ``support_wheel_count`` wheels, each named after its hardpoint. The sprocket's
pitch and effective radii follow from its teeth and the track's pitch (``telasto.sim_contract.pitch``).
"""

from __future__ import annotations

import math
from typing import Literal, cast

from pydantic import ValidationError

from telasto.library.connection import segment_connection
from telasto.library.resolve import ResolutionError, ResolvedAssembly, ResolvedSubsystem, resolve_assembly
from telasto.library.seed_files import load_seed_library
from telasto.library.specs import MaterialSpec
from telasto.library.specs.templates import RearSuspensionTemplate, TrackTemplate
from telasto.sim_contract import pitch
from telasto.sim_contract.rig import (
    ContactParams,
    Point2,
    Rail,
    Sprocket,
    Tensioner,
    ToothProfile,
    Track,
    Type1Rig,
    VelocityController,
    Wheel,
)

THESIS_TYPE1_ASSEMBLY = "thesis-sled-type1"
# mm -> m by dividing by 1000: correctly rounded for the decimal mm values of the specs, unlike * 1e-3
MM_PER_M = 1000.0
WheelRole = Literal["front_wheel", "support_wheel", "arm_wheel", "rear_idler"]
# Which rear-suspension wheel part plays which role in the track wrap (the support wheels: support_wheels).
WHEEL_ROLES: dict[str, WheelRole] = {
    "f_wheel": "front_wheel",
    "supportwheel": "support_wheel",
    "r_armwheel": "arm_wheel",
    "r_wheel": "rear_idler",
}


def contact_params(material: MaterialSpec) -> ContactParams:
    impact = material.impact
    return ContactParams(
        stiffness_n_per_m=impact.stiffness_n_per_m.value,
        exponent=impact.exponent.value,
        max_damping_ns_per_m=impact.max_damping_ns_per_m.value,
        penetration_depth_m=impact.penetration_depth_mm.value / MM_PER_M,
        mu_static=material.mu_static.value,
        mu_dynamic=material.mu_dynamic.value,
        stiction_velocity_m_s=material.stiction_velocity_m_s.value,
        friction_velocity_m_s=material.friction_velocity_m_s.value,
    )


def _xz_m(sub: ResolvedSubsystem, hardpoint: str) -> Point2:
    if hardpoint not in sub.hardpoints_mm:
        raise ResolutionError(f"subsystems.{sub.role}.hardpoints.{hardpoint}", "missing")
    x_mm, _, z_mm = sub.hardpoints_mm[hardpoint]
    return (x_mm / MM_PER_M, z_mm / MM_PER_M)


def _track_contact(resolved: ResolvedAssembly, sub: ResolvedSubsystem, part: str) -> tuple[str, ContactParams]:
    """(material name, contact parameters) of the contact between ``part`` and the track."""
    for contact in sub.template.contacts.values():
        if contact.part_i == part and contact.part_j == "track":
            return contact.material, contact_params(resolved.materials[contact.material])
    raise ResolutionError(f"subsystems.{sub.role}.contacts", f"no contact between '{part}' and the track")


def _wheel_radius_m(sub: ResolvedSubsystem, part: str) -> float:
    for contact in sub.template.contacts.values():
        if contact.part_i == part and contact.part_j == "track" and contact.radius is not None:
            return sub.parameters[contact.radius] / MM_PER_M
    raise ResolutionError(f"subsystems.{sub.role}.contacts", f"wheel '{part}' has no contact radius parameter")


def wheel_positions(sub: ResolvedSubsystem, part_name: str) -> list[tuple[str, str]]:
    """(wheel name, centre hardpoint) of every wheel a part stands for: the support-wheel part once per
    hardpoint of the layout for ``support_wheel_count`` wheels (named after it), any other part once."""
    layout = cast(RearSuspensionTemplate, sub.template).support_wheels
    if layout is None or part_name != layout.part:
        return [(part_name, sub.template.parts[part_name].cm_at)]
    try:
        points = layout.layout(int(sub.parameters[layout.count]))
    except ValueError as exc:
        raise ResolutionError(f"subsystems.{sub.role}.parameters.{layout.count}", str(exc)) from exc
    return [(point.removeprefix("hpl_").removeprefix("hps_"), point) for point in points]


def _wheels(resolved: ResolvedAssembly, sub: ResolvedSubsystem) -> tuple[Wheel, ...]:
    wheels = []
    bearing_torque_nm = sub.parameters["wheel_bearing_torque_nm"]
    for part_name in (name for name in WHEEL_ROLES if name in sub.template.parts):
        part, role = sub.template.parts[part_name], WHEEL_ROLES[part_name]
        contact = _track_contact(resolved, sub, part_name)[1]
        for name, point in wheel_positions(sub, part_name):
            count = 2 if point.startswith("hpl_") else 1
            wheels.append(
                Wheel(
                    name=name,
                    role=role,
                    center=_xz_m(sub, point),
                    radius_m=_wheel_radius_m(sub, part_name),
                    count=count,
                    mass_kg=part.mass_kg * count,
                    inertia_kgm2=part.inertia.iyy_kgm2 * count,
                    bearing_torque_nm=bearing_torque_nm * count,
                    on_tensioner=role == "rear_idler",
                    contact=contact,
                )
            )
    return tuple(wheels)


def _sprocket(resolved: ResolvedAssembly, sub: ResolvedSubsystem, track: Track) -> Sprocket:
    """The sprocket; its pitch radius is where the joints of ``track`` lie on its teeth, not a parameter."""
    part = sub.template.parts["sprocket"]
    teeth = int(sub.parameters["teeth"])
    tooth = ToothProfile(
        thickness_m=sub.parameters["tooth_thickness_mm"] / MM_PER_M,
        height_m=sub.parameters["tooth_height_mm"] / MM_PER_M,
        flank_angle_rad=math.radians(sub.parameters["flank_angle_deg"]),
    )
    return Sprocket(
        center=_xz_m(sub, "hps_sprocket_loc_single"),
        pitch_radius_m=pitch.pitch_radius_m(track.pitch_m, teeth),
        teeth=teeth,
        mass_kg=part.mass_kg,
        inertia_kgm2=part.inertia.iyy_kgm2,
        tooth=tooth,
        contact=_track_contact(resolved, sub, "sprocket")[1],
    )


def _rail(resolved: ResolvedAssembly, sub: ResolvedSubsystem) -> Rail:
    material, contact = _track_contact(resolved, sub, "rails")
    return Rail(
        front=_xz_m(sub, "hps_rail_front"),
        rear=_xz_m(sub, "hps_rail_rear"),
        front_tip_radius_m=sub.parameters["rail_front_tip_radius_mm"] / MM_PER_M,
        material=material,
        contact=contact,
    )


def _tensioner(sub: ResolvedSubsystem) -> Tensioner:
    return Tensioner(
        stiffness_n_per_m=sub.parameters["tensioner_stiffness_n_per_m"],
        damping_ns_per_m=sub.parameters["tensioner_damping_ns_per_m"],
        travel_m=sub.parameters["tensioner_travel_mm"] / MM_PER_M,
        target_tension_n=sub.parameters["track_tension_n"],
    )


def _track(sub: ResolvedSubsystem) -> Track:
    template = cast(TrackTemplate, sub.template)
    segment = template.parts["segment"]
    return Track(
        n_segments=int(sub.parameters["n_segments"]),
        pitch_m=sub.parameters["pitch_mm"] / MM_PER_M,
        width_m=sub.parameters["width_mm"] / MM_PER_M,
        thickness_m=sub.parameters["thickness_mm"] / MM_PER_M,
        segment_mass_kg=segment.mass_kg,
        segment_inertia_kgm2=segment.inertia.iyy_kgm2,
        lug_height_m=sub.parameters["lug_height_mm"] / MM_PER_M,
        # thesis Attachment 2 4/19 lists the tooth width under the segment's "Tooth Hole": the hole's length
        tooth_hole_m=sub.parameters["tooth_width_mm"] / MM_PER_M if "tooth_width_mm" in sub.parameters else None,
        connection=segment_connection(template.segment_connection, sub.parameters),
    )


def _controller(motor: ResolvedSubsystem, sprocket: Sprocket, track: Track) -> VelocityController:
    values = motor.parameters
    return VelocityController(
        p_gain_nm_per_rad_s=values["p_gain_nm_per_rad_s"],
        i_gain_nm_per_rad=values["i_gain_nm_per_rad"],
        cutoff_frequency_hz=values["cutoff_frequency_hz"],
        max_power_w=values["max_power_w"],
        max_engine_torque_nm=values["max_engine_torque_nm"],
        max_brake_torque_nm=values["max_brake_torque_nm"],
        # thesis 5.9: the effective radius of the track around the sprocket: a meshing belt advances N p per
        # turn, N p / (2 pi) = 92.5 mm for 8 x 72.64 mm, the thesis's "92 mm" (thesis 7), not the pitch radius
        effective_radius_m=pitch.effective_radius_m(track.pitch_m, sprocket.teeth),
        rev_limiter_rad_s=values["rev_limiter_rad_s"],
        initial_step=True,
        step_start_s=values["step_start_s"],
        step_end_s=values["step_end_s"],
    )


def rig_from_resolved(resolved: ResolvedAssembly) -> Type1Rig:
    """The planar type-1 rig of a resolved type-1 assembly; raises ``ResolutionError`` for other rigs."""
    if resolved.rig != "type1":
        raise ResolutionError("test_rig", f"assembly '{resolved.name}' uses a {resolved.rig} rig, not type1")
    suspension = resolved.of_kind("rear_suspension")
    track = _track(resolved.of_kind("track"))
    try:  # the rig checks its teeth against the track's tooth holes
        sprocket = _sprocket(resolved, resolved.of_kind("drive_sprocket"), track)
        return Type1Rig(
            assembly_name=resolved.name,
            assembly_hash=resolved.resolved_hash,
            sprocket=sprocket,
            wheels=_wheels(resolved, suspension),
            rail=_rail(resolved, suspension),
            tensioner=_tensioner(suspension),
            track=track,
            controller=_controller(resolved.of_kind("motor"), sprocket, track),
        )
    except ValidationError as exc:
        first = exc.errors()[0]
        raise ResolutionError("subsystems.sprocket", str(first["msg"]).removeprefix("Value error, ")) from exc


def thesis_type1_rig() -> Type1Rig:
    """The seeded thesis sled on the type-1 rig, straight from the packaged seed files (no database)."""
    return rig_from_resolved(resolve_assembly(load_seed_library(), THESIS_TYPE1_ASSEMBLY))
