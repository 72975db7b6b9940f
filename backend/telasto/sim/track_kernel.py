"""The compiled track element's force kernel: segment joints, bending springs and the track's contacts.

One call computes every generalized force of the track element from the system state (Exudyn plane X, Y;
angles about +Z; SI units). It is compiled by numba, because the same forces as separate Exudyn items
(Cartesian joint springs and GeneralContact) cost about 80 % of a type-1 step, most of it in recomputing
each body's rotation for every marker and in the contact search tree (docs/validation.md, numerics).

Nodes are the element's own list: ``idx[j]`` is node j's first ODE2 index in the system vector, ``ref[j]``
its reference coordinates (X, Y, angle); node -1 is the ground. The force laws are those of
``telasto.sim.contacts`` (Exudyn's GeneralContact): linear penalty k * penetration + d * penetration rate,
acting only while it presses, and Coulomb friction regularised linearly below ``v_reg``.

Loss budget: every call also ADDS the power (W) each law absorbs into ``power`` (``TrackElement.power``; the
recorder divides by the calls of a step and integrates over the window, ``sim/losses.py``). Slots 0-2 are the
belt's joint losses along and across the belt and in bending (its dampers or, hysteretic, its Maxwell
dashpots: ``chain_kernel.py``); a contact row's ``slot`` column names
the pair of slots of its normal force (the power the normal force absorbs, -F_n v_n: its damping, and the
elastic energy lost when the force is cut while still penetrating) and of its friction (F_t v_t). Bearing rows
only account: the bearings are Exudyn connectors, their forces are not computed here.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from telasto.sim.chain_kernel import P_BENDING as P_BENDING  # the slots, re-exported
from telasto.sim.chain_kernel import P_JOINT_ACROSS as P_JOINT_ACROSS
from telasto.sim.chain_kernel import P_JOINT_ALONG as P_JOINT_ALONG
from telasto.sim.chain_kernel import chain_forces as joint_forces
from telasto.sim.chain_kernel import new_memory
from telasto.sim.kernel_base import apply_force as _apply
from telasto.sim.kernel_base import log_force, new_log, node_states
from telasto.sim.kernel_base import point_velocity as _point_velocity
from telasto.sim.tooth_kernel import TOOTH_EDGE, TOOTH_LAW, TOOTH_NODE, TOOTH_SLOT, tooth_forces

# column layout of the holder circles and the rail line segments (float arrays, one row per item)
C_NODE, C_X, C_Y, C_RADIUS, C_K, C_D, C_MU, C_SLOT = range(8)
L_NODE, L_AX, L_AY, L_BX, L_BY, L_K, L_D, L_MU, L_GROUP, L_SLOT = range(10)
# bearing rows: node, anchor node (-1 ground), damping along / across the anchor-frame axis e, e (anchor frame),
# friction torque, its proportional zone (rad/s), slot (damping; friction at slot + 1)
B_NODE, B_ANCHOR, B_C_ALONG, B_C_ACROSS, B_EX, B_EY, B_TORQUE, B_ZONE, B_SLOT = range(9)
# slots 0-2 (the belt's joints along and across the belt, its bending): written by chain_kernel.chain_forces


@njit(cache=True, inline="always")  # no call and no reference counts of its arrays
def _contact(
    out: np.ndarray,
    s: np.ndarray,
    seg_node: int,
    cx: float,
    cy: float,
    r: float,
    holder: int,
    hx: float,
    hy: float,
    reach: float,
    k: float,
    d: float,
    mu: float,
    v_reg: float,
    power: np.ndarray,
    slot: int,
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """Sphere (centre c, radius r, on ``seg_node``) against the holder point h at contact distance ``reach``;
    the power its normal force and its friction absorb into ``power[slot]`` and ``power[slot + 1]``, and both
    forces into the force log ``log`` (``kernel_base.log_force``) under those slots."""
    dx, dy = cx - hx, cy - hy
    dist = math.sqrt(dx * dx + dy * dy)
    gap = dist - reach
    if gap >= 0.0 or dist <= 0.0:
        return
    nx, ny = dx / dist, dy / dist  # from the holder to the sphere
    px, py = cx - r * nx, cy - r * ny  # contact point on the sphere's surface
    vsx, vsy = _point_velocity(s, seg_node, px, py)
    vhx, vhy = _point_velocity(s, holder, px, py)
    vx, vy = vsx - vhx, vsy - vhy
    vn = vx * nx + vy * ny
    fn = -k * gap - d * vn
    if fn <= 0.0:  # the damping would pull: no contact force (GeneralContact's keepContactWhilePenetrating=False)
        return
    tx, ty = vx - vn * nx, vy - vn * ny
    vt = math.sqrt(tx * tx + ty * ty)
    fx, fy = fn * nx, fn * ny
    power[slot] -= fn * vn
    rec_i, rec_f, rs = log
    log_force(rec_i, rec_f, rs, slot, s, seg_node, px, py, fx, fy, 0.0)
    log_force(rec_i, rec_f, rs, slot, s, holder, px, py, -fx, -fy, 0.0)
    if vt > 0.0:
        ft = mu * fn * min(vt / v_reg, 1.0) / vt
        fx -= ft * tx
        fy -= ft * ty
        power[slot + 1] += ft * vt * vt
        log_force(rec_i, rec_f, rs, slot + 1, s, seg_node, px, py, -ft * tx, -ft * ty, 0.0)
        log_force(rec_i, rec_f, rs, slot + 1, s, holder, px, py, ft * tx, ft * ty, 0.0)
    _apply(out, s, seg_node, px, py, fx, fy)
    _apply(out, s, holder, px, py, -fx, -fy)


@njit(cache=True)
def _circle_center(s: np.ndarray, row: np.ndarray) -> tuple[float, float]:
    node = int(row[C_NODE])
    if node < 0:
        return row[C_X], row[C_Y]
    c, sn = s[node, 6], s[node, 7]
    return s[node, 0] + c * row[C_X] - sn * row[C_Y], s[node, 1] + sn * row[C_X] + c * row[C_Y]


@njit(cache=True)
def _line_points(s: np.ndarray, row: np.ndarray) -> tuple[float, float, float, float]:
    node = int(row[L_NODE])
    if node < 0:
        return row[L_AX], row[L_AY], row[L_BX], row[L_BY]
    c, sn, ox, oy = s[node, 6], s[node, 7], s[node, 0], s[node, 1]
    return (
        ox + c * row[L_AX] - sn * row[L_AY],
        oy + sn * row[L_AX] + c * row[L_AY],
        ox + c * row[L_BX] - sn * row[L_BY],
        oy + sn * row[L_BX] + c * row[L_BY],
    )


@njit(cache=True)
def contact_forces(
    s: np.ndarray,
    out: np.ndarray,
    seg: np.ndarray,
    sphere: np.ndarray,
    circles: np.ndarray,
    lines: np.ndarray,
    n_groups: int,
    v_reg: float,
    power: np.ndarray,
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """Every segment's joint sphere against the holder circles and, per rail polyline, its closest segment.

    ``sphere`` = [half pitch h (the sphere sits at the front joint, local -h), sphere radius] and optionally
    [drive every, free circles]: with several bodies per pitch only every n-th joint (the belt's pitch joints)
    meets the sprocket teeth; the others meet only the first ``free circles`` rows (the wheels and the rim)."""
    h, r = sphere[0], sphere[1]
    every = int(sphere[2]) if sphere.shape[0] > 3 else 1
    n_free = int(sphere[3]) if sphere.shape[0] > 3 else circles.shape[0]
    centres = np.empty((circles.shape[0], 2))
    for j in range(circles.shape[0]):
        centres[j, 0], centres[j, 1] = _circle_center(s, circles[j])
    ends = np.empty((lines.shape[0], 5))  # end points and 1 / length^2
    for j in range(lines.shape[0]):
        ends[j, 0], ends[j, 1], ends[j, 2], ends[j, 3] = _line_points(s, lines[j])
        ends[j, 4] = 1.0 / ((ends[j, 2] - ends[j, 0]) ** 2 + (ends[j, 3] - ends[j, 1]) ** 2)
    best = np.empty((n_groups, 4))  # per polyline: squared distance, closest point, line row
    for m in range(seg.shape[0]):
        i = seg[m]
        cx, cy = s[i, 0] - h * s[i, 6], s[i, 1] - h * s[i, 7]
        for j in range(circles.shape[0] if m % every == 0 else n_free):
            reach = circles[j, C_RADIUS] + r
            if abs(cx - centres[j, 0]) < reach and abs(cy - centres[j, 1]) < reach:
                row = circles[j]
                _contact(
                    out,
                    s,
                    i,
                    cx,
                    cy,
                    r,
                    int(row[C_NODE]),
                    centres[j, 0],
                    centres[j, 1],
                    reach,
                    row[C_K],
                    row[C_D],
                    row[C_MU],
                    v_reg,
                    power,
                    int(row[C_SLOT]),
                    log,
                )
        best[:, 0] = np.inf
        for j in range(lines.shape[0]):
            ax, ay, bx, by = ends[j, 0], ends[j, 1], ends[j, 2], ends[j, 3]
            if min(ax, bx) - r > cx or cx > max(ax, bx) + r or min(ay, by) - r > cy or cy > max(ay, by) + r:
                continue  # the sphere is clear of this piece's box
            ex, ey = bx - ax, by - ay
            t = ((cx - ax) * ex + (cy - ay) * ey) * ends[j, 4]
            t = min(max(t, 0.0), 1.0)
            px, py = ax + t * ex, ay + t * ey
            dist2 = (cx - px) ** 2 + (cy - py) ** 2
            g = int(lines[j, L_GROUP])
            if dist2 < best[g, 0]:
                best[g, 0], best[g, 1], best[g, 2], best[g, 3] = dist2, px, py, j
        for g in range(n_groups):
            if best[g, 0] < r * r:
                row = int(best[g, 3])
                _contact(
                    out,
                    s,
                    i,
                    cx,
                    cy,
                    r,
                    int(lines[row, L_NODE]),
                    best[g, 1],
                    best[g, 2],
                    r,
                    lines[row, L_K],
                    lines[row, L_D],
                    lines[row, L_MU],
                    v_reg,
                    power,
                    int(lines[row, L_SLOT]),
                    log,
                )


@njit(cache=True)
def bearing_power(
    s: np.ndarray, bearings: np.ndarray, power: np.ndarray, log: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> None:
    """Add the power the holders' bearing dampers and bearing friction absorb (rows: ``B_*`` columns), and log
    the forces those Exudyn connectors set at this state (damping: slot, friction torque: slot + 1)."""
    rec_i, rec_f, rs = log
    for j in range(bearings.shape[0]):
        row = bearings[j]
        node, anchor = int(row[B_NODE]), int(row[B_ANCHOR])
        px, py = s[node, 0], s[node, 1]
        vax, vay = _point_velocity(s, anchor, px, py)
        vx, vy = s[node, 3] - vax, s[node, 4] - vay
        ex, ey = row[B_EX], row[B_EY]
        w = s[node, 5]
        if anchor >= 0:
            c, sn = s[anchor, 6], s[anchor, 7]
            ex, ey = c * row[B_EX] - sn * row[B_EY], sn * row[B_EX] + c * row[B_EY]
            w -= s[anchor, 5]
        along, across = vx * ex + vy * ey, vy * ex - vx * ey
        slot = int(row[B_SLOT])
        power[slot] += row[B_C_ALONG] * along * along + row[B_C_ACROSS] * across * across
        f_along, f_across = -row[B_C_ALONG] * along, -row[B_C_ACROSS] * across  # on the node
        fx, fy = f_along * ex - f_across * ey, f_along * ey + f_across * ex
        log_force(rec_i, rec_f, rs, slot, s, node, px, py, fx, fy, 0.0)
        log_force(rec_i, rec_f, rs, slot, s, anchor, px, py, -fx, -fy, 0.0)
        if row[B_TORQUE] > 0.0:
            torque = row[B_TORQUE] * min(abs(w) / row[B_ZONE], 1.0)
            power[slot + 1] += torque * abs(w)
            torque = -torque if w > 0.0 else torque  # against the relative spin
            log_force(rec_i, rec_f, rs, slot + 1, s, node, px, py, 0.0, 0.0, torque)
            log_force(rec_i, rec_f, rs, slot + 1, s, anchor, px, py, 0.0, 0.0, -torque)


@njit(cache=True)
def track_forces(
    q: np.ndarray,
    qt: np.ndarray,
    ref: np.ndarray,
    idx: np.ndarray,
    out: np.ndarray,
    seg: np.ndarray,
    bend_offsets: np.ndarray,
    chain: np.ndarray,
    sphere: np.ndarray,
    circles: np.ndarray,
    lines: np.ndarray,
    n_groups: int,
    v_reg: float,
    weight_n: float,
    seg_loads: np.ndarray,
    power: np.ndarray,
    bearings: np.ndarray,
    branches: np.ndarray,
    memory: np.ndarray,
    clock: np.ndarray,
    t: float,
    teeth: np.ndarray,
    tooth: np.ndarray,
    rec_i: np.ndarray,
    rec_f: np.ndarray,
    rec_state: np.ndarray,
) -> None:
    """All forces of the element at time ``t`` into ``out`` (3 per element node): the segments' weight
    ``weight_n`` along -Y and their loads ``seg_loads`` (n_seg, 3: X, Y, moment; the snow's, else zero), the
    chain (none if ``chain`` is empty; ``chain`` = [half pitch, joint laws], ``branches``, ``memory``,
    ``clock``: ``chain_kernel.chain_forces``), the contacts and the tooth profile (none if ``teeth`` is empty:
    ``teeth`` (n, 4, 2) the tooth polygons and ``tooth`` the rest, ``tooth_kernel.TOOTH_*``); the absorbed
    powers added into ``power``, the dissipative forces into the force log (``kernel_base.log_force``)."""
    out[:] = 0.0
    s = node_states(q, qt, ref, idx)
    log = (rec_i, rec_f, rec_state)
    for m in range(seg.shape[0]):
        k = 3 * seg[m]
        out[k] += seg_loads[m, 0]
        out[k + 1] += seg_loads[m, 1] - weight_n
        out[k + 2] += seg_loads[m, 2]
    if chain.shape[0] > 0:
        joint_forces(s, out, seg, bend_offsets, chain[0], chain[1:], branches, memory, clock, t, power, log)
    contact_forces(s, out, seg, sphere, circles, lines, n_groups, v_reg, power, log)
    bearing_power(s, bearings, power, log)
    if teeth.shape[0] > 0:
        edge, law = tooth[TOOTH_EDGE:TOOTH_LAW], tooth[TOOTH_LAW:]
        tooth_forces(s, out, power, int(tooth[TOOTH_SLOT]), seg, edge, int(tooth[TOOTH_NODE]), teeth, law, v_reg, log)


def no_teeth() -> tuple[np.ndarray, np.ndarray]:
    """``track_forces``'s teeth arguments for no tooth profile."""
    return np.zeros((0, 4, 2)), np.zeros(11)


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernel once, so that a first run does not pay ~3 s for it."""
    n = 1
    track_forces(
        np.zeros(3 * n),
        np.zeros(3 * n),
        np.zeros((n, 3)),
        np.zeros(n, dtype=np.int64),
        np.zeros(3 * n),
        np.zeros(n, dtype=np.int64),
        np.zeros(n),
        np.zeros(7),
        np.array([0.01, 0.01]),
        np.zeros((0, 8)),
        np.zeros((0, 10)),
        1,
        0.1,
        0.0,
        np.zeros((n, 3)),
        np.zeros(3),
        np.zeros((0, 9)),
        np.ones((10, 1)),
        *new_memory(n, 1),
        0.0,
        *no_teeth(),
        *new_log(1),
    )


if __name__ == "__main__":
    warm_up()
