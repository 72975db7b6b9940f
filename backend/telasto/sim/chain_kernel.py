"""The compiled track element's segment joints (numba): joint-frame springs with viscous or hysteretic loss.

Each joint joins the rear joint point (+h) of segment a to the front joint point (-h) of its successor b
(Exudyn plane X, Y; angles about +Z; SI). Its frame is the bisector of the two segments' axes, at angle
theta_m = (theta_a + theta_b) / 2: e along the belt, n across it. Deformations: stretch u = d.e, shear
v = d.n (d = front_b - rear_a) and bending phi = theta_b - theta_a + offset (zero on a straight run).

Laws (``params`` = [k_long, c_long, k_shear, c_shear, k_bend, c_bend]): F_l = k_l u + c_l du/dt, F_s likewise,
M = k_b phi + c_b dphi/dt, plus for the hysteretic loss model the Maxwell branch stresses of ``rubber.py``
(``branches`` (10, n) rows: relaxation times; branch stiffnesses long, shear, bend; their dashpots k tau; the
inverses of those, 0 for none: ``chain.joint_frame_chain``). The force F_l e + F_s n acts at
the joint points, and each segment gets the moment -(F_l v - F_s u) / 2 of the turning frame, so that the
segments lose exactly the power F_l du/dt + F_s dv/dt + M dphi/dt the joint takes: the elastic part is the
gradient of (k_l u^2 + k_s v^2 + k_b phi^2) / 2 and the loss is all in the dampers or dashpots.

Branch memory (``memory`` (2, n_joints, 3 + 3 n_branches): row 0 the state at the last accepted step, row 1
the state at the latest call; per joint u, v, phi, then the stresses by direction) and ``clock`` = [time of
row 0, time of row 1, started, then the step factors' cache]: a call at a later time than row 1 first accepts
row 1 (Velocity Verlet calls once per step, at its end: each step is accepted; RK44's stages follow the stage
states), a call at the same time recomputes row 1 from row 0. The first call takes the current deformation as
relaxed (sigma = 0). The cache (``CLOCK_STATE`` on: the step dt its factors are for, then ``FACTOR_ROWS`` rows
of n_branches) spares a call the exponentials of a step it has seen: Velocity Verlet's step is the same in
99.9 % of its calls; a new dt recomputes them with the same formulas, so a result does not depend on it.

Numba caches ``track_kernel.track_forces`` by its own file only: after editing this file, touch
``track_kernel.py`` (or clear its ``__pycache__``) or a run keeps the previously compiled joints.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from telasto.sim.kernel_base import S_ON, S_POWER, log_dense

P_JOINT_ALONG, P_JOINT_ACROSS, P_BENDING = range(3)  # the loss budget's slots (track_element.FIXED_SLOTS)
CLOCK_STATE = 3  # clock[:3]: the times and the started flag (a warm start stores these); then the cache
# the cache's rows (each n_branches long): exp(-dt/tau), g, q (``_branch_force``), 1/dt (first column), and the
# branch stiffnesses times g along, across and in bending (the products the update needs, rounded as before)
F_DECAY, F_G, F_Q, F_INV_DT, F_KG = 0, 1, 2, 3, 4
FACTOR_ROWS = 7


@njit(cache=True)
def _advance_clock(clock: np.ndarray, memory: np.ndarray, t: float) -> bool:
    """Accept the last call's state when time moved on; True on the very first call (nothing to recall)."""
    if clock[2] == 0.0:
        clock[0], clock[1], clock[2] = t, t, 1.0
        return True
    if t > clock[1]:
        memory[0, :, :] = memory[1, :, :]
        clock[0], clock[1] = clock[1], t
    return False


