"""The ground of the vehicle view and the vehicle's start pose: road strip, snow with its rut, placement.

Telasto frame, metres. The road follows the terrain's height z(x) (``placement.ground_height_m``: flat, or an
Adams road's centre-line profile); the snow is a slab whose middle strip, as wide as the belt, is pressed
down to the rut the track has left (its deepest outer surface per x, as the model's terrain memory keeps it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from telasto.sim.vehicle.placement import ground_height_m, place_on_ground
from telasto.sim.wrapper import TrackWrap, joint_radius_m
from telasto.sim_contract.vehicle_rig import HardRoad, VehicleRig
from telasto.viewer import geometry
from telasto.viewer.geometry import FloatArray, Mesh
from telasto.viewer.vehicle import geometry as vg
from telasto.viewer.vehicle.geometry import Part

HALF_WIDTH_M = 1.3  # drawn half width of the road / snow field
DEPTH_M = 0.12  # drawn thickness of the ground slab
RUT_CELL_M = 0.02
ROAD_STEP_M = 0.25
DASH_M, DASH_PERIOD_M = 1.0, 3.0
ASPHALT = (84, 86, 92)
PAINT = (236, 236, 228)
SNOW = (236, 242, 250)
RUT = (190, 204, 224)


def start_poses(rig: VehicleRig, wrap: TrackWrap) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Segment poses (N, 3) and body poses at t = 0: the nominal geometry placed on the ground."""
    place = place_on_ground(rig, wrap)
    bodies = {name: np.array([*place.point(ref), place.pitch_rad]) for name, ref in vg.references(rig, wrap).items()}
    return place.poses(np.asarray(wrap.segment_poses, dtype=float)), bodies


def heightfield_strip(xs: FloatArray, top: FloatArray, bottom: float, y0: float, y1: float) -> Mesh:
    """A solid strip y0..y1 whose top follows ``top`` over ``xs`` (ascending), flat bottom; no end caps."""
    xs, top = np.asarray(xs, dtype=float), np.asarray(top, dtype=float)
    n = len(xs)
    rows = [
        np.column_stack([xs, np.full(n, y), z])
        for y, z in ((y0, top), (y1, top), (y0, np.full(n, bottom)), (y1, np.full(n, bottom)))
    ]
    vertices = np.concatenate(rows)
    faces = []
    for i in range(n - 1):
        for a, b in ((0, 1), (2, 0), (1, 3)):  # top, the y0 wall, the y1 wall
            p, q = a * n + i, b * n + i
            faces += [(p, p + 1, q + 1), (p, q + 1, q)]
    return Mesh(vertices.astype(np.float32), np.array(faces, dtype=np.int32).reshape(-1, 3))


def ground_range(rig: VehicleRig, wrap: TrackWrap, travel_m: float) -> tuple[float, float]:
    """x range of the drawn ground: from behind the vehicle to ``travel_m`` ahead of its front (-x)."""
    segments, bodies = start_poses(rig, wrap)
    x_front = min(float(segments[:, 0].min()), float(bodies["front"][0]) - rig.front.radius_m)
    return x_front - travel_m - 2.0, float(segments[:, 0].max()) + 2.0


def road_parts(rig: VehicleRig, x_lo: float, x_hi: float) -> list[Part]:
    """An asphalt strip on the road's height line and painted dashes along both sides."""
    xs = np.arange(x_lo, x_hi + ROAD_STEP_M, ROAD_STEP_M)
    top = ground_height_m(rig, xs)
    bottom = float(top.min()) - DEPTH_M
    road = heightfield_strip(xs, top, bottom, -HALF_WIDTH_M, HALF_WIDTH_M)
    dashes = []
    for x0 in np.arange(x_hi - DASH_M, x_lo, -DASH_PERIOD_M):
        z = float(np.max(ground_height_m(rig, np.array([x0, x0 + DASH_M])))) + 0.002
        for y in (-0.95, 0.95):
            dashes.append(geometry.box_mesh(DASH_M, 0.08, 0.004, (x0 + DASH_M / 2.0, y, z)))
    parts = [Part("road", road, ASPHALT)]
    if dashes:
        parts.append(Part("markings", geometry.merge_meshes(dashes), PAINT))
    return parts


