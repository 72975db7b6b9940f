"""Initial placement of the vehicle on the ground: pitch and lift of the nominal geometry (side view, SI).

The nominal (design) geometry is rotated in the x-z plane by ``pitch_rad`` about the template origin and
lifted by ``lift_m`` so that the track's lower run and the front ski/wheel both touch the ground at t = 0. A
positive pitch (counter-clockwise with x right, z up) lifts the rear (+x) and lowers the nose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from telasto.sim.vehicle.profile import NUMPY_OPS, profile_height_m  # the road contact's own profile
from telasto.sim.wrapper import TrackWrap, joint_radius_m
from telasto.sim_contract.vehicle_rig import HardRoad, VehicleRig

PITCH_BRACKET_RAD = 0.35  # +-20 deg: a vehicle needing more to rest on both ends is refused
RESTING_TOLERANCE_M = 5e-4  # a gap above this between the lowest point and the ground is "not resting"


class VehicleStartError(ValueError):
    """The vehicle cannot start resting on the ground (raised before any model is built)."""

    def __init__(self, field: str, reason: str) -> None:
        super().__init__(f"{field}: {reason}")
        self.field, self.reason = field, reason


@dataclass(frozen=True)
class Placement:
    """Rigid motion nominal -> world at t = 0: p_world = R(pitch) p + (0, lift)."""

    pitch_rad: float
    lift_m: float

    def point(self, p: tuple[float, float] | np.ndarray) -> np.ndarray:
        c, s = math.cos(self.pitch_rad), math.sin(self.pitch_rad)
        x, z = float(p[0]), float(p[1])
        return np.array([c * x - s * z, s * x + c * z + self.lift_m])

    def points(self, pts: np.ndarray) -> np.ndarray:
        c, s = math.cos(self.pitch_rad), math.sin(self.pitch_rad)
        rot = np.array([[c, -s], [s, c]])
        placed: np.ndarray = np.asarray(pts, dtype=float) @ rot.T + np.array([0.0, self.lift_m])
        return placed

    def poses(self, poses: np.ndarray) -> np.ndarray:
        out = np.array(poses, dtype=float)
        out[:, :2] = self.points(out[:, :2])
        out[:, 2] += self.pitch_rad
        return out


def ground_height_m(rig: VehicleRig, x_m: np.ndarray | float) -> np.ndarray:
    """Undisturbed ground surface height (m) at ``x_m``: flat, or a hard road's profile (held at its ends)."""
    terrain = rig.terrain
    x = np.asarray(x_m, dtype=float)
    if isinstance(terrain, HardRoad) and terrain.profile:
        return np.asarray(profile_height_m(terrain.profile, x, NUMPY_OPS), dtype=float)
    return np.full_like(x, terrain.surface_z_m)


def contact_offset_m(rig: VehicleRig) -> float:
    """Belt centre line to the ground contact: half the belt, plus the lugs on a hard road."""
    lugs = rig.track_system.track.lug_height_m if rig.terrain.kind == "hard_road" else 0.0
    return joint_radius_m(rig.track_system) + lugs


def _gaps(rig: VehicleRig, wrap: TrackWrap, pitch: float) -> tuple[float, float]:
    """(lowest track gap, front gap) above the ground for a pitch and no lift (m)."""
    place = Placement(pitch, 0.0)
    joints = place.points(wrap.joints)
    track = float(np.min(joints[:, 1] - contact_offset_m(rig) - ground_height_m(rig, joints[:, 0])))
    front = place.point(rig.front.center)
    front_gap = float(front[1] - rig.front.radius_m - ground_height_m(rig, front[0]))
    return track, front_gap


def place_on_ground(rig: VehicleRig, wrap: TrackWrap) -> Placement:
    """The pitch and lift that make the track and the front touch the ground; refuse a lifted start."""

    def mismatch(pitch: float) -> float:
        track, front = _gaps(rig, wrap, pitch)
        return front - track

    lo, hi = -PITCH_BRACKET_RAD, PITCH_BRACKET_RAD
    if mismatch(lo) * mismatch(hi) > 0:
        raise VehicleStartError(
            "front", "no pitch within +-20 deg lets the track and the front skis/wheels rest on the ground"
        )
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if mismatch(lo) * mismatch(mid) <= 0:
            hi = mid
        else:
            lo = mid
    pitch = 0.5 * (lo + hi)
    track, _ = _gaps(rig, wrap, pitch)
    if rig.start_height_m > RESTING_TOLERANCE_M:
        raise VehicleStartError(
            "start_height_m",
            f"the vehicle does not rest on the ground at the start: its lowest point is "
            f"{rig.start_height_m * 1e3:.1f} mm above it (at most {RESTING_TOLERANCE_M * 1e3:.1f} mm)",
        )
    return Placement(pitch_rad=pitch, lift_m=-track + rig.start_height_m)
