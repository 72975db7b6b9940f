"""Compiled force log of the vehicle's own force elements (numba), for the loss budget (``losses.py``).

Exudyn plane (X, Y) = telasto (x, z), SI. A body point is given by its node's ODE2 index and its position in
the body frame (nominal geometry minus the body's nominal cm; the node's angle = reference + q). The
functions write the generalized forces (X, Y, moment about the node) the elements' dissipative parts set on
each node into the vehicle's force log (``kernel_base.log_generalized``; a record's node is the node's first
ODE2 index), from which ``audit_kernel.settle_step`` takes their work over the step as Velocity Verlet does
it. Nothing here changes a force: the elements are Exudyn connectors, compiled connectors or loads set
elsewhere, and these rows repeat their laws. The connectors are evaluated at the state of the step's force
call, the end position q(n+1) with the half-step velocity (q(n+1) - q(n)) / h; the held loads are logged as
they are set for the next call.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from telasto.sim.kernel_base import log_generalized

# point rows (isotropic bushing dampers between two body points; a spring-damper line; a one-sided stop)
R_I, R_IX, R_IY, R_J, R_JX, R_JY, R_C, R_SLOT, R_K, R_L0, R_SENSE = range(11)
N_ROW = 11
# slider rows (a rigid-body spring-damper from an anchor point on one body to another body's node: the front
# suspension, the tensioner): damping and stiffness along the anchor marker's x and y (its frame: the body's,
# turned by S_PHI), the spring's rest offset in that frame
S_CHASSIS, S_AX, S_AY, S_FRONT, S_CX, S_CY, S_SLOT, S_PHI, S_KX, S_KY = range(10)
N_SLIDER = 10
# load rows: node, X force, Y force, moment (held since their last update), slot
LD_NODE, LD_FX, LD_FY, LD_M, LD_SLOT = range(5)
# slots of the snow's segment loads, from the first snow slot (see ``log_held``)
SNOW_NORMAL, SNOW_SHEAR, SNOW_BULLDOZING = range(3)
# a road law's parameters (``audit_rows.road_params``; ``road.RoadLaw``): flat height (surface + offset),
# the offset on a profile, k, the IMPACT damping and its depth, mu_s, mu_d, the stiction and friction speeds
RP_FLAT_Z, RP_OFFSET, RP_K, RP_C, RP_DEPTH, RP_MU_S, RP_MU_D, RP_V_S, RP_V_F = range(9)
N_ROAD = 9


@njit(cache=True)
def point_state(
    q: np.ndarray, qt: np.ndarray, ref: np.ndarray, i: int, lx: float, ly: float
) -> tuple[float, float, float, float, float, float]:
    """World (x, y, vx, vy) of the body point (lx, ly) of the node whose ODE2 coordinates start at ``i``, and
    its arm (rx, ry) from the node (world); ``ref[i]``: that node's reference coordinates (``ref`` is indexed
    by ODE2 index)."""
    a = ref[i, 2] + q[i + 2]
    c, s = math.cos(a), math.sin(a)
    rx, ry = c * lx - s * ly, s * lx + c * ly
    w = qt[i + 2]
    return ref[i, 0] + q[i] + rx, ref[i, 1] + q[i + 1] + ry, qt[i] - w * ry, qt[i + 1] + w * rx, rx, ry


@njit(cache=True, inline="always")
def _log_pair(
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
    slot: int,
    i: int,
    rix: float,
    riy: float,
    j: int,
    rjx: float,
    rjy: float,
    fx: float,
    fy: float,
) -> None:
    """Force (fx, fy) on node j at arm (rjx, rjy), its reaction on node i at arm (rix, riy)."""
    rec_i, rec_f, rs = log
    log_generalized(rec_i, rec_f, rs, slot, j, fx, fy, rjx * fy - rjy * fx)
    log_generalized(rec_i, rec_f, rs, slot, i, -fx, -fy, -(rix * fy - riy * fx))


@njit(cache=True)
def log_bushings(
    q: np.ndarray, qt: np.ndarray, ref: np.ndarray, rows: np.ndarray, log: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> None:
    """Isotropic dampers -c (v_j - v_i) between two body points (the linkage's revolute bushings)."""
    for k in range(rows.shape[0]):
        r = rows[k]
        i, j = int(r[R_I]), int(r[R_J])
        _, _, vix, viy, rix, riy = point_state(q, qt, ref, i, r[R_IX], r[R_IY])
        _, _, vjx, vjy, rjx, rjy = point_state(q, qt, ref, j, r[R_JX], r[R_JY])
        c = r[R_C]
        _log_pair(log, int(r[R_SLOT]), i, rix, riy, j, rjx, rjy, -c * (vjx - vix), -c * (vjy - viy))


@njit(cache=True)
def _line(
    q: np.ndarray, qt: np.ndarray, ref: np.ndarray, r: np.ndarray
) -> tuple[float, float, float, float, float, float, float, float]:
    """(length, rate of change, unit vector i -> j (x, y), arms of i and j) of the row's line."""
    xi, yi, vix, viy, rix, riy = point_state(q, qt, ref, int(r[R_I]), r[R_IX], r[R_IY])
    xj, yj, vjx, vjy, rjx, rjy = point_state(q, qt, ref, int(r[R_J]), r[R_JX], r[R_JY])
    dx, dy = xj - xi, yj - yi
    length = max(math.sqrt(dx * dx + dy * dy), 1e-12)
    ux, uy = dx / length, dy / length
    return length, ux * (vjx - vix) + uy * (vjy - viy), ux, uy, rix, riy, rjx, rjy


@njit(cache=True)
def log_lines(
    q: np.ndarray, qt: np.ndarray, ref: np.ndarray, rows: np.ndarray, log: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> None:
    """Spring-dampers (their damper c L') and one-sided stops (``R_SENSE`` +1 tension, -1 compression: the
    force of ``limits.one_sided_force_n`` less its spring k (L - L0) while engaged), tension pulling j to i."""
    for k in range(rows.shape[0]):
        r = rows[k]
        length, rate, ux, uy, rix, riy, rjx, rjy = _line(q, qt, ref, r)
        if r[R_SENSE] == 0.0:
            tension = r[R_C] * rate
        else:
            stretch = length - r[R_L0]
            if not (stretch > 0.0 if r[R_SENSE] > 0.0 else stretch < 0.0):
                continue
            force = r[R_K] * stretch + r[R_C] * rate
            force = max(force, 0.0) if r[R_SENSE] > 0.0 else min(force, 0.0)
            tension = force - r[R_K] * stretch
        if tension != 0.0:
            _log_pair(log, int(r[R_SLOT]), int(r[R_I]), rix, riy, int(r[R_J]), rjx, rjy, -tension * ux, -tension * uy)


@njit(cache=True)
def log_sliders(
    q: np.ndarray, qt: np.ndarray, ref: np.ndarray, rows: np.ndarray, log: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> None:
    """The front slider's dampers: -(c_x vx' e_x + c_y vy' e_y) on the front node, vx', vy' its velocity
    relative to the chassis' anchor point in the anchor's frame (the rigid-body spring-damper's frame); the
    reaction at the anchor. Rows without damping (the tensioner's spring) log nothing."""
    for k in range(rows.shape[0]):
        r = rows[k]
        if r[S_CX] == 0.0 and r[S_CY] == 0.0:
            continue
        ic, jf = int(r[S_CHASSIS]), int(r[S_FRONT])
        _, _, vax, vay, rax, ray = point_state(q, qt, ref, ic, r[S_AX], r[S_AY])
        a = ref[ic, 2] + q[ic + 2] + r[S_PHI]
        c, s = math.cos(a), math.sin(a)
        dvx, dvy = qt[jf] - vax, qt[jf + 1] - vay
        f_along, f_across = -r[S_CX] * (c * dvx + s * dvy), -r[S_CY] * (-s * dvx + c * dvy)
        fx, fy = c * f_along - s * f_across, s * f_along + c * f_across
        _log_pair(log, int(r[S_SLOT]), ic, rax, ray, jf, 0.0, 0.0, fx, fy)


@njit(cache=True)
def log_held(
    loads: np.ndarray,
    seg0: int,
    state: np.ndarray,
    r_j: float,
    snow_slot: int,
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """The held loads of the next step: each load row's force at its node and moment, and with ``snow_slot``
    >= 0 the snow's segment loads (``state``: ``snow_kernel`` columns S_A, S_PUSH, S_SHEAR, S_CAPPED = 0, 4, 5,
    6), split: the pressure N n, n = (-sin a, cos a) the belt normal at the update's angle a (through the node:
    no moment), and the shear -S t at the outer point, moment -S r_j, as ``snow:bulldozing`` where the
    grouser cap held it, else ``snow:shear``."""
    rec_i, rec_f, rs = log
    for k in range(loads.shape[0]):
        r = loads[k]
        log_generalized(rec_i, rec_f, rs, int(r[LD_SLOT]), int(r[LD_NODE]), r[LD_FX], r[LD_FY], r[LD_M])
    if snow_slot < 0:
        return
    for m in range(state.shape[0]):
        i = seg0 + 3 * m
        ca, sa = math.cos(state[m, 0]), math.sin(state[m, 0])
        push, shear = state[m, 4], state[m, 5]
        if push != 0.0:
            log_generalized(rec_i, rec_f, rs, snow_slot + SNOW_NORMAL, i, -push * sa, push * ca, 0.0)
        if shear != 0.0:
            slot = snow_slot + (SNOW_BULLDOZING if state[m, 6] > 0.0 else SNOW_SHEAR)
            log_generalized(rec_i, rec_f, rs, slot, i, -shear * ca, -shear * sa, -shear * r_j)


@njit(cache=True, inline="always")
def _step01(r: float) -> float:
    return r * r * (3.0 - 2.0 * r)


@njit(cache=True)
def road_law(
    par: np.ndarray, xs: np.ndarray, zs: np.ndarray, x: float, z: float, vx: float, vz: float
) -> tuple[float, float, float, float, float]:
    """``road.RoadLaw.force`` compiled for one point (the same formulas; ``tests/vehicle/test_force_log.py``
    holds them equal): (normal force, friction force, unit normal x, z) and the penetration (m); the profile
    (xs ascending, zs) piecewise linear and held at its ends, none: flat."""
    h, slope = par[RP_FLAT_Z], 0.0
    if xs.shape[0] > 0:
        h = zs[0] + par[RP_OFFSET]
        for k in range(xs.shape[0] - 1):
            if xs[k + 1] > xs[k]:
                rate = (zs[k + 1] - zs[k]) / (xs[k + 1] - xs[k])
                h += rate * (min(max(x, xs[k]), xs[k + 1]) - xs[k])
                if xs[k] < x <= xs[k + 1]:
                    slope += rate
    norm = math.sqrt(1.0 + slope * slope)
    nx, nz = -slope / norm, 1.0 / norm
    pen = (h - z) * nz
    if pen <= 0.0:
        return 0.0, 0.0, nx, nz, pen
    ramp = min(max(pen / par[RP_DEPTH], 0.0), 1.0)
    normal = max(par[RP_K] * pen - par[RP_C] * _step01(ramp) * (vx * nx + vz * nz), 0.0)
    slip = vx * nz - vz * nx  # along the tangent (nz, -nx)
    speed, v_s = abs(slip), par[RP_V_S]
    span = max(par[RP_V_F] - v_s, 1e-9)
    fade = _step01(min(max((speed - v_s) / span, 0.0), 1.0))
    mu = par[RP_MU_S] * min(speed / v_s, 1.0) + (par[RP_MU_D] - par[RP_MU_S]) * fade
    sign = 1.0 if slip > 0.0 else (-1.0 if slip < 0.0 else 0.0)
    return normal, -sign * mu * normal, nx, nz, pen


@njit(cache=True)
def log_road(
    q: np.ndarray,
    v: np.ndarray,
    seg_ref: np.ndarray,
    seg0: int,
    r_j: float,
    track: np.ndarray,
    front: np.ndarray,
    xs: np.ndarray,
    zs: np.ndarray,
    front_at: np.ndarray,
    slots: np.ndarray,
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """The road's forces on the segments' contact points (the outer surface's middle, node + r_j (sin a,
    -cos a)) and the front wheel's lowest point (``front_at``: its node's ODE2 index, reference x, y, radius),
    at the state (q, v), normal and friction parts under ``slots`` (``audit_rows.ROAD_NAMES`` order)."""
    rec_i, rec_f, rs = log
    for m in range(seg_ref.shape[0]):
        i = seg0 + 3 * m
        a = seg_ref[m, 2] + q[i + 2]
        rx, ry = r_j * math.sin(a), -r_j * math.cos(a)
        x, z = seg_ref[m, 0] + q[i] + rx, seg_ref[m, 1] + q[i + 1] + ry
        normal, friction, nx, nz, pen = road_law(track, xs, zs, x, z, v[i] - v[i + 2] * ry, v[i + 1] + v[i + 2] * rx)
        if pen > 0.0:
            _log_road_point(rec_i, rec_f, rs, slots[0], slots[1], i, rx, ry, normal, friction, nx, nz)
    i, radius = int(front_at[0]), front_at[3]
    x, z = front_at[1] + q[i], front_at[2] + q[i + 1] - radius
    normal, friction, nx, nz, pen = road_law(front, xs, zs, x, z, v[i] + v[i + 2] * radius, v[i + 1])
    if pen > 0.0:
        _log_road_point(rec_i, rec_f, rs, slots[2], slots[3], i, 0.0, -radius, normal, friction, nx, nz)


@njit(cache=True, inline="always")
def _log_road_point(
    rec_i: np.ndarray,
    rec_f: np.ndarray,
    rs: np.ndarray,
    slot_n: int,
    slot_t: int,
    i: int,
    rx: float,
    ry: float,
    normal: float,
    friction: float,
    nx: float,
    nz: float,
) -> None:
    """A road force at arm (rx, ry) from node i: its normal part under ``slot_n``, its friction under ``slot_t``."""
    fx, fy = normal * nx, normal * nz
    log_generalized(rec_i, rec_f, rs, slot_n, i, fx, fy, rx * fy - ry * fx)
    fx, fy = friction * nz, -friction * nx
    log_generalized(rec_i, rec_f, rs, slot_t, i, fx, fy, rx * fy - ry * fx)


@njit(cache=True)
def log_connectors(
    q: np.ndarray,
    q_prev: np.ndarray,
    h: float,
    ref: np.ndarray,
    bushings: np.ndarray,
    lines: np.ndarray,
    sliders: np.ndarray,
    v_half: np.ndarray,
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """The connectors' dissipative forces at the state of the step's call: the end position ``q`` and the
    half-step velocity (q - q_prev) / h, written into ``v_half`` (one call: the per-step cost is the calls')."""
    for k in range(q.shape[0]):
        v_half[k] = (q[k] - q_prev[k]) / h
    log_bushings(q, v_half, ref, bushings, log)
    log_lines(q, v_half, ref, lines, log)
    log_sliders(q, v_half, ref, sliders, log)


@njit(cache=True)
def elastic_energy_j(
    q: np.ndarray, ref: np.ndarray, bushings: np.ndarray, lines: np.ndarray, sliders: np.ndarray
) -> float:
    """Elastic energy (J) in the bushings (1/2 k d^2, ``R_K``), the spring-dampers (1/2 k (L - L0)^2), the
    engaged one-sided stops and the sliders' springs (their offset from the anchor, in the anchor's frame)."""
    zero = np.zeros_like(q)
    energy = 0.0
    for k in range(bushings.shape[0]):
        r = bushings[k]
        xi, yi = point_state(q, zero, ref, int(r[R_I]), r[R_IX], r[R_IY])[:2]
        xj, yj = point_state(q, zero, ref, int(r[R_J]), r[R_JX], r[R_JY])[:2]
        energy += 0.5 * r[R_K] * ((xj - xi) ** 2 + (yj - yi) ** 2)
    for k in range(lines.shape[0]):
        r = lines[k]
        stretch = _line(q, zero, ref, r)[0] - r[R_L0]
        if r[R_SENSE] == 0.0 or (stretch > 0.0 if r[R_SENSE] > 0.0 else stretch < 0.0):
            energy += 0.5 * r[R_K] * stretch * stretch
    for k in range(sliders.shape[0]):
        r = sliders[k]
        ic, jf = int(r[S_CHASSIS]), int(r[S_FRONT])
        xa, ya = point_state(q, zero, ref, ic, r[S_AX], r[S_AY])[:2]
        a = ref[ic, 2] + q[ic + 2] + r[S_PHI]
        c, s = math.cos(a), math.sin(a)
        dx, dy = ref[jf, 0] + q[jf] - xa, ref[jf, 1] + q[jf + 1] - ya
        along, across = c * dx + s * dy, -s * dx + c * dy
        energy += 0.5 * (r[S_KX] * along * along + r[S_KY] * across * across)
    return energy


def warm_up() -> None:
    """Compile (or load from numba's cache) the force log's functions once."""
    from telasto.sim.kernel_base import new_log

    q, ref, log = np.zeros(3), np.zeros((3, 3)), new_log(4)
    rows, sliders = np.zeros((0, N_ROW)), np.zeros((0, N_SLIDER))
    log_connectors(q, q, 1.0, ref, rows, rows, sliders, np.zeros(3), log)
    log_held(np.zeros((0, 5)), 0, np.zeros((1, 7)), 0.01, 0, log)
    par = np.ones(N_ROAD)
    log_road(q, q, ref[:1], 0, 0.01, par, par, np.zeros(0), np.zeros(0), np.zeros(4), np.zeros(4, np.int64), log)
    elastic_energy_j(q, ref, rows, rows, sliders)


if __name__ == "__main__":
    warm_up()
