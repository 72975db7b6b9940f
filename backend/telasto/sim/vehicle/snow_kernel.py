"""The compiled soft-snow update (numba): track segments and skis, with the terrain memory (the rut).

Exudyn plane (X, Y) = telasto (x, z), angles about +Z, SI units. A segment at angle a has its outer-surface
point at its node + (r_j sin a, -r_j cos a) (r_j: half the belt thickness), its outward normal
(sin a, -cos a) (down on the lower run) and its tangent (cos a, sin a). The formulas are ``telasto.terra``'s
own functions, compiled from their one source (``register_jitable`` below): Bekker pressure (eq. 6) and
compaction resistance, Janosi-Hanamoto shear (eq. 10) and Terzaghi's grouser force (eq. 16). This module
holds only how they are applied: the memory pressure, the shear displacement each segment accumulates, the
grouser cap and the rut it leaves (``ground.SnowGround`` documents the model). It replaces a numpy update
that cost ~120 us per refresh, a third of a snow run (docs/vehicle.md, speed).

numba's cache keys a compiled function on its own file only: after editing ``telasto.terra`` delete
``__pycache__/snow_kernel*.nb*`` (``tests/vehicle/test_snow_kernel.py`` fails on a stale cache).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numba.extending import register_jitable

from telasto.terra import grousers, relations

for _formula in (
    relations.bekker_modulus,
    relations.bekker_pressure_pa,
    relations.compaction_resistance_n,
    relations.shear_strength_pa,
    relations.janosi_hanamoto_shear_pa,
    grousers.flow_value,
    grousers.grouser_force_per_width_n_per_m,
):
    register_jitable(_formula)  # callable from compiled code; the Python function is unchanged

# layout of the parameter vector (one float array; see ``snow_params``)
(
    P_N,
    P_KC,
    P_KPHI,
    P_C,
    P_PHI,
    P_K,
    P_GAMMA,
    P_SURFACE,
    P_REBOUND,
    P_X0,
    P_CELL,
    P_RJ,
    P_HALF,
    P_WIDTH,
    P_AREA,
    P_LUG,
    P_BULLDOZE,
    P_SKI_MU,
) = range(18)
N_PARAMS = 18
# per-segment state of the last update (what the outputs and the loss budget read): angle, outer point x,
# depth, slip speed, the normal (pressure) force and the shear force (N), 1 where the grouser cap holds it
S_A, S_BX, S_DEPTH, S_VT, S_PUSH, S_SHEAR, S_CAPPED = range(7)
N_STATE = 7


@njit(cache=True)
def _cell(par: np.ndarray, n_cells: int, x: float) -> int:
    k = int((x - par[P_X0]) / par[P_CELL])
    return min(max(k, 0), n_cells - 1)


@njit(cache=True)
def memory_pressure_one(par: np.ndarray, rut: np.ndarray, x: float, depth: float, width: float) -> float:
    """Bekker pressure at sinkage ``depth`` where it is deeper than the rut remembered at ``x``; above the
    rut the elastic unload line over the rebound depth; 0 above the snow surface."""
    if depth <= 0.0:
        return 0.0
    n, kc, kphi = par[P_N], par[P_KC], par[P_KPHI]
    remembered = rut[_cell(par, rut.shape[0], x)]
    if depth >= remembered:
        return float(relations.bekker_pressure_pa(depth, width, n, kc, kphi))
    unload = min(max(1.0 - (remembered - depth) / par[P_REBOUND], 0.0), 1.0)
    return float(relations.bekker_pressure_pa(remembered, width, n, kc, kphi)) * unload


@njit(cache=True)
def memory_pressure(par: np.ndarray, rut: np.ndarray, x: np.ndarray, depth: np.ndarray, width: float) -> np.ndarray:
    """``memory_pressure_one`` element-wise (Pa)."""
    p = np.empty(x.shape[0])
    for m in range(x.shape[0]):
        p[m] = memory_pressure_one(par, rut, x[m], depth[m], width)
    return p


@njit(cache=True)
def remember(par: np.ndarray, rut: np.ndarray, bx: float, bz: float, tx: float, tz: float, half: float) -> None:
    """Keep the deepest sinkage reached under a pressing piece of length 2 ``half`` centred at (bx, bz) along
    the tangent (tx, tz), sampled at the rut's cell size."""
    for off in np.arange(-half, half + 1e-12, par[P_CELL]):
        depth = par[P_SURFACE] - (bz + off * tz)
        k = _cell(par, rut.shape[0], bx + off * tx)
        if depth > rut[k]:
            rut[k] = depth


@njit(cache=True)
def remember_all(par: np.ndarray, rut: np.ndarray, points: np.ndarray, tangents: np.ndarray, half: float) -> None:
    """``remember`` for each row of ``points`` (k, 2) with its unit tangent (k, 2)."""
    for m in range(points.shape[0]):
        remember(par, rut, points[m, 0], points[m, 1], tangents[m, 0], tangents[m, 1], half)


