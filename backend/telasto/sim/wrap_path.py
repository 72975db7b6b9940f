"""Geometry of the wrap path (thesis 5.4): tangent lines and arcs around holder discs, chord walking.

Frame: telasto side view (x rearward, z up), metres; the path runs counter-clockwise in the (x right,
z up) view.
Used by ``telasto.sim.wrapper`` (which adds the rig's holders and the tensioner).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_EPS_M = 1e-9


class WrapError(ValueError):
    """The track cannot be wrapped around its holders; ``mismatch_mm``: by how much (path vs. track, mm)."""

    def __init__(self, message: str, mismatch_mm: float) -> None:
        super().__init__(f"{message} (mismatch {mismatch_mm:.2f} mm)")
        self.mismatch_mm = mismatch_mm


@dataclass(frozen=True)
class Holder:
    """A disc the path wraps around: centre (x_m, z_m) and path radius (holder radius plus joint offset)."""

    name: str
    center: tuple[float, float]
    path_radius_m: float


@dataclass(frozen=True)
class PathPiece:
    """A line (``radius_m == 0``) or a counter-clockwise arc of the wrap path, starting at ``s0_m``."""

    holder: str
    start: tuple[float, float]
    end: tuple[float, float]
    center: tuple[float, float]
    radius_m: float
    angle0_rad: float
    sweep_rad: float
    length_m: float
    s0_m: float

    @property
    def is_arc(self) -> bool:
        return self.radius_m > 0.0


@dataclass(frozen=True)
class WrapPath:
    pieces: tuple[PathPiece, ...]
    length_m: float

    def point_at(self, s_m: float) -> np.ndarray:
        """The path point at arc length ``s_m`` (taken modulo the length), (x_m, z_m)."""
        s = s_m % self.length_m
        for piece in self.pieces:
            if s <= piece.s0_m + piece.length_m + _EPS_M:
                return _piece_point(piece, s - piece.s0_m)
        return _piece_point(self.pieces[-1], self.pieces[-1].length_m)

    def distance_to(self, points: np.ndarray) -> np.ndarray:
        """Unsigned distance (m) of each (x_m, z_m) row of ``points`` from the path."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        best = np.full(len(pts), np.inf)
        for piece in self.pieces:
            best = np.minimum(best, _piece_distance(piece, pts))
        return best


def _piece_point(piece: PathPiece, ds: float) -> np.ndarray:
    if piece.is_arc:
        ang = piece.angle0_rad + ds / piece.radius_m
        return np.array(
            [
                piece.center[0] + piece.radius_m * math.cos(ang),
                piece.center[1] + piece.radius_m * math.sin(ang),
            ]
        )
    t = ds / piece.length_m if piece.length_m > 0 else 0.0
    return np.array(
        [
            piece.start[0] + t * (piece.end[0] - piece.start[0]),
            piece.start[1] + t * (piece.end[1] - piece.start[1]),
        ]
    )


def _piece_distance(piece: PathPiece, pts: np.ndarray) -> np.ndarray:
    start, end = np.array(piece.start), np.array(piece.end)
    endpoints: np.ndarray = np.minimum(np.linalg.norm(pts - start, axis=1), np.linalg.norm(pts - end, axis=1))
    if piece.is_arc:
        rel = pts - np.array(piece.center)
        tau = np.mod(np.arctan2(rel[:, 1], rel[:, 0]) - piece.angle0_rad, 2 * math.pi)
        radial = np.abs(np.linalg.norm(rel, axis=1) - piece.radius_m)
        on_arc: np.ndarray = np.where(tau <= piece.sweep_rad, radial, endpoints)
        return on_arc
    if piece.length_m <= 0:
        return endpoints
    direction = (end - start) / piece.length_m
    t = np.clip((pts - start) @ direction, 0.0, piece.length_m)
    foot = start + t[:, None] * direction
    on_line: np.ndarray = np.linalg.norm(pts - foot, axis=1)
    return on_line


def _tangent_normal_angle(a: Holder, b: Holder) -> float | None:
    """Outward normal angle of the tangent from disc a to disc b with both discs on its left, or None."""
    dx, dz = b.center[0] - a.center[0], b.center[1] - a.center[1]
    dist = math.hypot(dx, dz)
    ratio = (a.path_radius_m - b.path_radius_m) / dist if dist > 0 else 2.0
    if abs(ratio) > 1.0:
        return None  # one disc contains the other
    return math.atan2(dz, dx) - math.acos(ratio)


def _hull_edges(holders: list[Holder]) -> dict[int, tuple[int, float]]:
    """For each disc on the hull, the next disc (counter-clockwise) and the tangent's outward normal angle."""
    edges: dict[int, tuple[int, float]] = {}
    centers = np.array([h.center for h in holders], dtype=float)
    radii = np.array([h.path_radius_m for h in holders])
    for i, a in enumerate(holders):
        best: tuple[float, int, float] | None = None
        for j, b in enumerate(holders):
            beta = None if i == j else _tangent_normal_angle(a, b)
            if beta is None:
                continue
            normal = np.array([math.cos(beta), math.sin(beta)])
            p1 = centers[i] + a.path_radius_m * normal
            ok = bool(np.all(-(centers - p1) @ normal >= radii - 1e-7))  # every disc left of the tangent
            length = math.hypot(b.center[0] - a.center[0], b.center[1] - a.center[1])
            if ok and (best is None or length < best[0]):
                best = (length, j, beta)
        if best is not None:
            edges[i] = (best[1], best[2])
    return edges


