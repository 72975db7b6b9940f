"""The loss audit's compiled step (numba): each logged force's work over a step, as the integrator does it.

Exudyn's explicit Velocity Verlet evaluates the forces once per step, at the end position q(n+1) with the
half-step velocity v(n) + h a(n) / 2, and closes the step with v(n+1) = v(n) + h (a(n) + a(n+1)) / 2. With a
constant mass matrix M (2D rigid bodies), the kinetic energy then changes over the step by exactly
(v(n+1) - v(n)) . M (v(n+1) + v(n)) / 2 = h / 4 (F(n) + F(n+1)) . (v(n) + v(n+1)), summed over the forces:
that is the work each force does in the scheme. Accounting a law's loss as this work, with its generalized
forces of two consecutive calls (the force log, ``kernel_base.log_force``) and the end-of-step velocities,
closes the budget up to the conservative forces' trapezoid error, O(h^2); the power evaluated with the
half-step velocity leaves an error of order h (docs/physics.md, loss budget).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from telasto.sim.kernel_base import S_BUFFER, S_COUNT0


@njit(cache=True, inline="always")
def _work(rec_f: np.ndarray, b: int, row: int, i: int, v_prev: np.ndarray, v: np.ndarray) -> float:
    """Logged force row ``row`` of buffer b dotted with v_prev + v at the node's first index i."""
    work: float = (
        rec_f[b, row, 0] * (v_prev[i] + v[i])
        + rec_f[b, row, 1] * (v_prev[i + 1] + v[i + 1])
        + rec_f[b, row, 2] * (v_prev[i + 2] + v[i + 2])
    )
    return work


@njit(cache=True)
def settle_step(
    rec_i: np.ndarray,
    rec_f: np.ndarray,
    rs: np.ndarray,
    idx: np.ndarray,
    v_prev: np.ndarray,
    v: np.ndarray,
    quarter_step_s: float,
    energy_j: np.ndarray,
) -> None:
    """Add to ``energy_j[slot]`` the work (J) the logged forces of the last two calls take from the system over
    the step from the end-of-step velocities ``v_prev`` to ``v`` (system ODE2 vectors; ``idx``: each element
    node's first index), h / 4 (F(n) + F(n+1)) . (v(n) + v(n+1)) with ``quarter_step_s`` = h / 4 (0: the step
    only turns the buffers). Then the latest call's buffer becomes the previous one, the other is emptied for
    the next call. The caller moves ``v`` into ``v_prev`` after settling all its logs over the same step."""
    n_dense = rec_f.shape[1] - rec_i.shape[1]
    n_nodes = n_dense // 3
    if quarter_step_s != 0.0:
        for b in range(2):
            for slot in range(3 if n_nodes > 0 else 0):  # the belt's dense rows
                for node in range(n_nodes):
                    energy_j[slot] -= quarter_step_s * _work(rec_f, b, slot * n_nodes + node, idx[node], v_prev, v)
            for r in range(rs[S_COUNT0 + b]):
                work = _work(rec_f, b, n_dense + r, idx[rec_i[b, r, 1]], v_prev, v)
                energy_j[rec_i[b, r, 0]] -= quarter_step_s * work
    other = 1 - rs[S_BUFFER]
    rs[S_BUFFER] = other
    rs[S_COUNT0 + other] = 0
    rec_f[other, :n_dense, :] = 0.0
