"""Track wrapper (thesis 5.4): the wrap path around the track holders, segment placement and tensioning.

Frame: the telasto side view (``telasto.frames``), x rearward, z up, metres. The path is the line of the
segment joints: it runs around the sprocket on its pitch circle and around the wheels and slide rail at one
joint radius (half the belt thickness) outside their surfaces. It is traversed counter-clockwise in the (x
right, z up) view, i.e. the lower run moves rearward (+x) as for a positive sprocket speed.

The path is the boundary of the convex hull of the holder discs (the rail contributes a disc for its curved
front tip and a small disc for its rear end), made of tangent lines and arcs. Segments are placed by walking
chords of the stretched pitch along the path; the tensioner moves the rear idler along the rail direction
until the chain of N chords closes exactly."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from telasto.sim.wrap_path import (
    Holder,
    PathPiece,
    WrapError,
    WrapPath,
    hull_path,
    place_joints,
    segment_poses_from_joints,
)
from telasto.sim_contract.rig import Type1Rig

__all__ = [
    "Holder",
    "PathPiece",
    "TrackWrap",
    "WrapError",
    "WrapPath",
    "hull_path",
    "place_joints",
    "wrap_track",
]

RAIL_REAR_END_RADIUS_M = 0.005  # the rail's rear end is rounded (the rig gives only the front tip radius)


@dataclass(frozen=True)
class TrackWrap:
    """The wrapped track: joints (N, 2), segment poses (N, 3: x_m, z_m, angle_rad) and the tensioner state."""

    path: WrapPath
    joints: np.ndarray
    segment_poses: np.ndarray
    stretched_pitch_m: float
    static_stretch_m: float
    tension_n: float
    idler_offset_m: float
    idler_center: tuple[float, float]
    idler_preload_n: float
    holders: tuple[Holder, ...]


def joint_radius_m(rig: Type1Rig) -> float:
    """Radius of the contact sphere at each segment joint: half the belt thickness (m)."""
    return 0.5 * rig.track.thickness_m


def static_stretch_m(poly_n: tuple[float, ...], tension_n: float) -> float:
    """Stretch u (m) of one segment connection with F(u) = sum k_i u^i = tension (Newton, then bisection)."""

    def force(u: float) -> float:
        return sum(k * u ** (i + 1) for i, k in enumerate(poly_n))

    if tension_n <= 0:
        return 0.0
    lo, hi = 0.0, tension_n / max(poly_n[0], 1.0)
    while force(hi) < tension_n:
        hi *= 2.0
        if hi > 0.05:
            raise WrapError("the connection stiffness cannot carry the target tension", hi * 1e3)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if force(mid) < tension_n else (lo, mid)
    return 0.5 * (lo + hi)


def rig_holders(rig: Type1Rig, idler_offset_m: float) -> list[Holder]:
    """The holder discs of the path: sprocket pitch circle, wheels (rear idler shifted), rail tips."""
    r_j = joint_radius_m(rig)
    e = rail_direction(rig)
    holders = [Holder("sprocket", rig.sprocket.center, rig.sprocket.pitch_radius_m)]
    for wheel in rig.wheels:
        cx, cz = wheel.center
        if wheel.on_tensioner:
            cx, cz = cx + idler_offset_m * e[0], cz + idler_offset_m * e[1]
        holders.append(Holder(wheel.name, (cx, cz), wheel.radius_m + r_j))
    inward = (-e[1], e[0])  # left of the rearward rail direction: into the track loop
    tip = rig.rail.front_tip_radius_m
    front = (rig.rail.front[0] + tip * inward[0], rig.rail.front[1] + tip * inward[1])
    rear_r = RAIL_REAR_END_RADIUS_M
    rear = (rig.rail.rear[0] + rear_r * inward[0], rig.rail.rear[1] + rear_r * inward[1])
    holders.append(Holder("rail_front_tip", front, tip + r_j))
    holders.append(Holder("rail_rear_end", rear, rear_r + r_j))
    return holders


def rail_direction(rig: Type1Rig) -> tuple[float, float]:
    """Unit vector from the rail's front to its rear end (the tensioner's travel direction)."""
    dx, dz = rig.rail.rear[0] - rig.rail.front[0], rig.rail.rear[1] - rig.rail.front[1]
    norm = math.hypot(dx, dz)
    return (dx / norm, dz / norm)


def check_overlaps(rig: Type1Rig) -> None:
    """Raise WrapError when two wheels (or a wheel and the sprocket) overlap."""
    discs = [("sprocket", rig.sprocket.center, rig.sprocket.pitch_radius_m)]
    discs += [(w.name, w.center, w.radius_m) for w in rig.wheels]
    for i, (name_a, ca, ra) in enumerate(discs):
        for name_b, cb, rb in discs[i + 1 :]:
            overlap = ra + rb - math.hypot(cb[0] - ca[0], cb[1] - ca[1])
            if overlap > 0:
                raise WrapError(f"holders {name_a} and {name_b} overlap", overlap * 1e3)


def check_support_wheels(rig: Type1Rig) -> None:
    """Raise WrapError when a support wheel does not fit the rail: its axle outside the rail's straight span,
    or its bottom pressing the belt below the rail's sliding surface by more than the clips' play (the guide
    clearance), which would lift the clips off the rail and kink the lower run around the wheel."""
    e = rail_direction(rig)
    inward = (-e[1], e[0])
    span = math.hypot(rig.rail.rear[0] - rig.rail.front[0], rig.rail.rear[1] - rig.rail.front[1])
    for wheel in (w for w in rig.wheels if w.role == "support_wheel"):
        rel = (wheel.center[0] - rig.rail.front[0], wheel.center[1] - rig.rail.front[1])
        along = rel[0] * e[0] + rel[1] * e[1]
        if along < 0.0 or along > span:
            outside = -along if along < 0.0 else along - span
            raise WrapError(f"support wheel {wheel.name} lies beyond the rail's straight span", outside * 1e3)
        height = rel[0] * inward[0] + rel[1] * inward[1] - wheel.radius_m  # wheel bottom above the surface
        if height < -rig.rail.guide_clearance_m:
            raise WrapError(
                f"support wheel {wheel.name} presses the belt below the rail by more than the clips' "
                f"{rig.rail.guide_clearance_m * 1e3:.0f} mm play",
                (-height - rig.rail.guide_clearance_m) * 1e3,
            )


def _gap_at(rig: Type1Rig, offset: float, pitch: float) -> float:
    return place_joints(hull_path(rig_holders(rig, offset)), rig.track.n_segments, pitch)[1]


def solve_idler_offset(rig: Type1Rig, pitch: float) -> float:
    """Tensioner offset (m, along the rail direction) at which N chords of ``pitch`` close the loop."""
    travel = rig.tensioner.travel_m
    lo, hi = -travel, travel
    g_lo, g_hi = _gap_at(rig, lo, pitch), _gap_at(rig, hi, pitch)
    if g_lo < 0:  # the chords fall short of closing even on the shortest path
        raise WrapError("the track is too short for the tensioner travel", -g_lo * 1e3)
    if g_hi > 0:  # the chords overshoot even the longest path
        raise WrapError("the track is too long for the tensioner travel", g_hi * 1e3)
    # secant steps (the gap is nearly linear in the offset), kept inside the bracket, else bisection
    (x0, g0), (x1, g1) = (lo, g_lo), (hi, g_hi)
    for _ in range(60):
        x = x1 - g1 * (x1 - x0) / (g1 - g0) if g1 != g0 else 0.5 * (lo + hi)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        g = _gap_at(rig, x, pitch)
        if abs(g) < 1e-11 or hi - lo < 1e-12:
            return x
        lo, g_lo, hi, g_hi = (x, g, hi, g_hi) if g > 0 else (lo, g_lo, x, g)
        (x0, g0), (x1, g1) = (x1, g1), (x, g)
    return x


def _idler_preload(path: WrapPath, idler_name: str, tension_n: float, e: tuple[float, float]) -> float:
    """Spring force (N, along +rail direction) balancing the two track spans pulling on the idler."""
    arc = next(p for p in path.pieces if p.is_arc and p.holder == idler_name)
    u_in = np.array([-math.sin(arc.angle0_rad), math.cos(arc.angle0_rad)])
    a_out = arc.angle0_rad + arc.sweep_rad
    u_out = np.array([-math.sin(a_out), math.cos(a_out)])
    return float(-tension_n * (u_out - u_in) @ np.array(e))


def wrap_track(rig: Type1Rig) -> TrackWrap:
    """Wrap the rig's track at its target tension; raises WrapError when that is impossible."""
    check_overlaps(rig)
    check_support_wheels(rig)
    tension = rig.tensioner.target_tension_n
    stretch = static_stretch_m(rig.track.connection.longitudinal_poly_n, tension)
    pitch = rig.track.pitch_m + stretch
    offset = solve_idler_offset(rig, pitch)
    holders = rig_holders(rig, offset)
    path = hull_path(holders)
    joints, _ = place_joints(path, rig.track.n_segments, pitch)
    e = rail_direction(rig)
    idler = next((w for w in rig.wheels if w.on_tensioner), None)
    idler_center = (0.0, 0.0) if idler is None else next(h.center for h in holders if h.name == idler.name)
    preload = 0.0 if idler is None else _idler_preload(path, idler.name, tension, e)
    return TrackWrap(
        path=path,
        joints=joints,
        segment_poses=segment_poses_from_joints(joints),
        stretched_pitch_m=pitch,
        static_stretch_m=stretch,
        tension_n=tension,
        idler_offset_m=offset,
        idler_center=idler_center,
        idler_preload_n=preload,
        holders=tuple(holders),
    )
