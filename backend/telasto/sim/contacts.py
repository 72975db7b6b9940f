"""Contacts of the type-1 model through Exudyn's GeneralContact (thesis 5.7-5.8).

Exudyn plane: telasto (x, z) -> Exudyn (X, Y); Z is the lateral direction (meshes are extruded along it).
Every segment carries one contact sphere at its front joint (radius = half the belt thickness). Wheels are
spheres of their radius, the sprocket a rim sphere plus one sphere per tooth on the pitch circle, the slide
rail a static triangle strip (straight sliding surface with curved front tip and rounded rear end) and the
rail clip guide a second strip under the lower run that keeps the track guided.

IMPACT (force k x^e, damping ramped to c_max over depth d) is mapped onto GeneralContact's linear law with
the same force at the depth d: k_lin = k d^(e-1), damping c_max. GeneralContact has one friction coefficient
per material pair, regularised below ``frictionProportionalZone``: the dynamic coefficient and the stiction
transition velocity are used (the static peak is not represented; see docs/physics.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from telasto.sim.engine import eii
from telasto.sim.wrapper import TrackWrap, joint_radius_m
from telasto.sim_contract.rig import ContactParams, Type1Rig

MAT_TRACK, MAT_SPROCKET, MAT_WHEEL, MAT_RAIL = 0, 1, 2, 3
TRACK_SPHERE_STIFFNESS_N_PER_M = 1e10  # in series with each holder's stiffness; holders are corrected for it
TIP_EXTRA_SWEEP_RAD = math.radians(25.0)
ARC_FACET_RAD = math.radians(6.0)


@dataclass(frozen=True)
class LinearContact:
    stiffness_n_per_m: float
    damping_ns_per_m: float


def linear_contact(params: ContactParams) -> LinearContact:
    """The GeneralContact (linear) equivalent of IMPACT parameters: same force at the damping depth."""
    k = params.stiffness_n_per_m * params.penetration_depth_m ** (params.exponent - 1.0)
    return LinearContact(k, params.max_damping_ns_per_m)


def holder_sphere_stiffness(k_pair: float) -> float:
    """Stiffness to give a holder sphere so that, in series with a track sphere, the pair has ``k_pair``."""
    if k_pair >= 0.5 * TRACK_SPHERE_STIFFNESS_N_PER_M:  # absurdly stiff: no correction possible or needed
        return k_pair
    return 1.0 / (1.0 / k_pair - 1.0 / TRACK_SPHERE_STIFFNESS_N_PER_M)


def friction_matrix(rig: Type1Rig) -> np.ndarray:
    mu = np.zeros((4, 4))
    pairs = {
        MAT_SPROCKET: rig.sprocket.contact.mu_dynamic,
        MAT_RAIL: rig.rail.contact.mu_dynamic,
        MAT_WHEEL: float(np.mean([w.contact.mu_dynamic for w in rig.wheels])),
    }
    for mat, value in pairs.items():
        mu[MAT_TRACK, mat] = mu[mat, MAT_TRACK] = value
    return mu


def _arc_points(piece: Any, radius: float, a0: float, a1: float) -> list[tuple[float, float]]:
    n = max(2, int(math.ceil(abs(a1 - a0) / ARC_FACET_RAD)) + 1)
    return [
        (piece.center[0] + radius * math.cos(a), piece.center[1] + radius * math.sin(a)) for a in np.linspace(a0, a1, n)
    ]


def rail_surface_polyline(wrap: TrackWrap, r_joint: float) -> list[tuple[float, float]]:
    """The rail's sliding surface in travel order: tip arc, straight run, rounded rear end (x_m, z_m)."""
    tip = next(p for p in wrap.path.pieces if p.is_arc and p.holder == "rail_front_tip")
    rear = next(p for p in wrap.path.pieces if p.is_arc and p.holder == "rail_rear_end")
    pts = _arc_points(tip, tip.radius_m - r_joint, tip.angle0_rad - TIP_EXTRA_SWEEP_RAD, tip.angle0_rad + tip.sweep_rad)
    pts += _arc_points(
        rear, rear.radius_m - r_joint, rear.angle0_rad, rear.angle0_rad + rear.sweep_rad + TIP_EXTRA_SWEEP_RAD
    )
    return pts