def snow_parts(rig: VehicleRig, x_lo: float, x_hi: float) -> list[Part]:
    """The snow slab beside the belt's strip (the strip itself is the rut, ``rut_mesh``)."""
    z = rig.terrain.surface_z_m
    half = rig.track_system.track.width_m / 2.0
    size_y = HALF_WIDTH_M - half
    centre_x, centre_z = (x_lo + x_hi) / 2.0, z - DEPTH_M / 2.0
    sides = [
        geometry.box_mesh(x_hi - x_lo, size_y, DEPTH_M, (centre_x, sign * (half + size_y / 2.0), centre_z))
        for sign in (-1.0, 1.0)
    ]
    return [Part("snow", geometry.merge_meshes(sides), SNOW)]


def rut_mesh(rig: VehicleRig, xs: FloatArray, top: FloatArray) -> Mesh:
    half = rig.track_system.track.width_m / 2.0
    return heightfield_strip(xs, top, rig.terrain.surface_z_m - DEPTH_M, -half, half)


def is_road(rig: VehicleRig) -> bool:
    return isinstance(rig.terrain, HardRoad)


@dataclass
class RutTracker:
    """The deepest outer-surface point of the belt per x cell over the frames shown so far (snow only)."""

    x_lo: float
    x_hi: float
    surface_z_m: float
    offset_m: float  # belt centre line -> outer surface
    depth: np.ndarray = field(init=False)
    upto: int = 0  # frames folded in

    def __post_init__(self) -> None:
        self.depth = np.full(int(np.ceil((self.x_hi - self.x_lo) / RUT_CELL_M)) + 1, self.surface_z_m)

    @classmethod
    def for_rig(cls, rig: VehicleRig, x_lo: float, x_hi: float) -> RutTracker:
        return cls(x_lo, x_hi, rig.terrain.surface_z_m, joint_radius_m(rig.track_system))

    def advance(self, frames: list[np.ndarray], index: int) -> bool:
        """Fold in frames up to ``index``; going back in time starts over. True when the rut changed."""
        if index + 1 < self.upto:
            self.depth[:] = self.surface_z_m
            self.upto = 0
        new = frames[self.upto : index + 1]
        self.upto = max(self.upto, index + 1)
        if not new:
            return False
        poses = np.concatenate([np.asarray(f, dtype=float) for f in new])
        normal = np.column_stack([np.sin(poses[:, 2]), -np.cos(poses[:, 2])])  # outward (sim/vehicle/ground.py)
        bottom = poses[:, :2] + self.offset_m * normal
        below = (normal[:, 1] < -0.5) & (bottom[:, 1] < self.surface_z_m)
        cells = np.clip(((bottom[below, 0] - self.x_lo) / RUT_CELL_M).round().astype(int), 0, len(self.depth) - 1)
        before = self.depth.copy()
        np.minimum.at(self.depth, cells, bottom[below, 1])
        return bool(np.any(self.depth != before))

    def profile(self) -> tuple[np.ndarray, np.ndarray]:
        """(xs, top) of the rut strip: fine cells where the snow is pressed, the flat surface between."""
        xs = self.x_lo + RUT_CELL_M * np.arange(len(self.depth))
        pressed = self.depth < self.surface_z_m - 1e-4
        keep = pressed | np.roll(pressed, 1) | np.roll(pressed, -1)
        keep[0] = keep[-1] = True
        return xs[keep], self.depth[keep]


def travel_m(settings: dict[str, Any]) -> float:
    """How far the run can drive (m): its top speed over its end time, from a job's settings dict."""
    speeds = [float(v) for _, v in settings.get("speed_schedule") or []]
    if isinstance(settings.get("speed_kmh"), int | float):
        speeds.append(float(settings["speed_kmh"]))
    end = settings.get("end_time_s")
    return max(speeds, default=30.0) / 3.6 * (float(end) if isinstance(end, int | float) else 15.0) + 5.0
