"""Resolved type-2/-3 assembly -> ``telasto.sim_contract.vehicle_rig.VehicleRig`` (SI, side-view x-z plane).

The 3D template hardpoints (mm, ``telasto.frames``) are projected onto the x-z plane (y dropped); the rear
linkage parts become planar bodies, its revolute joints and force elements keep their hardpoints. The front
double wishbones are reduced to a wheel rate from the shock's 3D motion ratio. Errors are
``ResolutionError``s naming the spec field.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any, cast

import numpy as np

from telasto.library.resolve import (
    ResolutionError,
    ResolvedAssembly,
    ResolvedSubsystem,
    SpecSource,
    resolve_assembly,
    resolve_subsystem,
)
from telasto.library.seed_files import load_seed_library
from telasto.library.specs import MaterialSpec
from telasto.library.to_rig import MM_PER_M, WHEEL_ROLES, contact_params, rig_from_resolved, wheel_positions
from telasto.library.vehicle_parts import belly, coincide, param, stops, travel_stops, xyz, xz
from telasto.sim_contract.rig import ContactParams
from telasto.sim_contract.vehicle_rig import (
    CHASSIS,
    Aero,
    FrontSuspension,
    HardRoad,
    Launch,
    LinkForce,
    PlanarBody,
    RevoluteJoint,
    SoftSoil,
    VehicleRig,
)
from telasto.terra.soil import TerraInputError
from telasto.terra.soils import resolve_soil

LUMPED_INTO_RAILS = ("tensioner", "r_axle")  # carried by the rails; their slide is the Type1Rig tensioner
FRONT_SHOCK_DELTA_RAD = 1e-4  # small lower-arm rotation for the shock's motion ratio
SNOW_UNIT_WEIGHT_N_M3 = 0.0  # the soil library gives no snow density (Terzaghi's weight term left out)


def _chassis(sub: ResolvedSubsystem) -> PlanarBody:
    """All chassis parts (body, driver) lumped into one rigid body: total mass, combined cm and inertia."""
    parts = list(sub.template.parts.values())
    if not parts:
        raise ResolutionError(f"subsystems.{sub.role}.parts", "a chassis needs at least one part")
    mass = sum(p.mass_kg for p in parts)
    cms = np.array([xz(sub, p.cm_at) for p in parts])
    masses = np.array([p.mass_kg for p in parts])
    cm = masses @ cms / mass
    inertia = sum(p.inertia.iyy_kgm2 for p in parts) + float(masses @ np.sum((cms - cm) ** 2, axis=1))
    return PlanarBody(name=CHASSIS, cm=(float(cm[0]), float(cm[1])), mass_kg=mass, inertia_kgm2=inertia)


def _linkage(sub: ResolvedSubsystem) -> tuple[PlanarBody, ...]:
    """The rear-suspension parts that are not wheels; tensioner and rear axle are lumped into the rails."""
    parts = sub.template.parts
    if "rails" not in parts:
        raise ResolutionError(f"subsystems.{sub.role}.parts.rails", "missing")
    extra = sum(parts[n].mass_kg for n in LUMPED_INTO_RAILS if n in parts)
    bodies = []
    for name, part in parts.items():
        if name in WHEEL_ROLES or name in LUMPED_INTO_RAILS:
            continue
        mass = part.mass_kg + (extra if name == "rails" else 0.0)
        bodies.append(PlanarBody(name=name, cm=xz(sub, part.cm_at), mass_kg=mass, inertia_kgm2=part.inertia.iyy_kgm2))
    return tuple(bodies)


def _joints_and_wheels(
    sub: ResolvedSubsystem, bodies: set[str]
) -> tuple[tuple[RevoluteJoint, ...], tuple[tuple[str, str], ...]]:
    joints, wheels = [], []
    for name, joint in sub.template.joints.items():
        i, j = joint.part_i, joint.part_j
        if joint.type != "revolute":
            continue  # tensioner slide and fixed rear axle: the Type1Rig tensioner on the rails
        if i in WHEEL_ROLES:
            body = "rails" if j in LUMPED_INTO_RAILS else j
            wheels += [(name, body) for name, _ in wheel_positions(sub, i)]  # the support wheels: one per position
        elif i in bodies and j in bodies:
            joints.append(RevoluteJoint(name=name, body_i=i, body_j=j, at=xz(sub, joint.at)))
        else:
            raise ResolutionError(f"subsystems.{sub.role}.joints.{name}", f"joins unknown parts {i}, {j}")
    return tuple(joints), tuple(wheels)


def _forces(sub: ResolvedSubsystem, bodies: set[str]) -> tuple[LinkForce, ...]:
    """Spring-dampers of the linkage and limiter straps (bump stops with a free length)."""
    forces = []
    for name, el in sub.template.force_elements.items():
        where = f"subsystems.{sub.role}.force_elements.{name}"
        if el.part_i not in bodies or el.part_j not in bodies or el.j_at is None:
            continue  # the tensioner spring is the Type1Rig tensioner
        if el.type == "bump_stop" and (el.free_length is None or coincide(sub, el.i_at, el.j_at)):
            continue  # a compression stop (vehicle_parts.stops); without a clearance no stop (docs/vehicle.md)
        if el.free_length is None:
            raise ResolutionError(where, "a spring-damper needs a free_length parameter")
        forces.append(
            LinkForce(
                name=name,
                kind="strap" if el.type == "bump_stop" else "spring_damper",
                body_i=el.part_i,
                body_j=el.part_j,
                i_at=xz(sub, el.i_at),
                j_at=xz(sub, el.j_at),
                stiffness_n_per_m=param(sub, el.stiffness),
                damping_ns_per_m=0.0 if el.damping is None else param(sub, el.damping),
                free_length_m=param(sub, el.free_length) / MM_PER_M,
            )
        )
    return tuple(forces)


def hard_road_contact(material: MaterialSpec) -> ContactParams:
    """Road contact as the linear law the model uses: k = the .spf stiffness read as force/length.

    Why: GeneralContact is linear. The .spf's own comment gives the stiffness as 2E+02 N/mm = 2E+05 N/m; with
    the file's exponent 2 in mm, Adams' IMPACT force at the 1 mm penetration is the same 200 N (docs/vehicle.md).
    """
    base = contact_params(material)
    return base.model_copy(update={"exponent": 1.0})


def motion_ratio(sub: ResolvedSubsystem) -> float:
    """Shock length change per vertical travel of the outer lower ball joint (3D, small rotation)."""
    a = xyz(sub, "hpl_lower_arm_front_loc")
    axis = xyz(sub, "hpl_lower_arm_rear_loc") - a
    axis /= np.linalg.norm(axis)
    low, up, out = (xyz(sub, n) for n in ("hpl_shock_low_loc", "hpl_shock_up_loc", "hpl_lower_arm_out_loc"))
    v_low = np.cross(axis, low - a)
    v_out = np.cross(axis, out - a)
    direction = (low - up) / np.linalg.norm(low - up)
    ratio = float(v_low @ direction) / float(v_out[2])
    if not math.isfinite(ratio) or abs(ratio) < 1e-3:
        raise ResolutionError(f"subsystems.{sub.role}.hardpoints", "the shock does not move with the wheel")
    return abs(ratio)


def _front(resolved: ResolvedAssembly, sub: ResolvedSubsystem, skis: bool) -> FrontSuspension:
    parts = sub.template.parts
    ratio = motion_ratio(sub)
    k, c = param(sub, "shock_stiffness_n_per_m"), param(sub, "shock_damping_ns_per_m")
    length = float(np.linalg.norm(xyz(sub, "hpl_shock_low_loc") - xyz(sub, "hpl_shock_up_loc")))
    preload = k * max(param(sub, "shock_free_length_mm") / MM_PER_M - length, 0.0) * ratio
    unsprung = sum(parts[n].mass_kg for n in ("skileg", "ski_wheel")) + 0.5 * sum(
        parts[n].mass_kg for n in ("lower_arm", "upper_arm")
    )
    contact = next((ct for ct in sub.template.contacts.values() if ct.part_j == "terrain"), None)
    if contact is None:
        raise ResolutionError(f"subsystems.{sub.role}.contacts", "no contact of the skis/wheels with the terrain")
    return FrontSuspension(
        kind="skis" if skis else "wheels",
        center=xz(sub, "hpl_ski_bushing_line_loc"),
        radius_m=param(sub, "ski_wheel_radius_mm") / MM_PER_M,
        mass_kg=2 * unsprung,
        inertia_kgm2=2 * parts["ski_wheel"].inertia.iyy_kgm2,
        wheel_rate_n_per_m=2 * k * ratio**2,
        damping_ns_per_m=2 * c * ratio**2,
        preload_n=2 * preload,
        ski_length_m=param(sub, "ski_contact_length_mm") / MM_PER_M,
        ski_width_m=param(sub, "ski_width_mm") / MM_PER_M,
        contact=hard_road_contact(resolved.materials[contact.material]),
        **travel_stops(sub),
    )


def _terrain(resolved: ResolvedAssembly, sub: ResolvedSubsystem) -> HardRoad | SoftSoil:
    surface = str(getattr(sub.template, "surface"))  # noqa: B009 - a terrain template has a surface
    z = xz(sub, "hps_road_origin")[1]
    if surface == "hard_road":
        contact = next(iter(sub.template.contacts.values()), None)
        if contact is None or contact.material not in resolved.materials:
            raise ResolutionError(f"subsystems.{sub.role}.contacts", "a hard road needs a road-track material")
        return HardRoad(surface_z_m=z, contact=hard_road_contact(resolved.materials[contact.material]))
    name = getattr(sub.template, "soil", None)
    if name is None:
        raise ResolutionError(f"subsystems.{sub.role}.soil", "a soft-soil terrain names a library soil")
    try:
        soil = resolve_soil(str(name))
    except TerraInputError as exc:
        raise ResolutionError(f"subsystems.{sub.role}.soil", exc.reason) from exc
    return SoftSoil(
        surface_z_m=z,
        soil_name=str(name),
        soil=soil,
        unit_weight_n_m3=SNOW_UNIT_WEIGHT_N_M3,
        rebound_m=param(sub, "rebound_mm") / MM_PER_M,
        ski_friction_coefficient=sub.parameters.get("ski_friction_coefficient", 0.0),
    )


def aero(chassis: ResolvedSubsystem, terrain: ResolvedSubsystem) -> Aero | None:
    """Aerodynamic drag from the chassis' drag coefficient and frontal area in the terrain's air; none when the
    chassis gives neither (an older chassis template)."""
    given = [n for n in ("drag_coefficient", "frontal_area_m2") if n in chassis.parameters]
    if not given:
        return None
    return Aero(
        drag_coefficient=param(chassis, "drag_coefficient"),
        frontal_area_m2=param(chassis, "frontal_area_m2"),
        air_density_kg_m3=param(terrain, "air_density_kg_m3"),
    )


def wet_rail(rig: VehicleRig, resolved: ResolvedAssembly, terrain: ResolvedSubsystem) -> VehicleRig:
    """The track system with the rail's friction pair of a terrain on which the rails run wet (its contact
    of ``track_holders`` with the track); unchanged for a terrain without one (a dry hard road)."""
    contact = next(
        (c for c in terrain.template.contacts.values() if c.part_i == "track_holders" and c.part_j == "track"),
        None,
    )
    if contact is None:
        return rig
    if contact.material not in resolved.materials:
        raise ResolutionError(f"subsystems.{terrain.role}.contacts", f"unknown material '{contact.material}'")
    ts = rig.track_system
    rail = ts.rail.model_copy(
        update={"material": contact.material, "contact": contact_params(resolved.materials[contact.material])}
    )
    return rig.model_copy(update={"track_system": ts.model_copy(update={"rail": rail})})


def launch(test_rig: ResolvedSubsystem) -> Launch:
    """The launch and window of the test rig's template (defaults of ``Launch`` for a rig without them)."""
    p, default = test_rig.parameters, Launch()
    return Launch(
        peak_acceleration_m_s2=p.get("launch_peak_acceleration_m_s2", default.peak_acceleration_m_s2),
        hold_s=p.get("launch_hold_s", default.hold_s),
        window_length_s=p.get("window_length_s", default.window_length_s),
        drive_damping_ratio=p.get("drive_damping_ratio", default.drive_damping_ratio),
    )