@njit(cache=True, inline="always")  # no call and no reference counts of its arrays
def _branch_force(
    memory: np.ndarray,
    m: int,
    j: int,
    x: float,
    first: bool,
    branches: np.ndarray,
    clock: np.ndarray,
    power: np.ndarray,
    want_power: bool,
) -> float:
    """Sum of direction j's branch stresses of joint m at deformation x (trial row updated); adds to
    ``power[j]`` (if ``want_power``) the dashpots' power sigma^2 / c (c = k tau), averaged over the step since
    the accepted state (exact for the deformation linear in the step, closed form; the audit multiplies it by
    the step).

    The step's factors per branch (``clock``'s cache, ``_step_factors``): exp(-dt/tau), g = tau (1 - exp(-dt/tau))
    / dt, q = tau (1 - exp(-2 dt/tau)) / (2 dt) (for dt = 0: 1, 1, 1) and 1 / dt (0 for dt = 0). With the rate
    r = dx / dt and the stress a constant rate tends to, c r, the mean of sigma(s)^2 / c is
    c r^2 + 2 (sigma0 - c r) r g + (sigma0 - c r)^2 q / c."""
    nb = branches.shape[1]
    if first:
        memory[0, m, j] = x
        memory[1, m, j] = x
        return 0.0
    dx = x - memory[0, m, j]  # (no array views here: each would cost a reference count per call)
    f = CLOCK_STATE + 1  # the cache's first factor
    inv_dt = clock[f + F_INV_DT * nb]
    rate = dx * inv_dt
    memory[1, m, j] = x
    total, loss = 0.0, 0.0
    base = 3 + j * nb
    if inv_dt > 0.0:
        for i in range(nb):
            sigma0 = memory[0, m, base + i]
            sigma = clock[f + F_DECAY * nb + i] * sigma0 + clock[f + (F_KG + j) * nb + i] * dx
            memory[1, m, base + i] = sigma
            total += sigma
            if want_power:
                c = branches[4 + j, i]
                a = sigma0 - c * rate
                g, q = clock[f + F_G * nb + i], clock[f + F_Q * nb + i]
                loss += c * rate * rate + 2.0 * a * rate * g + a * a * q * branches[7 + j, i]
    else:
        for i in range(nb):
            sigma = memory[0, m, base + i] + branches[1 + j, i] * dx  # no time to relax: the branch springs
            memory[1, m, base + i] = sigma
            total += sigma
            loss += sigma * sigma * branches[7 + j, i]
    power[j] += loss
    return total


@njit(cache=True)
def _step_factors(branches: np.ndarray, dt: float, clock: np.ndarray) -> None:
    """The per-branch factors of ``_branch_force`` for the step dt (s) into ``clock``'s cache, unless they are
    those of dt already."""
    if clock[CLOCK_STATE] == dt:
        return
    nb = branches.shape[1]
    f = CLOCK_STATE + 1
    clock[f : f + FACTOR_ROWS * nb] = 1.0
    clock[f + F_INV_DT * nb] = 0.0
    if dt > 0.0:
        clock[f + F_INV_DT * nb] = 1.0 / dt
        for i in range(nb):
            x = dt / branches[0, i]
            clock[f + F_DECAY * nb + i] = math.exp(-x)
            clock[f + F_G * nb + i] = -math.expm1(-x) / x
            clock[f + F_Q * nb + i] = -math.expm1(-2.0 * x) / (2.0 * x)
    for j in range(3):
        for i in range(nb):
            clock[f + (F_KG + j) * nb + i] = branches[1 + j, i] * clock[f + F_G * nb + i]
    clock[CLOCK_STATE] = dt


@njit(cache=True, inline="always")  # no call and no reference counts of its arrays
def _apply(out: np.ndarray, s: np.ndarray, node: int, px: float, py: float, fx: float, fy: float, m: float) -> None:
    """Add force (fx, fy) at world point (px, py) and the moment m to segment node ``node``."""
    out[3 * node] += fx
    out[3 * node + 1] += fy
    out[3 * node + 2] += (px - s[node, 0]) * fy - (py - s[node, 1]) * fx + m


