"""The sprocket teeth's compiled force law: tooth flanks (convex polygons on the sprocket) against the rounded
edges of the segments' tooth holes (circles on the segments' axes), Exudyn plane X, Y, SI units.

Geometry: ``telasto.sim.sprocket``. Law: Adams IMPACT as the thesis uses it (5.8, eq. 20): normal force
k d^e plus a damping ramped in over ``penetration_depth_m``, acting only while it presses, and Coulomb
friction regularised linearly below ``v_reg``. IMPACT itself (not the linear law of the other contacts) because
a tooth carries the belt pull: 1.5 kN on one flank is 2.8 mm deep on k d^1.5 (k = 1e7), but 6.8 mm on the
linear law fitted at 0.5 mm, deeper than the 5 mm edge radius. The depth is signed (a circle whose centre has
crossed into the tooth is pushed out through the nearest flank), so a deep contact cannot flip its normal.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from telasto.sim.kernel_base import apply_force as _apply
from telasto.sim.kernel_base import log_force
from telasto.sim.kernel_base import point_velocity as _point_velocity

# tooth law parameters, one float array
T_K, T_EXP, T_CMAX, T_DEPTH, T_MU = range(5)
# the track kernel's ``tooth`` array: [sprocket node, loss slot, edge (4: ``tooth_forces``), law (5: T_*)]
TOOTH_NODE, TOOTH_SLOT, TOOTH_EDGE, TOOTH_LAW = 0, 1, 2, 6


@njit(cache=True)
def polygon_gap(px: float, py: float, poly: np.ndarray) -> tuple[float, float, float, float, float]:
    """Signed distance of point p from the convex counter-clockwise polygon ``poly`` (k, 2) (negative
    inside), the outward unit normal at the closest boundary point, and that point."""
    n = poly.shape[0]
    inside, best_s, best_k = True, -np.inf, 0
    for k in range(n):
        ax, ay = poly[k, 0], poly[k, 1]
        bx, by = poly[(k + 1) % n, 0], poly[(k + 1) % n, 1]
        length = math.hypot(bx - ax, by - ay)
        nx, ny = (by - ay) / length, -(bx - ax) / length
        s = nx * (px - ax) + ny * (py - ay)
        if s > 0.0:
            inside = False
        if s > best_s:
            best_s, best_k = s, k
    if inside:
        k = best_k
        ax, ay = poly[k, 0], poly[k, 1]
        bx, by = poly[(k + 1) % n, 0], poly[(k + 1) % n, 1]
        length = math.hypot(bx - ax, by - ay)
        nx, ny = (by - ay) / length, -(bx - ax) / length
        return best_s, nx, ny, px - best_s * nx, py - best_s * ny
    best_d2, qx, qy = np.inf, 0.0, 0.0
    for k in range(n):
        ax, ay = poly[k, 0], poly[k, 1]
        ex, ey = poly[(k + 1) % n, 0] - ax, poly[(k + 1) % n, 1] - ay
        t = min(max(((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
        cx, cy = ax + t * ex, ay + t * ey
        d2 = (px - cx) ** 2 + (py - cy) ** 2
        if d2 < best_d2:
            best_d2, qx, qy = d2, cx, cy
    dist = math.sqrt(best_d2)
    return dist, (px - qx) / dist, (py - qy) / dist, qx, qy


@njit(cache=True, inline="always")  # no call and no reference counts of its arrays
def _impact(
    out: np.ndarray,
    power: np.ndarray,
    slot: int,
    s: np.ndarray,
    seg_node: int,
    holder: int,
    px: float,
    py: float,
    nx: float,
    ny: float,
    depth: float,
    law: np.ndarray,
    v_reg: float,
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """IMPACT at the contact point p (on the holder's surface), normal n from the holder to the segment; its
    normal force and friction logged under ``slot`` and ``slot + 1`` (``kernel_base.log_force``)."""
    vsx, vsy = _point_velocity(s, seg_node, px, py)
    vhx, vhy = _point_velocity(s, holder, px, py)
    vx, vy = vsx - vhx, vsy - vhy
    vn = vx * nx + vy * ny  # > 0: separating
    ramp = min(depth / law[T_DEPTH], 1.0)
    damping = law[T_CMAX] * ramp * ramp * (3.0 - 2.0 * ramp)  # Adams STEP from 0 to c_max over the depth
    fn = law[T_K] * depth ** law[T_EXP] - damping * vn
    if fn <= 0.0:  # the damping would pull: no contact force
        return
    power[slot] += -fn * vn  # as the other contacts (track_kernel): damping plus elastic energy not given back
    tx, ty = vx - vn * nx, vy - vn * ny
    vt = math.sqrt(tx * tx + ty * ty)
    fx, fy = fn * nx, fn * ny
    rec_i, rec_f, rs = log
    log_force(rec_i, rec_f, rs, slot, s, seg_node, px, py, fx, fy, 0.0)
    log_force(rec_i, rec_f, rs, slot, s, holder, px, py, -fx, -fy, 0.0)
    if vt > 0.0:
        ft = law[T_MU] * fn * min(vt / v_reg, 1.0)
        fx -= ft * tx / vt
        fy -= ft * ty / vt
        power[slot + 1] += ft * vt
        log_force(rec_i, rec_f, rs, slot + 1, s, seg_node, px, py, -ft * tx / vt, -ft * ty / vt, 0.0)
        log_force(rec_i, rec_f, rs, slot + 1, s, holder, px, py, ft * tx / vt, ft * ty / vt, 0.0)
    _apply(out, s, seg_node, px, py, fx, fy)
    _apply(out, s, holder, px, py, -fx, -fy)


@njit(cache=True)
def tooth_forces(
    s: np.ndarray,
    out: np.ndarray,
    power: np.ndarray,
    slot: int,
    seg: np.ndarray,
    edge: np.ndarray,
    sprocket: int,
    teeth: np.ndarray,
    law: np.ndarray,
    v_reg: float,
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """Every segment's two tooth-hole edges against every tooth of the sprocket (node ``sprocket``).

    ``edge`` = [offset of each edge centre from the segment centre along its axis, edge radius, smallest and
    largest distance of a segment centre from the sprocket centre at which its edges can reach a tooth];
    ``teeth`` (n, 4, 2): the tooth polygons in the sprocket's node frame."""
    off, r = edge[0], edge[1]
    ox, oy, c, sn = s[sprocket, 0], s[sprocket, 1], s[sprocket, 6], s[sprocket, 7]
    world = np.empty_like(teeth)
    bound = np.zeros((teeth.shape[0], 3))  # per tooth a circle around its corners: centre, radius + edge radius
    for j in range(teeth.shape[0]):
        for k in range(teeth.shape[1]):
            world[j, k, 0] = ox + c * teeth[j, k, 0] - sn * teeth[j, k, 1]
            world[j, k, 1] = oy + sn * teeth[j, k, 0] + c * teeth[j, k, 1]
            bound[j, 0] += world[j, k, 0] / teeth.shape[1]
            bound[j, 1] += world[j, k, 1] / teeth.shape[1]
        for k in range(teeth.shape[1]):
            bound[j, 2] = max(bound[j, 2], math.hypot(world[j, k, 0] - bound[j, 0], world[j, k, 1] - bound[j, 1]))
        bound[j, 2] += r
    for m in range(seg.shape[0]):
        i = seg[m]
        dist = math.hypot(s[i, 0] - ox, s[i, 1] - oy)
        if not edge[2] <= dist <= edge[3]:
            continue  # the segment is off the sprocket (or its state was not computed: nan)
        for side in (-1.0, 1.0):
            px, py = s[i, 0] + side * off * s[i, 6], s[i, 1] + side * off * s[i, 7]
            for j in range(world.shape[0]):
                if (px - bound[j, 0]) ** 2 + (py - bound[j, 1]) ** 2 >= bound[j, 2] ** 2:
                    continue  # clear of this tooth (the cheap test that keeps the polygon test to one or two)
                gap, nx, ny, qx, qy = polygon_gap(px, py, world[j])
                if gap < r:
                    _impact(out, power, slot, s, i, sprocket, qx, qy, nx, ny, r - gap, law, v_reg, log)