def vehicle_from_resolved(resolved: ResolvedAssembly, towing_force_n: float = 0.0) -> VehicleRig:
    """The full vehicle of a resolved type-2/-3 assembly; the terrain's surface decides type 2 or 3."""
    if resolved.rig not in ("type2", "type3"):
        raise ResolutionError("test_rig", f"assembly '{resolved.name}' uses a {resolved.rig} rig, not type2/3")
    for kind in ("chassis", "front_suspension", "terrain"):
        if not any(s.kind == kind for s in resolved.subsystems.values()):
            raise ResolutionError(f"subsystems.{kind}", f"a {resolved.rig} assembly needs a {kind} subsystem")
    rear = resolved.of_kind("rear_suspension")
    linkage = _linkage(rear)
    names = {CHASSIS} | {b.name for b in linkage}
    joints, wheels = _joints_and_wheels(rear, names)
    terrain_sub = resolved.of_kind("terrain")
    terrain = _terrain(resolved, terrain_sub)
    chassis = resolved.of_kind("chassis")
    rig = VehicleRig(
        kind="type2" if terrain.kind == "hard_road" else "type3",
        assembly_name=resolved.name,
        assembly_hash=resolved.resolved_hash,
        track_system=rig_from_resolved(replace(resolved, rig="type1")),
        chassis=_chassis(chassis),
        belly=belly(chassis),
        linkage=linkage,
        joints=joints,
        forces=_forces(rear, names),
        stops=stops(rear, names),
        wheel_bodies=wheels,
        rail_body="rails",
        front=_front(resolved, resolved.of_kind("front_suspension"), skis=terrain.kind == "soft_soil"),
        terrain=terrain,
        aero=aero(chassis, terrain_sub),
        launch=launch(resolved.test_rig),
        towing_force_n=towing_force_n,
    )
    return wet_rail(rig, resolved, terrain_sub)