@njit(cache=True)
def chain_forces(
    s: np.ndarray,
    out: np.ndarray,
    seg: np.ndarray,
    bend_offsets: np.ndarray,
    half: float,
    params: np.ndarray,
    branches: np.ndarray,
    memory: np.ndarray,
    clock: np.ndarray,
    t: float,
    power: np.ndarray,
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """Joint forces of the closed chain ``seg`` (node states ``s`` from ``kernel_base.node_states``) into
    ``out`` (3 per node); dissipated power (W) added to ``power`` slots 0 (along), 1 (across), 2 (bending), and
    the non-elastic part of each joint's force (its dampers and branches) into the force log ``log``."""
    k_l, c_l, k_s, c_s, k_b, c_b = params[0], params[1], params[2], params[3], params[4], params[5]
    nb = branches.shape[1]
    first = _advance_clock(clock, memory, t) if nb > 0 else False
    if nb > 0:
        _step_factors(branches, t - clock[0], clock)
    want = log[2][S_POWER] != 0
    n = seg.shape[0]
    for m in range(n):
        a, b = seg[m], seg[(m + 1) % n]
        rx, ry = s[a, 0] + half * s[a, 6], s[a, 1] + half * s[a, 7]  # rear joint of a
        fx, fy = s[b, 0] - half * s[b, 6], s[b, 1] - half * s[b, 7]  # front joint of b
        dx, dy = fx - rx, fy - ry
        wa, wb = s[a, 5], s[b, 5]
        ddx = s[b, 3] - wb * (fy - s[b, 1]) - (s[a, 3] - wa * (ry - s[a, 1]))  # d(d)/dt
        ddy = s[b, 4] + wb * (fx - s[b, 0]) - (s[a, 4] + wa * (rx - s[a, 0]))
        ex, ey = s[a, 6] + s[b, 6], s[a, 7] + s[b, 7]
        norm = math.sqrt(ex * ex + ey * ey)
        ex, ey = ex / norm, ey / norm  # the bisector: at angle (theta_a + theta_b) / 2
        u, v = dx * ex + dy * ey, -dx * ey + dy * ex
        w_m = 0.5 * (wa + wb)
        du, dv = ddx * ex + ddy * ey + w_m * v, -ddx * ey + ddy * ex - w_m * u  # rates in the turning frame
        phi, dphi = s[b, 2] - s[a, 2] + bend_offsets[m], wb - wa
        power[P_JOINT_ALONG] += c_l * du * du
        power[P_JOINT_ACROSS] += c_s * dv * dv
        power[P_BENDING] += c_b * dphi * dphi
        b_l = b_s = b_b = 0.0  # the branches' stresses (x + 0.0 is x: the sums below round as before)
        if nb > 0:
            b_l = _branch_force(memory, m, 0, u, first, branches, clock, power, want)
            b_s = _branch_force(memory, m, 1, v, first, branches, clock, power, want)
            b_b = _branch_force(memory, m, 2, phi, first, branches, clock, power, want)
        f_l, f_s, moment = k_l * u + c_l * du + b_l, k_s * v + c_s * dv + b_s, k_b * phi + c_b * dphi + b_b
        if log[2][S_ON] != 0:
            _log_joint(log, s, a, b, rx, ry, fx, fy, ex, ey, u, v, c_l * du + b_l, c_s * dv + b_s, c_b * dphi + b_b)
        gx, gy = f_l * ex - f_s * ey, f_l * ey + f_s * ex
        frame = -0.5 * (f_l * v - f_s * u)
        _apply(out, s, a, rx, ry, gx, gy, frame + moment)
        _apply(out, s, b, fx, fy, -gx, -gy, frame - moment)


@njit(cache=True, inline="always")
def _log_joint(
    log: tuple[np.ndarray, np.ndarray, np.ndarray],
    s: np.ndarray,
    a: int,
    b: int,
    rx: float,
    ry: float,
    fx: float,
    fy: float,
    ex: float,
    ey: float,
    u: float,
    v: float,
    d_l: float,
    d_s: float,
    d_b: float,
) -> None:
    """Log joint a-b's non-elastic forces d_l (along), d_s (across), d_b (bending moment) as ``chain_forces``
    applies them: at the rear joint (rx, ry) of a and the front joint (fx, fy) of b, with the frame moments."""
    _, rec_f, rs = log
    n = s.shape[0]
    gx, gy, frame = d_l * ex, d_l * ey, -0.5 * d_l * v
    log_dense(rec_f, rs, n, P_JOINT_ALONG, s, a, rx, ry, gx, gy, frame)
    log_dense(rec_f, rs, n, P_JOINT_ALONG, s, b, fx, fy, -gx, -gy, frame)
    gx, gy, frame = -d_s * ey, d_s * ex, 0.5 * d_s * u
    log_dense(rec_f, rs, n, P_JOINT_ACROSS, s, a, rx, ry, gx, gy, frame)
    log_dense(rec_f, rs, n, P_JOINT_ACROSS, s, b, fx, fy, -gx, -gy, frame)
    log_dense(rec_f, rs, n, P_BENDING, s, a, rx, ry, 0.0, 0.0, d_b)
    log_dense(rec_f, rs, n, P_BENDING, s, b, fx, fy, 0.0, 0.0, -d_b)


def new_memory(n_joints: int, n_branches: int) -> tuple[np.ndarray, np.ndarray]:
    """Zeroed (memory, clock) arrays of ``chain_forces`` for a chain of ``n_joints`` joints (the clock's cache
    empty: a step dt of -1)."""
    clock = np.zeros(CLOCK_STATE + 1 + FACTOR_ROWS * n_branches)
    clock[CLOCK_STATE] = -1.0
    return np.zeros((2, n_joints, 3 + 3 * n_branches)), clock
