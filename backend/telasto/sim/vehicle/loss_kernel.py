"""Compiled power accounting of the vehicle's own force elements (numba), for the loss budget (``losses.py``).

Exudyn plane (X, Y) = telasto (x, z), SI. A body point is given by its node's ODE2 index and its position in
the body frame (nominal geometry minus the body's nominal cm; the node's angle = reference + q). Every
function ADDS the power (W) an element absorbs from the vehicle into ``power[slot]``; nothing here changes a
force: the elements are Exudyn connectors, compiled connectors or loads set elsewhere, and these rows repeat
their laws' dissipative parts only.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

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
# slots of the snow's segment loads (see ``segment_power``)
SNOW_NORMAL, SNOW_SHEAR, SNOW_BULLDOZING = range(3)


@njit(cache=True)
def point_state(
    q: np.ndarray, qt: np.ndarray, ref: np.ndarray, i: int, lx: float, ly: float
) -> tuple[float, float, float, float]:
    """World (x, y, vx, vy) of the body point (lx, ly) of the node whose ODE2 coordinates start at ``i``;
    ``ref[i]``: that node's reference coordinates (``ref`` is indexed by ODE2 index)."""
    a = ref[i, 2] + q[i + 2]
    c, s = math.cos(a), math.sin(a)
    rx, ry = c * lx - s * ly, s * lx + c * ly
    w = qt[i + 2]
    return ref[i, 0] + q[i] + rx, ref[i, 1] + q[i + 1] + ry, qt[i] - w * ry, qt[i + 1] + w * rx


@njit(cache=True)
def bushing_power(q: np.ndarray, qt: np.ndarray, ref: np.ndarray, rows: np.ndarray, power: np.ndarray) -> None:
    """Isotropic dampers c |v_j - v_i|^2 between two body points (the linkage's revolute bushings)."""
    for k in range(rows.shape[0]):
        r = rows[k]
        _, _, vix, viy = point_state(q, qt, ref, int(r[R_I]), r[R_IX], r[R_IY])
        _, _, vjx, vjy = point_state(q, qt, ref, int(r[R_J]), r[R_JX], r[R_JY])
        dvx, dvy = vjx - vix, vjy - viy
        power[int(r[R_SLOT])] += r[R_C] * (dvx * dvx + dvy * dvy)


@njit(cache=True)
def _line(q: np.ndarray, qt: np.ndarray, ref: np.ndarray, r: np.ndarray) -> tuple[float, float]:
    """(length, rate of change) of the line between the row's two body points."""
    xi, yi, vix, viy = point_state(q, qt, ref, int(r[R_I]), r[R_IX], r[R_IY])
    xj, yj, vjx, vjy = point_state(q, qt, ref, int(r[R_J]), r[R_JX], r[R_JY])
    dx, dy = xj - xi, yj - yi
    length = max(math.sqrt(dx * dx + dy * dy), 1e-12)
    return length, (dx * (vjx - vix) + dy * (vjy - viy)) / length


@njit(cache=True)
def line_power(q: np.ndarray, qt: np.ndarray, ref: np.ndarray, rows: np.ndarray, power: np.ndarray) -> None:
    """Spring-dampers (c L'^2) and one-sided stops (``R_SENSE`` +1 tension, -1 compression: the force of
    ``limits.one_sided_force_n`` times L', less the rate of its spring's elastic energy while engaged)."""
    for k in range(rows.shape[0]):
        r = rows[k]
        length, rate = _line(q, qt, ref, r)
        slot = int(r[R_SLOT])
        if r[R_SENSE] == 0.0:
            power[slot] += r[R_C] * rate * rate
            continue
        stretch = length - r[R_L0]
        engaged = stretch > 0.0 if r[R_SENSE] > 0.0 else stretch < 0.0
        if not engaged:
            continue
        force = r[R_K] * stretch + r[R_C] * rate
        force = max(force, 0.0) if r[R_SENSE] > 0.0 else min(force, 0.0)
        power[slot] += force * rate - r[R_K] * stretch * rate


@njit(cache=True)
def slider_power(q: np.ndarray, qt: np.ndarray, ref: np.ndarray, rows: np.ndarray, power: np.ndarray) -> None:
    """The front slider's dampers: c_x vx'^2 + c_y vy'^2 of the front node relative to the chassis' anchor
    point, in the chassis frame (the rigid-body spring-damper's frame)."""
    for k in range(rows.shape[0]):
        r = rows[k]
        ic, jf = int(r[S_CHASSIS]), int(r[S_FRONT])
        _, _, vax, vay = point_state(q, qt, ref, ic, r[S_AX], r[S_AY])
        a = ref[ic, 2] + q[ic + 2] + r[S_PHI]
        c, s = math.cos(a), math.sin(a)
        dvx, dvy = qt[jf] - vax, qt[jf + 1] - vay
        along, across = c * dvx + s * dvy, -s * dvx + c * dvy
        power[int(r[S_SLOT])] += r[S_CX] * along * along + r[S_CY] * across * across


