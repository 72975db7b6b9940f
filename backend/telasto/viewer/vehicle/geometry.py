"""Pure geometry of the full-vehicle view (types 2 and 3): the bodies' drawings in their own frames, poses.

Telasto frame, metres (x rearward, y right, z up). A body's drawing is in its local frame: a nominal (design)
point p sits at ``p - reference`` where the reference is the point the simulation records the body's pose at
(its centre of mass; wheels and the sprocket: the axle; the front: the ski/wheel centre). A body pose
``(x_m, z_m, angle_rad)`` puts that frame at (x, 0, z), turned by the angle from +x towards +z
(``geometry.side_view_wxyz``). The planar model has no lateral positions: they are drawn (constants below).
Nothing here imports viser.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from telasto.sim.wrapper import TrackWrap
from telasto.sim_contract.vehicle_rig import CHASSIS, VehicleRig
from telasto.viewer import geometry
from telasto.viewer.geometry import FloatArray, Mesh

LINK_Y_M = 0.17  # drawn lateral position of the rear linkage bars (both sides), outside the wheels
LINK_SECTION_M = 0.018
FRONT_HALF_TRACK_M = 0.45  # drawn: the planar model lumps the two skis/wheels into one
FRONT_WHEEL_WIDTH_M = 0.12
SPINDLE_M = 0.3  # drawn length of the front spindle (the slider along the chassis z axis)
SKI_THICKNESS_M = 0.012
CHASSIS_PAD_M = 0.05
Color = tuple[int, int, int]

HOOD_RED = (196, 58, 48)
STEEL = (150, 156, 166)
ARM_BLUE = (70, 130, 200)
WHEEL_GREY = (62, 66, 74)
SPOKE = (190, 190, 196)
RAIL_WHITE = (226, 222, 205)
SKI_BLACK = (40, 42, 48)


@dataclass(frozen=True)
class Part:
    """One mesh of a body's drawing, in the body's local frame; ``opacity`` None is opaque."""

    name: str
    mesh: Mesh
    color: Color
    opacity: float | None = None


@dataclass(frozen=True)
class BodyDrawing:
    """A body: its scene path, its nominal reference point and its parts.

    ``angle_of`` names the body whose angle the drawing takes (default its own): the ski turns with the
    chassis, not with the freely spinning front body the model carries it on."""

    name: str
    path: str
    reference: tuple[float, float]
    parts: tuple[Part, ...]
    angle_of: str = ""


def bar_mesh(a: FloatArray, b: FloatArray, width: float, height: float) -> Mesh:
    """A bar of rectangular section (width, height) from 3D point ``a`` to ``b``."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    length = float(np.linalg.norm(b - a))
    e1 = (b - a) / max(length, 1e-12)
    helper = np.array([0.0, 1.0, 0.0]) if abs(e1[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e3 = np.cross(e1, helper)
    e3 /= np.linalg.norm(e3)
    e2 = np.cross(e3, e1)
    box = geometry.box_mesh(length, width, height, (length / 2.0, 0.0, 0.0))
    vertices = box.vertices.astype(float) @ np.column_stack([e1, e2, e3]).T + a
    return Mesh(vertices.astype(np.float32), box.faces)


def xz_bar(a: tuple[float, float], b: tuple[float, float], y: float, section: float = LINK_SECTION_M) -> Mesh:
    return bar_mesh(np.array([a[0], y, a[1]]), np.array([b[0], y, b[1]]), section, section)


def convex_hull(points: FloatArray) -> FloatArray:
    """Convex hull of 2D points (Andrew's monotone chain), counter-clockwise, no repeated point."""
    pts = sorted({(float(x), float(z)) for x, z in np.asarray(points, dtype=float)})
    if len(pts) < 3:
        return np.array(pts, dtype=float)

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]

    return np.array(half(pts) + half(pts[::-1]), dtype=float)


def _cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def padded_hull(points: FloatArray, pad: float) -> FloatArray:
    """The hull of the points grown by ``pad`` all round, as ``prism_y_mesh`` wants it (clockwise in x-z)."""
    ring = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
    disc = pad * np.column_stack([np.cos(ring), np.sin(ring)])
    grown = (np.asarray(points, dtype=float)[:, None, :] + disc[None, :, :]).reshape(-1, 2)
    return convex_hull(grown)[::-1]


def body_names(rig: VehicleRig) -> list[str]:
    """The bodies the vehicle run records, in its order (``telasto.sim.vehicle.poses.body_names``)."""
    return [CHASSIS, *(b.name for b in rig.linkage), *(w.name for w in rig.track_system.wheels), "sprocket", "front"]


def references(rig: VehicleRig, wrap: TrackWrap) -> dict[str, tuple[float, float]]:
    """Nominal reference point of every body (as the simulation builds its nodes)."""
    ts = rig.track_system
    out = {CHASSIS: rig.chassis.cm, **{b.name: b.cm for b in rig.linkage}}
    for w in ts.wheels:
        out[w.name] = tuple(wrap.idler_center) if w.on_tensioner else w.center  # type: ignore[assignment]
    out["sprocket"], out["front"] = ts.sprocket.center, rig.front.center
    return {k: (float(v[0]), float(v[1])) for k, v in out.items()}


def body_points(rig: VehicleRig, name: str) -> list[tuple[float, float]]:
    """The nominal hardpoints on a body: its joints, force attachments and the wheel axles it carries."""
    points: list[tuple[float, float]] = []
    for j in rig.joints:
        if name in (j.body_i, j.body_j):
            points.append(j.at)
    for f in rig.forces:
        points += [f.i_at] if f.body_i == name else []
        points += [f.j_at] if f.body_j == name else []
    wheels = {w.name: w.center for w in rig.track_system.wheels}
    points += [wheels[w] for w, body in rig.wheel_bodies if body == name and w in wheels]
    if name == CHASSIS:
        points += [rig.track_system.sprocket.center, rig.front.center]
    unique: list[tuple[float, float]] = []
    for p in points:
        if all(np.hypot(p[0] - q[0], p[1] - q[1]) > 1e-6 for q in unique):
            unique.append((float(p[0]), float(p[1])))
    return unique


def link_bars(points: list[tuple[float, float]], reference: tuple[float, float]) -> list[tuple[FloatArray, FloatArray]]:
    """Local bar segments of a link: between its two points, or from its centre of mass to each point."""
    local = [np.subtract(p, reference) for p in points]
    if len(local) == 2:
        return [(local[0], local[1])]
    return [(np.zeros(2), p) for p in local if np.linalg.norm(p) > 1e-4]


def world_points(pose: FloatArray, local_xz: FloatArray) -> FloatArray:
    """Local x-z points of a body at ``pose`` (x, z, angle) -> world x-z points."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    local = np.asarray(local_xz, dtype=float).reshape(-1, 2)
    return np.column_stack([pose[0] + c * local[:, 0] - s * local[:, 1], pose[1] + s * local[:, 0] + c * local[:, 1]])