@njit(cache=True)
def ski_forces(
    par: np.ndarray, count: float, width: float, length: float, z: float, vx: float
) -> tuple[float, float, float]:
    """(X, Y, friction X) force of the snow on ``count`` ski plates (``width`` x ``length`` m) whose running
    surface is at height ``z``, moving at ``vx``: Bekker pressure on the plates (Y); against the motion
    Bekker's compaction resistance plus the running surface's kinetic friction mu x the normal load (X, its
    friction part repeated), both regularised over 0.1 m/s (a standing sled sees no chattering drag)."""
    depth = par[P_SURFACE] - z
    if depth <= 0.0:
        return 0.0, 0.0, 0.0
    n, kc, kphi = par[P_N], par[P_KC], par[P_KPHI]
    lift = count * width * length * float(relations.bekker_pressure_pa(depth, width, n, kc, kphi))
    drag = count * float(relations.compaction_resistance_n(depth, width, n, kc, kphi))
    sense = min(max(-vx / 0.1, -1.0), 1.0)
    friction = par[P_SKI_MU] * lift * sense
    return drag * sense + friction, lift, friction


@njit(cache=True)
def _shear_n(par: np.ndarray, p: float, j: float) -> tuple[float, float]:
    """(Janosi-Hanamoto shear force on one segment, capped at the grouser force when the lugs bulldoze (N);
    1.0 when the cap holds it, else 0.0)."""
    tau = relations.janosi_hanamoto_shear_pa(p, abs(j), par[P_C], par[P_PHI], par[P_K])
    shear = tau * par[P_AREA]
    if par[P_BULLDOZE] > 0.0:  # a lug pushing its own wedge cannot pass more than its passive force
        cap = grousers.grouser_force_per_width_n_per_m(par[P_LUG], par[P_GAMMA], p, par[P_C], par[P_PHI])
        if cap * par[P_WIDTH] < shear:
            return cap * par[P_WIDTH], 1.0
    return shear, 0.0


@njit(cache=True)
def segment_snow(
    q: np.ndarray,
    qt: np.ndarray,
    seg0: int,
    ref: np.ndarray,
    par: np.ndarray,
    rut: np.ndarray,
    j: np.ndarray,
    contact: np.ndarray,
    dt: float,
    loads: np.ndarray,
    state: np.ndarray,
) -> None:
    """Snow loads on the n segments (coordinates ``q[seg0 + 3 m ...]`` added to ``ref[m]``) into ``loads``
    (n, 3: X, Y force and the moment about the node); updates j, the contact flags, ``state`` and the rut.
    Every pressure uses the rut as it was before this update."""
    r_j = par[P_RJ]
    for m in range(ref.shape[0]):
        i = seg0 + 3 * m
        a = ref[m, 2] + q[i + 2]
        sa, ca = math.sin(a), math.cos(a)
        bx, bz = ref[m, 0] + q[i] + r_j * sa, ref[m, 1] + q[i + 1] - r_j * ca
        depth = par[P_SURFACE] - bz
        p = memory_pressure_one(par, rut, bx, depth, par[P_WIDTH]) if ca > 0.5 else 0.0  # facing down
        # belt slip speed over the ground along the tangent: v . t + omega r_j (the outer surface's spin)
        v_t = qt[i] * ca + qt[i + 1] * sa + qt[i + 2] * r_j
        pressing = p > 0.0
        j[m] = ((j[m] if contact[m] else 0.0) + v_t * dt) if pressing else 0.0
        contact[m] = pressing
        push = p * par[P_AREA]
        shear, capped = _shear_n(par, p, j[m]) if pressing and j[m] != 0.0 else (0.0, 0.0)
        drag = math.copysign(shear, j[m])
        fx, fz = -push * sa - drag * ca, push * ca - drag * sa
        loads[m, 0], loads[m, 1] = fx, fz
        loads[m, 2] = r_j * sa * fz + r_j * ca * fx  # moment of the force at the outer point about the node
        state[m, S_A], state[m, S_BX], state[m, S_DEPTH], state[m, S_VT] = a, bx, depth, v_t
        state[m, S_PUSH], state[m, S_SHEAR], state[m, S_CAPPED] = push, drag, capped
    for m in range(ref.shape[0]):
        if contact[m]:
            a = state[m, S_A]
            remember(
                par, rut, state[m, S_BX], par[P_SURFACE] - state[m, S_DEPTH], math.cos(a), math.sin(a), par[P_HALF]
            )


def warm_up() -> None:
    """Compile (or load from numba's cache) the update once, so that a first snow run does not pay ~2 s."""
    par = np.zeros(N_PARAMS)
    par[P_N], par[P_CELL], par[P_REBOUND], par[P_K] = 1.0, 0.005, 0.005, 0.003
    segment_snow(
        np.zeros(3),
        np.zeros(3),
        0,
        np.zeros((1, 3)),
        par,
        np.zeros(2),
        np.zeros(1),
        np.zeros(1, dtype=np.bool_),
        0.0,
        np.zeros((1, 3)),
        np.zeros((1, N_STATE)),
    )
    memory_pressure(par, np.zeros(2), np.zeros(1), np.zeros(1), 1.0)
    remember_all(par, np.zeros(2), np.zeros((1, 2)), np.array([[1.0, 0.0]]), 0.0)
    ski_forces(par, 1.0, 1.0, 1.0, 0.0, 0.0)


if __name__ == "__main__":
    warm_up()