def guide_polyline(rig: Type1Rig, r_joint: float) -> list[tuple[float, float]]:
    """The clip guide under the lower run: the rail's straight run shifted out by a sphere + clearance."""
    (fx, fz), (rx, rz) = rig.rail.front, rig.rail.rear
    length = math.hypot(rx - fx, rz - fz)
    e = ((rx - fx) / length, (rz - fz) / length)
    outward = (e[1], -e[0])  # right of the rearward direction: out of the track loop
    shift = 2.0 * r_joint + rig.rail.guide_clearance_m
    return [
        (fx + shift * outward[0], fz + shift * outward[1]),
        (rx + shift * outward[0], rz + shift * outward[1]),
    ]


def strip_mesh(
    polyline: list[tuple[float, float]], half_width_m: float, facing_out: bool
) -> tuple[list[list[float]], list[list[int]]]:
    """Triangles of a polyline extruded along Exudyn Z; normals point right of travel if ``facing_out``."""
    points: list[list[float]] = []
    for x, z in polyline:
        points += [[x, z, -half_width_m], [x, z, half_width_m]]
    trigs: list[list[int]] = []
    for i in range(len(polyline) - 1):
        a_lo, a_hi, b_lo, b_hi = 2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3
        if facing_out:
            trigs += [[a_lo, b_lo, b_hi], [a_lo, b_hi, a_hi]]
        else:
            trigs += [[a_lo, b_hi, b_lo], [a_lo, a_hi, b_hi]]
    return points, trigs


def tooth_phase_rad(wrap: TrackWrap, rig: Type1Rig) -> float:
    """Angle of tooth 0 that keeps every tooth farthest from the joints wrapped on the sprocket at t = 0."""
    c = np.array(rig.sprocket.center)
    rel = wrap.joints[:: rig.track.drive_every] - c  # the joints that meet the teeth
    on_sprocket = np.abs(np.linalg.norm(rel, axis=1) - rig.sprocket.pitch_radius_m) < 1e-6
    angles = np.arctan2(rel[on_sprocket, 1], rel[on_sprocket, 0])
    if len(angles) == 0:
        return 0.0
    pitch = 2 * math.pi / rig.sprocket.teeth
    candidates = np.linspace(0.0, pitch, 361)
    teeth = candidates[:, None] + pitch * np.arange(rig.sprocket.teeth)[None, :]
    diff = np.angle(np.exp(1j * (teeth[:, :, None] - angles[None, None, :])))
    clearance = np.abs(diff).min(axis=(1, 2))
    return float(candidates[int(np.argmax(clearance))])


def check_tooth_clearance(wrap: TrackWrap, rig: Type1Rig, phase_rad: float) -> float:
    """Smallest gap (m) between a tooth sphere and a joint sphere at t = 0 (negative: overlap)."""
    s = rig.sprocket
    angles = phase_rad + 2 * math.pi * np.arange(s.teeth) / s.teeth
    teeth = np.column_stack(
        [s.center[0] + s.pitch_radius_m * np.cos(angles), s.center[1] + s.pitch_radius_m * np.sin(angles)]
    )
    dist = np.linalg.norm(teeth[:, None, :] - wrap.joints[None, :: rig.track.drive_every, :], axis=2)
    return float(dist.min() - s.knob_radius_m - joint_radius_m(rig))


