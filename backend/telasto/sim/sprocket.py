"""Geometry of a drive sprocket that meshes with a belt of rigid pitches (docs/physics.md, "Drive").

A belt of segments of pitch p wrapped on an N-tooth sprocket is a regular N-gon: its joints lie on the
circumscribed circle p / (2 sin(pi/N)) (the *pitch radius*, where the wrap path runs), every chord spans
exactly the tooth angle 2 pi / N, and the belt advances N p per turn: its mean speed is omega N p / (2 pi)
(the *effective radius*, the thesis's 92 mm for 8 x 72.64 mm). Each tooth sits in the tooth hole in the
middle of a wrapped segment: a trapezoid in the sprocket's frame (metres, angles about +y of the telasto side
view = +Z of Exudyn's plane), its two flanks facing the hole's two edges. The hole's edges are rounded over
the belt's thickness: circles of radius t/2 whose inner extremes are the hole's ends, on the segment's axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from telasto.sim.tooth_kernel import polygon_gap
from telasto.sim_contract.rig import ToothProfile, Type1Rig

ROOT_DEPTH_FACTOR = 2.0  # the flanks start this many edge radii below the chord: deeper than any edge reaches


def chord_angle_rad(pitch_m: float, radius_m: float) -> float:
    """Angle one chord of ``pitch_m`` spans on a circle of ``radius_m`` (rad); nan if it cannot."""
    ratio = pitch_m / (2.0 * radius_m)
    return 2.0 * math.asin(ratio) if ratio <= 1.0 else math.nan


def hole_edge_offset_m(tooth_hole_m: float, thickness_m: float) -> float:
    """Distance along the segment axis from its centre to the centre of each rounded hole edge (m)."""
    return 0.5 * tooth_hole_m + 0.5 * thickness_m


def tooth_polygon(
    tooth: ToothProfile, radius_m: float, teeth: int, angle_rad: float, edge_radius_m: float
) -> np.ndarray:
    """The (4, 2) corners of the tooth centred at ``angle_rad`` in the sprocket frame, counter-clockwise:
    trailing root, leading root, leading tip, trailing tip. The flanks cross the chord of the wrapped segment
    (distance R cos(pi/N) from the centre) at +-thickness/2 and lean in by the flank angle towards the tip."""
    chord = radius_m * math.cos(math.pi / teeth)
    u = np.array([math.cos(angle_rad), math.sin(angle_rad)])
    v = np.array([-math.sin(angle_rad), math.cos(angle_rad)])  # the leading side (sprocket turning about +Z)
    slope = math.tan(tooth.flank_angle_rad)
    corners = []
    for rho, side in (
        (chord - ROOT_DEPTH_FACTOR * edge_radius_m, -1.0),
        (chord - ROOT_DEPTH_FACTOR * edge_radius_m, 1.0),
        (chord + tooth.height_m, 1.0),
        (chord + tooth.height_m, -1.0),
    ):
        half = 0.5 * tooth.thickness_m - (rho - chord) * slope
        corners.append(rho * u + side * half * v)
    return np.array(corners)


def tooth_polygons(
    tooth: ToothProfile, radius_m: float, teeth: int, phase_rad: float, edge_radius_m: float
) -> np.ndarray:
    """(teeth, 4, 2): every tooth, tooth i centred at ``phase_rad + 2 pi i / teeth``."""
    angles = phase_rad + 2 * math.pi * np.arange(teeth) / teeth
    return np.array([tooth_polygon(tooth, radius_m, teeth, float(a), edge_radius_m) for a in angles])


@dataclass(frozen=True)
class ToothMesh:
    """What the tooth kernel needs (``telasto.sim.tooth_kernel.tooth_forces``), in the sprocket's frame."""

    teeth: np.ndarray  # (N, 4, 2) tooth polygons
    edge: np.ndarray  # [edge offset, edge radius, nearest and farthest segment centre that can touch a tooth]
    law: np.ndarray  # [k, exponent, c_max, damping depth, mu] (tooth_kernel.T_*)


def tooth_mesh(rig: Type1Rig, phase_rad: float) -> ToothMesh:
    """The teeth of ``rig``'s sprocket (tooth 0 at ``phase_rad``) and the tooth-hole edges of its segments."""
    s, tooth, hole = rig.sprocket, rig.sprocket.tooth, rig.track.tooth_hole_m
    if tooth is None or hole is None:
        raise ValueError("tooth_mesh: the sprocket has no tooth profile or the track no tooth holes")
    r_edge = 0.5 * rig.track.thickness_m
    offset = hole_edge_offset_m(hole, rig.track.thickness_m)
    teeth = tooth_polygons(tooth, s.pitch_radius_m, s.teeth, phase_rad, r_edge)
    radii = np.linalg.norm(teeth, axis=2)
    reach = [max(float(radii.min()) - r_edge - offset, 0.0), float(radii.max()) + r_edge + offset]
    c = s.contact
    law = [c.stiffness_n_per_m, c.exponent, c.max_damping_ns_per_m, c.penetration_depth_m, c.mu_dynamic]
    return ToothMesh(teeth=teeth, edge=np.array([offset, r_edge, *reach]), law=np.array(law, dtype=float))


def tooth_clearance_m(rig: Type1Rig, joints: np.ndarray, phase_rad: float) -> float:
    """Smallest gap (m) between a tooth and a tooth-hole edge of the belt wrapped with ``joints`` (N, 2: x, z)
    at t = 0, the sprocket unturned (negative: a tooth cuts into a segment)."""
    mesh = tooth_mesh(rig, phase_rad)
    centre = np.asarray(rig.sprocket.center)
    nxt = np.roll(joints, -1, axis=0)
    mid, axis = 0.5 * (joints + nxt) - centre, nxt - joints
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    best = math.inf
    for sign in (-1.0, 1.0):
        for point in mid + sign * mesh.edge[0] * axis:
            for polygon in mesh.teeth:
                best = min(best, polygon_gap(float(point[0]), float(point[1]), polygon)[0] - mesh.edge[1])
    return best
