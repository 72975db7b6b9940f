"""The drawings of a full vehicle's bodies (chassis, rear linkage, wheels, sprocket, front) and its springs.

Scene paths mirror the assembly: ``/chassis``, ``/rear_suspension/<link>`` (arms, swings, pull truss),
``/rear_suspension/rails``, ``/rear_suspension/<wheel>``, ``/drive_sprocket``, ``/front_suspension/<part>``,
``/rear_suspension/springs``. Every drawing is in its body's local frame (``geometry``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from telasto.sim.wrapper import TrackWrap
from telasto.sim_contract.vehicle_rig import CHASSIS, VehicleRig
from telasto.viewer import geometry
from telasto.viewer.vehicle import geometry as vg
from telasto.viewer.vehicle.geometry import BodyDrawing, Part


@dataclass(frozen=True)
class Spring:
    """A spring-damper between two bodies: each end as (body, local x-z point)."""

    name: str
    body_i: str
    local_i: tuple[float, float]
    body_j: str
    local_j: tuple[float, float]


def vehicle_drawings(rig: VehicleRig, wrap: TrackWrap) -> list[BodyDrawing]:
    """Every body's drawing; the front gives two (spindle + skis turning with the chassis, wheels)."""
    refs = vg.references(rig, wrap)
    out = [chassis_drawing(rig, refs[CHASSIS])]
    for body in rig.linkage:
        if body.name == rig.rail_body:
            out.append(rails_drawing(rig, body.name, refs[body.name]))
        else:
            out.append(link_drawing(rig, body.name, refs[body.name]))
    out += [wheel_drawing(rig, w.name, refs[w.name]) for w in rig.track_system.wheels]
    out.append(sprocket_drawing(rig, refs["sprocket"]))
    out += front_drawings(rig, refs["front"])
    return out


def chassis_drawing(rig: VehicleRig, reference: tuple[float, float]) -> BodyDrawing:
    """The chassis (tunnel, engine, driver lumped) as a see-through hull of its hardpoints and its cm."""
    points = np.array(vg.body_points(rig, CHASSIS) + [rig.chassis.cm]) - np.array(reference)
    width = rig.track_system.track.width_m + 0.15
    hull = geometry.prism_y_mesh(vg.padded_hull(points, vg.CHASSIS_PAD_M), width)
    cm = geometry.box_mesh(0.06, 0.06, 0.06)
    parts = (Part("hull", hull, vg.HOOD_RED, opacity=0.3), Part("cm", cm, vg.HOOD_RED))
    return BodyDrawing(CHASSIS, "/chassis", reference, parts)


def link_drawing(rig: VehicleRig, name: str, reference: tuple[float, float]) -> BodyDrawing:
    """An arm, swing or truss: bars between its hardpoints on both sides."""
    bars = vg.link_bars(vg.body_points(rig, name), reference)
    meshes = [vg.xz_bar(tuple(a), tuple(b), y) for y in (-vg.LINK_Y_M, vg.LINK_Y_M) for a, b in bars]
    parts = (Part("bars", geometry.merge_meshes(meshes), vg.ARM_BLUE),) if meshes else ()
    return BodyDrawing(name, f"/rear_suspension/{name}", reference, parts)


def rails_drawing(rig: VehicleRig, name: str, reference: tuple[float, float]) -> BodyDrawing:
    """The slide rails (both sides) and the rails body's brackets to its joints."""
    ts = rig.track_system
    path = geometry.rail_path(ts) - np.array(reference)
    width, height = geometry.RAIL_SECTION_M
    rails = [geometry.swept_bar_mesh(path, width, height, y) for y in geometry.rail_y_positions(ts)]
    bars = vg.link_bars(vg.body_points(rig, name), reference)
    brackets = [vg.xz_bar(tuple(a), tuple(b), y) for y in (-vg.LINK_Y_M, vg.LINK_Y_M) for a, b in bars]
    parts = [Part("slide_rails", geometry.merge_meshes(rails), vg.RAIL_WHITE)]
    if brackets:
        parts.append(Part("brackets", geometry.merge_meshes(brackets), vg.ARM_BLUE))
    return BodyDrawing(name, f"/rear_suspension/{name}", reference, tuple(parts))


def _spoked_wheel(radius: float, width: float, ys: list[float]) -> tuple[Part, Part]:
    """Wheels at the lateral positions ``ys`` and a spoke across each, so that the rotation reads."""
    wheels = [_shifted(geometry.wheel_mesh(radius, width), y) for y in ys]
    spoke = 0.18 * radius
    spokes = [
        vg.bar_mesh(np.array([-0.85 * radius, y, 0.0]), np.array([0.85 * radius, y, 0.0]), width * 1.1, spoke)
        for y in ys
    ]
    return Part("wheels", geometry.merge_meshes(wheels), vg.WHEEL_GREY), Part(
        "spokes", geometry.merge_meshes(spokes), vg.SPOKE
    )