def hull_path(holders: list[Holder], start_holder: int = 0) -> WrapPath:
    """The counter-clockwise wrap path around the convex hull of ``holders``, leaving the start first."""
    edges = _hull_edges(holders)
    if start_holder not in edges:
        start_holder = next(iter(edges))
    order, current = [start_holder], edges[start_holder][0]
    while current != start_holder:
        if current in order or current not in edges:
            raise WrapError("the holders do not form a closed wrap path", 0.0)
        order.append(current)
        current = edges[current][0]
    pieces: list[PathPiece] = []
    s = 0.0
    for k, i in enumerate(order):
        nxt = order[(k + 1) % len(order)]
        beta_out = edges[i][1]
        line_piece = _line_piece(holders[i], holders[nxt], beta_out, s)
        pieces.append(line_piece)
        s += line_piece.length_m
        beta_next_out = edges[nxt][1]
        arc = _arc_piece(holders[nxt], beta_out, beta_next_out, s)
        pieces.append(arc)
        s += arc.length_m
    return WrapPath(pieces=tuple(pieces), length_m=s)


def _line_piece(a: Holder, b: Holder, beta: float, s0: float) -> PathPiece:
    normal = (math.cos(beta), math.sin(beta))
    start = (a.center[0] + a.path_radius_m * normal[0], a.center[1] + a.path_radius_m * normal[1])
    end = (b.center[0] + b.path_radius_m * normal[0], b.center[1] + b.path_radius_m * normal[1])
    length = math.hypot(end[0] - start[0], end[1] - start[1])
    return PathPiece(f"{a.name}->{b.name}", start, end, start, 0.0, 0.0, 0.0, length, s0)


def _arc_piece(h: Holder, beta_in: float, beta_out: float, s0: float) -> PathPiece:
    sweep = (beta_out - beta_in) % (2 * math.pi)
    if sweep > 2 * math.pi - 1e-9:
        sweep = 0.0
    r = h.path_radius_m
    start = (h.center[0] + r * math.cos(beta_in), h.center[1] + r * math.sin(beta_in))
    end = (h.center[0] + r * math.cos(beta_out), h.center[1] + r * math.sin(beta_out))
    return PathPiece(h.name, start, end, h.center, r, beta_in, sweep, r * sweep, s0)


def _chord_on_line(piece: PathPiece, p: np.ndarray, pitch: float, s_min: float) -> float | None:
    if piece.length_m <= 0:
        return None
    a = np.array(piece.start)
    e = (np.array(piece.end) - a) / piece.length_m
    b = float((a - p) @ e)
    c = float((a - p) @ (a - p)) - pitch * pitch
    disc = b * b - c
    if disc < 0:
        return None
    t = -b + math.sqrt(disc)
    s = piece.s0_m + t
    return s if -_EPS_M <= t <= piece.length_m + _EPS_M and s > s_min else None


def _chord_on_arc(piece: PathPiece, p: np.ndarray, pitch: float, s_min: float) -> float | None:
    w = np.array(piece.center) - p
    dist = float(np.hypot(w[0], w[1]))
    r = piece.radius_m
    if dist < _EPS_M:
        return None
    h = (pitch * pitch - dist * dist - r * r) / (2 * r)
    if abs(h) > dist:
        return None
    psi, half = math.atan2(w[1], w[0]), math.acos(h / dist)
    found: list[float] = []
    for theta in (psi + half, psi - half):
        tau = (theta - piece.angle0_rad) % (2 * math.pi)
        s = piece.s0_m + r * tau
        if tau <= piece.sweep_rad + 1e-12 and s > s_min:
            found.append(s)
    return min(found) if found else None


def _next_joint(path: WrapPath, s: float, pitch: float) -> float:
    """Arc length of the next joint: the first path point ahead of ``s`` at chord distance ``pitch``."""
    p = path.point_at(s)
    n = len(path.pieces)
    lap, start = divmod(s, path.length_m)
    first = next(i for i, pc in enumerate(path.pieces) if start <= pc.s0_m + pc.length_m + _EPS_M)
    for k in range(2 * n):
        piece = path.pieces[(first + k) % n]
        offset = (lap + (first + k) // n) * path.length_m
        local_min = s - offset + 1e-12
        finder = _chord_on_arc if piece.is_arc else _chord_on_line
        hit = finder(piece, p, pitch, local_min)
        if hit is not None:
            return hit + offset
    raise WrapError("the segment pitch is longer than the wrap path allows", pitch * 1e3)


def place_joints(path: WrapPath, n: int, pitch: float) -> tuple[np.ndarray, float]:
    """Walk ``n`` chords of length ``pitch`` from s = 0; returns the joints (n, 2) and the closure gap (m).

    The gap is the arc length by which the last chord ends beyond the start (> 0: path too short).
    """
    s_values = [0.0]
    for _ in range(n):
        s_values.append(_next_joint(path, s_values[-1], pitch))
    joints = np.array([path.point_at(s) for s in s_values[:-1]])
    return joints, s_values[-1] - path.length_m


def segment_poses_from_joints(joints: np.ndarray) -> np.ndarray:
    """(N, 3) poses x_m, z_m, angle_rad of the segments between consecutive joints (closed chain)."""
    nxt = np.roll(joints, -1, axis=0)
    mid = 0.5 * (joints + nxt)
    angle = np.arctan2(nxt[:, 1] - joints[:, 1], nxt[:, 0] - joints[:, 0])
    return np.column_stack([mid, angle])
