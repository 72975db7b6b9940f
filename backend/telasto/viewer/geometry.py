"""Pure geometry for the 3D view: meshes and poses in the telasto frame (x rearward, y right, z up).

viser is z-up like telasto, so scene coordinates are telasto coordinates in metres; no axis swap anywhere.
Nothing here imports viser: every function is a plain numpy function that the tests can check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from telasto.sim_contract.rig import Point2, Type1Rig

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int32]

WHEEL_WIDTH_M = 0.035  # the rig is planar: wheel and sprocket widths are drawn, not simulated
SPROCKET_WIDTH_M = 0.03
RAIL_SECTION_M = (0.025, 0.045)  # (width across y, height) of a slide rail's drawn bar
SEGMENT_GAP_FRACTION = 0.06  # visible gap between neighbouring segments so the pitch reads


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh: float32 vertices (V, 3) and int32 faces (F, 3), outward-facing."""

    vertices: NDArray[np.float32]
    faces: IntArray


def _mesh(vertices: FloatArray, faces: list[tuple[int, int, int]] | IntArray) -> Mesh:
    return Mesh(np.asarray(vertices, dtype=np.float32), np.asarray(faces, dtype=np.int32))


def box_mesh(size_x: float, size_y: float, size_z: float, center: tuple[float, float, float] = (0, 0, 0)) -> Mesh:
    """An axis-aligned box of the given sizes around ``center``."""
    half = np.array([size_x, size_y, size_z]) / 2.0
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    vertices = corners * half + np.asarray(center, dtype=float)
    # Corner index = 4*ix + 2*iy + iz; two triangles per face, wound counter-clockwise seen from outside.
    faces = [
        (0, 1, 3),
        (0, 3, 2),  # x-
        (4, 6, 7),
        (4, 7, 5),  # x+
        (0, 4, 5),
        (0, 5, 1),  # y-
        (2, 3, 7),
        (2, 7, 6),  # y+
        (0, 2, 6),
        (0, 6, 4),  # z-
        (1, 5, 7),
        (1, 7, 3),  # z+
    ]
    return _mesh(vertices, faces)


def merge_meshes(meshes: list[Mesh]) -> Mesh:
    """One mesh holding all the given meshes (face indices shifted)."""
    vertices, faces, offset = [], [], 0
    for mesh in meshes:
        vertices.append(mesh.vertices)
        faces.append(mesh.faces + offset)
        offset += len(mesh.vertices)
    return Mesh(np.concatenate(vertices).astype(np.float32), np.concatenate(faces).astype(np.int32))


def prism_y_mesh(profile_xz: FloatArray, width: float) -> Mesh:
    """Extrude a closed, star-shaped x-z profile (counter-clockwise from +y) along y, centred on y = 0.

    Used for wheels (a circle) and the sprocket (a toothed outline): their axles point along y.
    """
    n = len(profile_xz)
    centre = profile_xz.mean(axis=0)
    ring = [np.column_stack([profile_xz[:, 0], np.full(n, y), profile_xz[:, 1]]) for y in (-width / 2, width / 2)]
    caps = np.array([[centre[0], -width / 2, centre[1]], [centre[0], width / 2, centre[1]]])
    vertices = np.concatenate([ring[0], ring[1], caps])
    near_cap, far_cap = 2 * n, 2 * n + 1
    faces: list[tuple[int, int, int]] = []
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, j, n + j), (i, n + j, n + i)]  # side wall
        faces += [(near_cap, j, i), (far_cap, n + i, n + j)]  # caps facing -y and +y
    return _mesh(vertices, faces)


def circle_profile(radius: float, n: int = 40) -> FloatArray:
    """A circle in the x-z plane, counter-clockwise seen from +y (x towards -z)."""
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.column_stack([radius * np.cos(t), -radius * np.sin(t)])


def sprocket_profile(pitch_radius: float, teeth: int, knob_radius: float) -> FloatArray:
    """A toothed outline: ``teeth`` lobes ``knob_radius`` beyond the pitch circle, valleys inside it."""
    samples = max(teeth * 8, 48)
    t = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    lobe = 0.5 * (1.0 + np.cos(teeth * t))  # 1 at a tooth tip, 0 between teeth
    radius = pitch_radius - knob_radius + 2.0 * knob_radius * lobe
    return np.column_stack([radius * np.cos(t), -radius * np.sin(t)])


def wheel_mesh(radius: float, width: float = WHEEL_WIDTH_M) -> Mesh:
    return prism_y_mesh(circle_profile(radius), width)


def sprocket_mesh(pitch_radius: float, teeth: int, knob_radius: float, width: float = SPROCKET_WIDTH_M) -> Mesh:
    return prism_y_mesh(sprocket_profile(pitch_radius, teeth, knob_radius), width)


def lateral_positions(count: int, track_width: float) -> list[float]:
    """Where the ``count`` wheels of one axle sit across the track (y, metres), symmetric about y = 0.

    The planar rig does not carry y; wheels are spread over the inner 70 % of the belt, as on a real sled.
    """
    if count <= 1:
        return [0.0]
    span = 0.7 * track_width
    return [float(y) for y in np.linspace(-span / 2.0, span / 2.0, count)]