def _shifted(mesh: geometry.Mesh, y: float) -> geometry.Mesh:
    return geometry.Mesh((mesh.vertices + np.array([0.0, y, 0.0], dtype=np.float32)).astype(np.float32), mesh.faces)


def wheel_drawing(rig: VehicleRig, name: str, reference: tuple[float, float]) -> BodyDrawing:
    ts = rig.track_system
    wheel = next(w for w in ts.wheels if w.name == name)
    ys = geometry.lateral_positions(wheel.count, ts.track.width_m)
    parts = _spoked_wheel(wheel.radius_m, geometry.WHEEL_WIDTH_M, ys)
    return BodyDrawing(name, f"/rear_suspension/{name}", reference, parts)


def sprocket_drawing(rig: VehicleRig, reference: tuple[float, float]) -> BodyDrawing:
    s, width = rig.track_system.sprocket, rig.track_system.track.width_m
    disc = geometry.sprocket_mesh(s.pitch_radius_m, s.teeth, s.drawn_tooth_m)
    discs = [_shifted(disc, y) for y in geometry.lateral_positions(2, width)]
    axle = geometry.wheel_mesh(0.018, width)
    parts = (Part("discs", geometry.merge_meshes(discs), vg.STEEL), Part("axle", axle, vg.STEEL))
    return BodyDrawing("sprocket", "/drive_sprocket", reference, parts)


def front_drawings(rig: VehicleRig, reference: tuple[float, float]) -> list[BodyDrawing]:
    """The spindles (and the skis) turn with the chassis; validation wheels spin with the front body."""
    f = rig.front
    ys = [-vg.FRONT_HALF_TRACK_M, vg.FRONT_HALF_TRACK_M]
    spindles = [vg.bar_mesh(np.array([0.0, y, 0.0]), np.array([0.0, y, vg.SPINDLE_M]), 0.03, 0.03) for y in ys]
    upright = [Part("spindles", geometry.merge_meshes(spindles), vg.STEEL)]
    if f.kind == "skis":
        skis = [ski_mesh(f.ski_length_m, f.ski_width_m, f.radius_m, y) for y in ys]
        upright.append(Part("skis", geometry.merge_meshes(skis), vg.SKI_BLACK))
    out = [BodyDrawing("front", "/front_suspension/uprights", reference, tuple(upright), angle_of=CHASSIS)]
    if f.kind == "wheels":
        parts = _spoked_wheel(f.radius_m, vg.FRONT_WHEEL_WIDTH_M, ys)
        out.append(BodyDrawing("front", "/front_suspension/wheels", reference, parts))
    return out


def ski_mesh(length: float, width: float, radius: float, y: float) -> geometry.Mesh:
    """A ski plate under the front centre (its running face at the contact point) with an upturned tip."""
    t = vg.SKI_THICKNESS_M
    plate = geometry.box_mesh(length, width, t, (0.0, y, -radius + t / 2.0))
    start = np.array([-length / 2.0, y, -radius + t / 2.0])
    tip_dir = np.array([-np.cos(np.radians(35.0)), 0.0, np.sin(np.radians(35.0))])
    tip = vg.bar_mesh(start, start + 0.15 * tip_dir, t, width)
    return geometry.merge_meshes([plate, tip])


def springs(rig: VehicleRig, wrap: TrackWrap) -> list[Spring]:
    """The linkage's spring-dampers with their ends in the two bodies' local frames."""
    refs = vg.references(rig, wrap)
    out = []
    for f in rig.forces:
        if f.kind != "spring_damper":
            continue
        li = (f.i_at[0] - refs[f.body_i][0], f.i_at[1] - refs[f.body_i][1])
        lj = (f.j_at[0] - refs[f.body_j][0], f.j_at[1] - refs[f.body_j][1])
        out.append(Spring(f.name, f.body_i, li, f.body_j, lj))
    return out


def spring_segments(items: list[Spring], poses: dict[str, np.ndarray], dx: float = 0.0) -> np.ndarray:
    """(2 S, 2, 3) world line segments of the springs on both sides, the vehicle shifted by ``dx`` along x."""
    out = []
    for spring in items:
        a = vg.world_points(poses[spring.body_i], np.array(spring.local_i))[0]
        b = vg.world_points(poses[spring.body_j], np.array(spring.local_j))[0]
        for y in (-vg.LINK_Y_M, vg.LINK_Y_M):
            out.append([[a[0] + dx, y, a[1]], [b[0] + dx, y, b[1]]])
    return np.array(out, dtype=np.float32).reshape(-1, 2, 3)