def add_general_contact(
    mbs: Any,
    rig: Type1Rig,
    wrap: TrackWrap,
    ground: Any,
    seg_markers: list[tuple[Any, Any]],
    holder_markers: dict[str, Any],
    phase: float,
) -> Any:
    gc = mbs.AddGeneralContact()
    gc.verboseMode = 0
    gc.sphereSphereContact = True
    gc.SetFrictionPairings(friction_matrix(rig))
    gc.SetFrictionProportionalZone(rig.rail.contact.stiction_velocity_m_s)
    r_j = joint_radius_m(rig)
    for front, _ in seg_markers:
        gc.AddSphereWithMarker(
            front,
            radius=r_j,
            contactStiffness=TRACK_SPHERE_STIFFNESS_N_PER_M,
            contactDamping=0.0,
            frictionMaterialIndex=MAT_TRACK,
        )
    for wheel in rig.wheels:
        lin = linear_contact(wheel.contact)
        gc.AddSphereWithMarker(
            holder_markers[wheel.name],
            radius=wheel.radius_m,
            contactStiffness=holder_sphere_stiffness(lin.stiffness_n_per_m),
            contactDamping=lin.damping_ns_per_m,
            frictionMaterialIndex=MAT_WHEEL,
        )
    add_sprocket_spheres(mbs, gc, rig, holder_markers, phase, r_j)
    _add_rail_meshes(mbs, gc, rig, wrap, ground, r_j)
    lo = np.min(wrap.joints, axis=0) - 0.3
    hi = np.max(wrap.joints, axis=0) + 0.3
    gc.SetSearchTreeBox(pMin=[float(lo[0]), float(lo[1]), -0.1], pMax=[float(hi[0]), float(hi[1]), 0.1])
    gc.SetSearchTreeCellSize(numberOfCells=[24, 8, 1])
    return gc


def add_sprocket_spheres(mbs: Any, gc: Any, rig: Type1Rig, markers: dict[str, Any], phase: float, r_j: float) -> None:
    """The rim the belt rests on and one sphere per tooth (knob) on the pitch circle."""
    s = rig.sprocket
    lin = linear_contact(s.contact)
    k = holder_sphere_stiffness(lin.stiffness_n_per_m)
    gc.AddSphereWithMarker(
        markers["sprocket"],
        radius=s.pitch_radius_m - r_j,
        contactStiffness=k,
        contactDamping=lin.damping_ns_per_m,
        frictionMaterialIndex=MAT_SPROCKET,
    )
    body = mbs.GetMarker(markers["sprocket"])["bodyNumber"]
    for i in range(s.teeth):
        a = phase + 2 * math.pi * i / s.teeth
        tooth = mbs.AddMarker(
            eii.MarkerBodyRigid(
                bodyNumber=body,
                localPosition=[s.pitch_radius_m * math.cos(a), s.pitch_radius_m * math.sin(a), 0.0],
            )
        )
        gc.AddSphereWithMarker(
            tooth,
            radius=s.knob_radius_m,
            contactStiffness=k,
            contactDamping=lin.damping_ns_per_m,
            frictionMaterialIndex=MAT_SPROCKET,
        )


def _add_rail_meshes(mbs: Any, gc: Any, rig: Type1Rig, wrap: TrackWrap, ground: Any, r_j: float) -> None:
    lin = linear_contact(rig.rail.contact)
    k = holder_sphere_stiffness(lin.stiffness_n_per_m)
    ground_rigid = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
    half_width = 0.5 * rig.track.width_m
    for polyline, facing_out in (
        (rail_surface_polyline(wrap, r_j), True),
        (guide_polyline(rig, r_j), False),
    ):
        points, trigs = strip_mesh(polyline, half_width, facing_out)
        gc.AddTrianglesRigidBodyBased(
            rigidBodyMarkerIndex=ground_rigid,
            contactStiffness=k,
            contactDamping=lin.damping_ns_per_m,
            frictionMaterialIndex=MAT_RAIL,
            pointList=points,
            triangleList=trigs,
            staticTriangles=True,
        )