def rail_path(rig: Type1Rig, tip_samples: int = 10) -> FloatArray:
    """The slide rail's running line in x-z: the straight sliding surface and its upturned front tip."""
    front, rear = np.asarray(rig.rail.front, float), np.asarray(rig.rail.rear, float)
    along = (rear - front) / np.linalg.norm(rear - front)
    up = np.array([along[1], -along[0]])  # x-z normal pointing up (z) for a rail running rearward (+x)
    if up[1] < 0:
        up = -up
    radius = rig.rail.front_tip_radius_m
    centre = front + up * radius
    # Sweep a quarter circle from the bottom of the tip (the front end) forward and up.
    start = float(np.arctan2(-up[1], -up[0]))
    tangent_ccw = np.array([-np.sin(start), np.cos(start)])
    sweep = 1.0 if float(np.dot(tangent_ccw, -along)) >= 0.0 else -1.0  # sweep towards the front
    angles = start + sweep * np.linspace(0.0, np.pi / 2.0, tip_samples)
    tip = centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])
    return np.vstack([tip[::-1], rear[None, :]])


def swept_bar_mesh(path_xz: FloatArray, width: float, height: float, y_centre: float) -> Mesh:
    """A bar of rectangular section swept along an x-z polyline: running face on the path, body above."""
    pieces = []
    for a, b in zip(path_xz[:-1], path_xz[1:], strict=True):
        length = float(np.linalg.norm(b - a))
        if length <= 0.0:
            continue
        box = box_mesh(length, width, height, (length / 2.0, 0.0, height / 2.0))
        angle = float(np.arctan2(b[1] - a[1], b[0] - a[0]))
        rotated = box.vertices.astype(float) @ rotation_y(-angle).T
        pieces.append(_mesh(rotated + np.array([a[0], y_centre, a[1]]), box.faces))
    return merge_meshes(pieces)


def rotation_y(theta: float) -> FloatArray:
    """The rotation matrix about +y by ``theta`` (right-handed)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def side_view_wxyz(angles_rad: FloatArray) -> NDArray[np.float32]:
    """Quaternions (w, x, y, z) turning a segment's +x axis by ``angle`` from +x towards +z (about -y)."""
    half = np.asarray(angles_rad, dtype=float) / 2.0
    zeros = np.zeros_like(half)
    return np.column_stack([np.cos(half), zeros, -np.sin(half), zeros]).astype(np.float32)


def segment_positions(poses: FloatArray) -> NDArray[np.float32]:
    """(N, 3) segment centres in 3D from side-view poses (x_m, z_m, angle_rad); the belt is centred on y=0."""
    poses = np.asarray(poses, dtype=float)
    return np.column_stack([poses[:, 0], np.zeros(len(poses)), poses[:, 1]]).astype(np.float32)


def lugs_face_down(poses: FloatArray) -> bool:
    """True when a segment's local -z points out of the loop (the wrapper's travel order runs clockwise).

    The lugs are drawn on the outside of the belt whichever way the wrapper orders the segments.
    """
    poses = np.asarray(poses, dtype=float)
    centroid = poses[:, :2].mean(axis=0)
    local_minus_z = np.column_stack([np.sin(poses[:, 2]), -np.cos(poses[:, 2])])
    outward = poses[:, :2] - centroid
    return float(np.sum(local_minus_z * outward)) >= 0.0


def segment_mesh(rig: Type1Rig, lugs_down: bool = True) -> Mesh:
    """One track segment at the origin, its long axis along x: the belt plate and one lug on the outside."""
    track = rig.track
    length = track.pitch_m * (1.0 - SEGMENT_GAP_FRACTION)
    plate = box_mesh(length, track.width_m, track.thickness_m)
    if track.lug_height_m <= 0.0:
        return plate
    side = -1.0 if lugs_down else 1.0
    lug_z = side * (track.thickness_m + track.lug_height_m) / 2.0
    lug = box_mesh(length * 0.35, track.width_m * 0.9, track.lug_height_m, (0.0, 0.0, lug_z))
    return merge_meshes([plate, lug])


@dataclass(frozen=True)
class WheelPart:
    """One drawn wheel: its scene name, its centre in 3D and its radius."""

    name: str
    center: tuple[float, float, float]
    radius: float


def wheel_parts(rig: Type1Rig) -> list[WheelPart]:
    """Every wheel of the rig at its lateral position: ``<axle name>/<side index>``."""
    parts = []
    for wheel in rig.wheels:
        x, z = wheel.center
        for index, y in enumerate(lateral_positions(wheel.count, rig.track.width_m)):
            parts.append(WheelPart(f"{wheel.name}/wheel_{index}", (x, y, z), wheel.radius_m))
    return parts


def rail_y_positions(rig: Type1Rig) -> list[float]:
    """The two slide rails sit between the outermost wheels, at about a third of the belt width each side."""
    half = rig.track.width_m / 3.0
    return [-half, half]


def to_3d(point: Point2, y: float = 0.0) -> tuple[float, float, float]:
    return (float(point[0]), float(y), float(point[1]))
