"""The recorder's per-sample reading of the belt, compiled (numba): one call instead of ~40 small numpy calls.

A sample (200 Hz) reads the segments' poses and velocities from the system vectors and derives the track
speed, the belt's kinetic energy and the stretch of the connection nearest each tension point, and every tenth
sample the segments' largest distance from the wrap path. In numpy that
cost ~0.35 ms per sample, about a tenth of a type-1 run's CPU time (``bench/bench_sim.py``); the same
arithmetic here costs a few microseconds. Frame: Exudyn plane X, Y (telasto x, z), angles about +Z, SI.
Sums run in sequence (numpy's are pairwise): the results may differ in their last bits, and nothing they give
feeds back into the simulation.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

# the layout of ``sample_belt``'s ``out`` array: all finite (1.0 or 0.0), mean track speed (m/s), the
# segments' kinetic energy (J), then per tension point the nearest connection's index and its stretch (m)
S_FINITE, S_TRACK_SPEED, S_ENERGY, S_POINTS = 0, 1, 2, 3


@njit(cache=True)
def _all_finite(v: np.ndarray) -> bool:
    for x in v:  # noqa: SIM110 (a loop numba compiles; all() over a generator it does not, np.isfinite allocates)
        if not math.isfinite(x):
            return False
    return True


@njit(cache=True)
def sample_belt(
    q: np.ndarray,
    qt: np.ndarray,
    seg0: int,
    reference: np.ndarray,
    half_pitch_m: float,
    mass_kg: float,
    inertia_kgm2: float,
    points: np.ndarray,
    poses: np.ndarray,
    out: np.ndarray,
) -> None:
    """Poses (n, 3: X, Y, angle; world) of the n segments whose coordinates start at ODE2 index ``seg0``
    (``reference`` (n, 3) their reference coordinates) into ``poses``, and into ``out`` (``S_*`` layout): the
    state's finiteness, the mean segment velocity along the segment axis, the kinetic energy
    m |v|^2 / 2 + I omega^2 / 2, and for each row of ``points`` (k, 2) the connection k (rear joint of segment k
    to the front joint of segment k + 1) whose rear joint is nearest, with its stretch along segment k's axis."""
    out[S_FINITE] = 1.0 if _all_finite(q) and _all_finite(qt) else 0.0
    n = reference.shape[0]
    speed, energy = 0.0, 0.0
    for k in range(n):
        i = seg0 + 3 * k
        for c in range(3):
            poses[k, c] = reference[k, c] + q[i + c]
        ca, sa = math.cos(poses[k, 2]), math.sin(poses[k, 2])
        speed += qt[i] * ca + qt[i + 1] * sa
        energy += 0.5 * mass_kg * (qt[i] ** 2 + qt[i + 1] ** 2) + 0.5 * inertia_kgm2 * qt[i + 2] ** 2
    out[S_TRACK_SPEED] = speed / n
    out[S_ENERGY] = energy
    for p in range(points.shape[0]):
        best, nearest = np.inf, 0
        for k in range(n):
            rx = poses[k, 0] + half_pitch_m * math.cos(poses[k, 2]) - points[p, 0]
            ry = poses[k, 1] + half_pitch_m * math.sin(poses[k, 2]) - points[p, 1]
            if rx * rx + ry * ry < best:
                best, nearest = rx * rx + ry * ry, k
        out[S_POINTS + 2 * p] = nearest
        out[S_POINTS + 2 * p + 1] = _stretch(poses, nearest, half_pitch_m)


@njit(cache=True)
def _stretch(poses: np.ndarray, k: int, half_pitch_m: float) -> float:
    """Stretch (m) of connection k along segment k's axis: front joint of k + 1 minus rear joint of k."""
    b = (k + 1) % poses.shape[0]
    ca, sa = math.cos(poses[k, 2]), math.sin(poses[k, 2])
    cb, sb = math.cos(poses[b, 2]), math.sin(poses[b, 2])
    dx = (poses[b, 0] - half_pitch_m * cb) - (poses[k, 0] + half_pitch_m * ca)
    dy = (poses[b, 1] - half_pitch_m * sb) - (poses[k, 1] + half_pitch_m * sa)
    stretch: float = dx * ca + dy * sa
    return stretch


# the rows of ``path_rows``: one per wrap-path piece (``wrap_path.PathPiece``)
P_ARC, P_SX, P_SY, P_EX, P_EY, P_CX, P_CY, P_RADIUS, P_ANGLE0, P_SWEEP, P_LENGTH = range(11)


def path_rows(pieces: tuple[Any, ...]) -> np.ndarray:
    """The wrap path's pieces (``wrap_path.PathPiece``) as the float rows ``max_path_distance`` reads."""
    return np.array(
        [
            [float(p.is_arc), *p.start, *p.end, *p.center, p.radius_m, p.angle0_rad, p.sweep_rad, p.length_m]
            for p in pieces
        ],
        dtype=float,
    ).reshape(-1, 11)


@njit(cache=True)
def _piece_distance(row: np.ndarray, x: float, y: float) -> float:
    """Distance (m) of (x, y) from one piece: an arc's radial distance where the point is within its sweep,
    else the nearer end point; a line's distance from its nearest point (``wrap_path._piece_distance``)."""
    ends = min(math.hypot(x - row[P_SX], y - row[P_SY]), math.hypot(x - row[P_EX], y - row[P_EY]))
    if row[P_ARC] > 0.0:
        rx, ry = x - row[P_CX], y - row[P_CY]
        tau = (math.atan2(ry, rx) - row[P_ANGLE0]) % (2.0 * math.pi)
        return abs(math.hypot(rx, ry) - row[P_RADIUS]) if tau <= row[P_SWEEP] else ends
    length = row[P_LENGTH]
    if length <= 0.0:
        return ends
    dx, dy = (row[P_EX] - row[P_SX]) / length, (row[P_EY] - row[P_SY]) / length
    t = min(max((x - row[P_SX]) * dx + (y - row[P_SY]) * dy, 0.0), length)
    return math.hypot(x - (row[P_SX] + t * dx), y - (row[P_SY] + t * dy))


@njit(cache=True)
def max_path_distance(poses: np.ndarray, half_pitch_m: float, rows: np.ndarray) -> float:
    """The largest distance (m) of a segment's front joint (centre minus half a pitch along its axis; ``poses``
    (n, 3) in the path's frame) from the wrap path ``rows`` (``path_rows``)."""
    worst = 0.0
    for k in range(poses.shape[0]):
        x = poses[k, 0] - half_pitch_m * math.cos(poses[k, 2])
        y = poses[k, 1] - half_pitch_m * math.sin(poses[k, 2])
        best = np.inf
        for r in range(rows.shape[0]):
            best = min(best, _piece_distance(rows[r], x, y))
        worst = max(worst, best)
    return worst


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernel once."""
    poses = np.zeros((1, 3))
    sample_belt(np.zeros(3), np.zeros(3), 0, np.zeros((1, 3)), 0.1, 1.0, 1.0, np.zeros((1, 2)), poses, np.zeros(5))
    max_path_distance(poses, 0.1, np.zeros((1, 11)))


if __name__ == "__main__":
    warm_up()