def seed_vehicle_rig(
    assembly: str = "thesis-sled", terrain: str | None = None, towing_force_n: float = 0.0
) -> VehicleRig:
    """A seeded full-vehicle assembly straight from the packaged seed files (no database)."""
    source = load_seed_library()
    rig = vehicle_from_resolved(resolve_assembly(source, assembly), towing_force_n)
    return rig if terrain is None else vehicle_with_terrain(rig, source, terrain)


def vehicle_with_terrain(rig: VehicleRig, source: SpecSource, terrain_name: str) -> VehicleRig:
    """``rig`` on the terrain subsystem ``terrain_name`` of ``source`` (``--terrain``): type 2 or 3 follows it."""
    try:
        stored = source.get("subsystems", terrain_name)
    except ResolutionError as exc:
        raise ResolutionError("terrain", exc.reason) from exc
    sub = resolve_subsystem(source, cast(Any, stored.spec), role="terrain")
    if sub.kind != "terrain":
        raise ResolutionError("terrain", f"'{terrain_name}' is a {sub.kind} subsystem, not a terrain")
    materials = {
        c.material: cast(MaterialSpec, source.get("materials", c.material).spec) for c in sub.template.contacts.values()
    }
    shell = ResolvedAssembly(
        name=rig.assembly_name,
        revision=0,
        content_hash="",
        rig=rig.kind,
        subsystems={},
        test_rig=sub,
        materials=materials,
    )
    terrain = _terrain(shell, sub)
    soft = terrain.kind == "soft_soil"
    air = (
        None if rig.aero is None else rig.aero.model_copy(update={"air_density_kg_m3": param(sub, "air_density_kg_m3")})
    )
    placed = rig.model_copy(
        update={
            "terrain": terrain,
            "kind": "type3" if soft else "type2",
            "front": rig.front.model_copy(update={"kind": "skis" if soft else "wheels"}),
            "aero": air,
        }
    )
    return wet_rail(placed, shell, sub)


def road_from_file(rig: VehicleRig, path: str) -> VehicleRig:
    """``rig`` on the Adams road ``.rdf`` at ``path`` (its OFFSET applied), keeping the road contact values.

    The road is cut along the vehicle's centre plane: z(x) is the highest node at each x (a 2D profile of the
    triangulated road; lateral variation is not seen by the planar model). Raises ``TeimOrbitError`` (a
    ``ValueError`` naming the line) when the file does not parse, ``ResolutionError`` when it is no road.
    """
    from telasto.terra.adams_files import load_road

    if not isinstance(rig.terrain, HardRoad):
        raise ResolutionError("terrain", "a road file needs a hard-road terrain (type 2)")
    road = load_road(path)
    xs = sorted({round(x, 9) for x, _, _ in road.nodes_m})
    if len(xs) < 2:
        raise ResolutionError("road_file", f"{path}: the road's nodes span no length along x")
    ox, _, oz = road.offset_m
    profile = tuple((x + ox, max(z for nx, _, z in road.nodes_m if round(nx, 9) == x) + oz) for x in xs)
    terrain = rig.terrain.model_copy(update={"profile": profile, "surface_z_m": profile[0][1]})
    return rig.model_copy(update={"terrain": terrain})
