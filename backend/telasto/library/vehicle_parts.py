"""Vehicle parts resolved from subsystem hardpoints and parameters: the belly, the travel and bump stops.

Side view (x-z plane) of the template frame in SI: a hardpoint's y is dropped. Helpers shared with
``to_vehicle`` (hardpoint and parameter look-up with errors naming the spec field) live here too.
"""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np

from telasto.library.resolve import ResolutionError, ResolvedSubsystem
from telasto.library.to_rig import MM_PER_M
from telasto.sim_contract.rig import Point2
from telasto.sim_contract.vehicle_rig import Belly, OneSidedStop

STOP_LEVER_M = 0.1  # a stop between coincident points acts along a line this long (see _closing_direction)


def xz(sub: ResolvedSubsystem, hardpoint: str) -> Point2:
    if hardpoint not in sub.hardpoints_mm:
        raise ResolutionError(f"subsystems.{sub.role}.hardpoints.{hardpoint}", "missing")
    x_mm, _, z_mm = sub.hardpoints_mm[hardpoint]
    return (x_mm / MM_PER_M, z_mm / MM_PER_M)


def xyz(sub: ResolvedSubsystem, hardpoint: str) -> np.ndarray:
    xz(sub, hardpoint)  # the same missing-hardpoint error
    point_m: np.ndarray = np.array(sub.hardpoints_mm[hardpoint], dtype=float) / MM_PER_M
    return point_m


def param(sub: ResolvedSubsystem, name: str) -> float:
    if name not in sub.parameters:
        raise ResolutionError(f"subsystems.{sub.role}.parameters.{name}", "missing")
    return sub.parameters[name]


BELLY_POINTS = ("hps_belly_front", "hps_belly_rear")


def belly(sub: ResolvedSubsystem) -> Belly | None:
    """The skid plate of a chassis that has both belly hardpoints (front, rear); none without them."""
    given = [n for n in BELLY_POINTS if n in sub.hardpoints_mm]
    if not given:
        return None
    if len(given) < len(BELLY_POINTS):
        missing = next(n for n in BELLY_POINTS if n not in given)
        raise ResolutionError(f"subsystems.{sub.role}.hardpoints.{missing}", "a belly needs both end points")
    return Belly(points=tuple(xz(sub, n) for n in BELLY_POINTS), width_m=param(sub, "belly_width_mm") / MM_PER_M)


def travel_stops(sub: ResolvedSubsystem) -> dict[str, Any]:
    """Front ski/wheel travel stops from the optional parameters (none when a template has no travel)."""
    p = sub.parameters
    bump, rebound = p.get("ski_bump_travel_mm"), p.get("ski_rebound_travel_mm")
    if bump is None and rebound is None:
        return {}
    return {
        "bump_travel_m": None if bump is None else bump / MM_PER_M,
        "rebound_travel_m": None if rebound is None else rebound / MM_PER_M,
        "stop_stiffness_n_per_m": param(sub, "travel_stop_stiffness_n_per_m"),
        "stop_damping_ns_per_m": p.get("travel_stop_damping_ns_per_m", 0.0),
    }


def coincide(sub: ResolvedSubsystem, a: str, b: str | None) -> bool:
    return b is not None and bool(np.allclose(xz(sub, a), xz(sub, b), atol=1e-9))


def stops(sub: ResolvedSubsystem, bodies: set[str]) -> tuple[OneSidedStop, ...]:
    """Bump stops whose two points coincide: compression stops, engaging after the clearance ``free_length``."""
    stops = []
    for name, el in sub.template.force_elements.items():
        if el.type != "bump_stop" or el.free_length is None or not coincide(sub, el.i_at, el.j_at):
            continue
        where = f"subsystems.{sub.role}.force_elements.{name}"
        if el.part_i not in bodies or el.part_j not in bodies:
            raise ResolutionError(where, f"joins parts {el.part_i}, {el.part_j} that are not linkage bodies")
        at = np.array(xz(sub, el.i_at))
        closing = _closing_direction(sub, el.part_i, el.part_j, at, where)
        stops.append(
            OneSidedStop(
                name=name,
                sense="compression",
                body_i=el.part_i,
                body_j=el.part_j,
                i_at=_point2(at + STOP_LEVER_M * closing),
                j_at=_point2(at),
                stiffness_n_per_m=param(sub, el.stiffness),
                damping_ns_per_m=0.0 if el.damping is None else param(sub, el.damping),
                free_length_m=STOP_LEVER_M - param(sub, el.free_length) / MM_PER_M,
            )
        )
    return tuple(stops)


def _point2(p: np.ndarray) -> Point2:
    return (float(p[0]), float(p[1]))


def _cross_z(r: np.ndarray) -> np.ndarray:
    """z x r in the side-view plane: the velocity of a point at r on a body turning at +1 rad/s."""
    return np.array([-r[1], r[0]])


def _closing_direction(sub: ResolvedSubsystem, base: str, follower: str, at: np.ndarray, where: str) -> np.ndarray:
    """Unit direction in which the stop point on ``follower`` moves relative to ``base`` in bump.

    Why: two coincident points give no line of sight. The follower (a swing) turns about its joint A with the
    base (an arm); with a coupler (the rails) and a rocker (the pull truss) joined to both they form a
    four-bar, one degree of freedom relative to the base, which the spring between base and coupler
    measures. Bump is the sense of that relative rotation that shortens the spring (planar velocities)."""
    joints = {frozenset((j.part_i, j.part_j)): np.array(xz(sub, j.at)) for j in sub.template.joints.values()}
    parts = sorted({p for pair in joints for p in pair})
    a = joints.get(frozenset((base, follower)))
    for coupler in parts:
        b = joints.get(frozenset((follower, coupler)))
        rockers = [
            r for r in parts if r != follower and {frozenset((base, r)), frozenset((r, coupler))} <= joints.keys()
        ]
        springs = [
            f
            for f in sub.template.force_elements.values()
            if f.type == "spring_damper" and {f.part_i, f.part_j} == {base, coupler} and f.j_at is not None
        ]
        if a is None or b is None or coupler == base or not rockers or not springs:
            continue
        p, q = joints[frozenset((base, rockers[0]))], joints[frozenset((rockers[0], coupler))]
        v_b = _cross_z(b - a)  # the follower turning at +1 rad/s about A, the base held
        omega = -float(v_b @ (q - p)) / float(_cross_z(q - b) @ (q - p))  # Q moves square to the rocker
        spring = springs[0]
        ends = (spring.i_at, cast(str, spring.j_at))
        u, d = (np.array(xz(sub, n)) for n in (ends if spring.part_i == base else ends[::-1]))
        rate = float((v_b + omega * _cross_z(d - b)) @ (d - u)) / float(np.linalg.norm(d - u))
        direction: np.ndarray = -math.copysign(1.0, rate) * _cross_z(at - a) / float(np.linalg.norm(at - a))
        return direction
    raise ResolutionError(
        where,
        "coincident stop points need a four-bar (arm, swing, rails, pull truss) with a spring between "
        "the arm and the rails to give the bump direction",
    )