@njit(cache=True)
def load_power(qt: np.ndarray, rows: np.ndarray, power: np.ndarray) -> None:
    """Power a held load (force at the node, moment) takes from its body: -(F . v + M omega)."""
    for k in range(rows.shape[0]):
        r = rows[k]
        i = int(r[LD_NODE])
        power[int(r[LD_SLOT])] -= r[LD_FX] * qt[i] + r[LD_FY] * qt[i + 1] + r[LD_M] * qt[i + 2]


@njit(cache=True)
def segment_power(
    qt: np.ndarray,
    seg0: int,
    state: np.ndarray,
    r_j: float,
    i_a: int,
    i_push: int,
    i_shear: int,
    i_capped: int,
    slot0: int,
    power: np.ndarray,
) -> None:
    """Power the snow takes from the segments through its held loads, split: the pressure (normal) force
    -N (v . n), n = (-sin a, cos a) the belt normal at the update's angle a (it passes through the node: no
    moment), and the shear force -S t with its moment -S r_j, S (v . t + omega r_j) (the belt's slip over
    the snow), as ``snow:bulldozing`` where the grouser cap held it, else ``snow:shear``."""
    for m in range(state.shape[0]):
        i = seg0 + 3 * m
        a = state[m, i_a]
        ca, sa = math.cos(a), math.sin(a)
        vx, vy, w = qt[i], qt[i + 1], qt[i + 2]
        power[slot0 + SNOW_NORMAL] -= state[m, i_push] * (-sa * vx + ca * vy)
        shear = state[m, i_shear] * (ca * vx + sa * vy + w * r_j)
        power[slot0 + (SNOW_BULLDOZING if state[m, i_capped] > 0.0 else SNOW_SHEAR)] += shear


@njit(cache=True)
def vehicle_power(
    q: np.ndarray,
    qt: np.ndarray,
    ref: np.ndarray,
    bushings: np.ndarray,
    lines: np.ndarray,
    sliders: np.ndarray,
    loads: np.ndarray,
    seg0: int,
    state: np.ndarray,
    r_j: float,
    snow_slot: int,
    power: np.ndarray,
) -> None:
    """All of the above in one call (the per-step cost is the calls'): ``power`` is overwritten; the snow's
    segment loads only with ``snow_slot`` >= 0 (``state``: ``snow_kernel`` columns S_A, S_PUSH, S_SHEAR,
    S_CAPPED = 0, 4, 5, 6)."""
    power[:] = 0.0
    bushing_power(q, qt, ref, bushings, power)
    line_power(q, qt, ref, lines, power)
    slider_power(q, qt, ref, sliders, power)
    load_power(qt, loads, power)
    if snow_slot >= 0:
        segment_power(qt, seg0, state, r_j, 0, 4, 5, 6, snow_slot, power)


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
        xi, yi, _, _ = point_state(q, zero, ref, int(r[R_I]), r[R_IX], r[R_IY])
        xj, yj, _, _ = point_state(q, zero, ref, int(r[R_J]), r[R_JX], r[R_JY])
        energy += 0.5 * r[R_K] * ((xj - xi) ** 2 + (yj - yi) ** 2)
    for k in range(lines.shape[0]):
        r = lines[k]
        stretch = _line(q, zero, ref, r)[0] - r[R_L0]
        if r[R_SENSE] == 0.0 or (stretch > 0.0 if r[R_SENSE] > 0.0 else stretch < 0.0):
            energy += 0.5 * r[R_K] * stretch * stretch
    for k in range(sliders.shape[0]):
        r = sliders[k]
        ic, jf = int(r[S_CHASSIS]), int(r[S_FRONT])
        xa, ya, _, _ = point_state(q, zero, ref, ic, r[S_AX], r[S_AY])
        a = ref[ic, 2] + q[ic + 2] + r[S_PHI]
        c, s = math.cos(a), math.sin(a)
        dx, dy = ref[jf, 0] + q[jf] - xa, ref[jf, 1] + q[jf + 1] - ya
        along, across = c * dx + s * dy, -s * dx + c * dy
        energy += 0.5 * (r[S_KX] * along * along + r[S_KY] * across * across)
    return energy


def warm_up() -> None:
    """Compile (or load from numba's cache) the accounting once."""
    q, ref, power = np.zeros(3), np.zeros((3, 3)), np.zeros(4)
    bushing_power(q, q, ref, np.zeros((0, N_ROW)), power)
    line_power(q, q, ref, np.zeros((0, N_ROW)), power)
    slider_power(q, q, ref, np.zeros((0, N_SLIDER)), power)
    elastic_energy_j(q, ref, np.zeros((0, N_ROW)), np.zeros((0, N_ROW)), np.zeros((0, N_SLIDER)))
    load_power(q, np.zeros((0, 5)), power)
    segment_power(q, 0, np.zeros((1, 7)), 0.01, 0, 4, 5, 6, 0, power)
    vehicle_power(
        q,
        q,
        ref,
        np.zeros((0, N_ROW)),
        np.zeros((0, N_ROW)),
        np.zeros((0, N_SLIDER)),
        np.zeros((0, 5)),
        0,
        np.zeros((1, 7)),
        0.01,
        0,
        power,
    )


if __name__ == "__main__":
    warm_up()
