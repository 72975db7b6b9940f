"""Helpers the compiled track kernels share (numba): node states, applying a force, and logging it for the audit.

Exudyn plane X, Y; angles about +Z; SI units. Node -1 is the ground (no state, forces on it are dropped).

Force log (the loss budget's end-of-step accounting, ``sim/losses.py``): while it is on, every law also writes
the generalized force (X, Y, moment about the node) it sets on each node, tagged with its loss slot, into one
of two buffers (the call's and the previous call's). ``rec_f`` (2, 3 n + cap, 3): its first 3 n rows are
dense, row slot * n + node for the belt's slots 0-2 on the element's n nodes (every joint writes them:
summing in place is cheaper than a record each), then up to ``cap`` records, tagged by ``rec_i`` (2, cap, 2)
int [slot, node]; ``rec_state`` int [buffer being written, records in buffer 0, in buffer 1, on, records
dropped for lack of room (the audit raises on any: ``sim/losses.py``), power wanted: 0 when nobody reads the
``power`` slots (the log replaces them), which spares the Maxwell dashpots' closed-form power on every call].
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

S_BUFFER, S_COUNT0, S_COUNT1, S_ON, S_DROPPED, S_POWER = range(6)


@njit(cache=True)
def node_states(q: np.ndarray, qt: np.ndarray, ref: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Per node: X, Y, angle, vX, vY, omega, cos, sin (world, SI)."""
    n = idx.shape[0]
    s = np.empty((n, 8))
    for j in range(n):
        i = idx[j]
        s[j, 0] = ref[j, 0] + q[i]
        s[j, 1] = ref[j, 1] + q[i + 1]
        s[j, 2] = ref[j, 2] + q[i + 2]
        s[j, 3] = qt[i]
        s[j, 4] = qt[i + 1]
        s[j, 5] = qt[i + 2]
        s[j, 6] = math.cos(s[j, 2])
        s[j, 7] = math.sin(s[j, 2])
    return s


@njit(cache=True, inline="always")  # no call and no reference counts of its arrays
def apply_force(out: np.ndarray, s: np.ndarray, node: int, px: float, py: float, fx: float, fy: float) -> None:
    """Add force (fx, fy) acting at world point (px, py) to node ``node`` (force and moment about the node)."""
    if node < 0:
        return
    out[3 * node] += fx
    out[3 * node + 1] += fy
    out[3 * node + 2] += (px - s[node, 0]) * fy - (py - s[node, 1]) * fx


@njit(cache=True, inline="always")  # no call and no reference counts of its arrays
def point_velocity(s: np.ndarray, node: int, px: float, py: float) -> tuple[float, float]:
    """Velocity of the body point at world (px, py) of node ``node`` (zero for the ground)."""
    if node < 0:
        return 0.0, 0.0
    w = s[node, 5]
    return s[node, 3] - w * (py - s[node, 1]), s[node, 4] + w * (px - s[node, 0])


@njit(cache=True, inline="always")  # inlined: no reference counting of the log's arrays per record
def log_force(
    rec_i: np.ndarray,
    rec_f: np.ndarray,
    rs: np.ndarray,
    slot: int,
    s: np.ndarray,
    node: int,
    px: float,
    py: float,
    fx: float,
    fy: float,
    moment: float,
) -> None:
    """Log force (fx, fy) at world (px, py) plus ``moment`` on ``node`` under ``slot`` (when the log is on)."""
    if node < 0 or rs[S_ON] == 0:  # checked first: no moment arm computed while the log is off
        return
    log_generalized(rec_i, rec_f, rs, slot, node, fx, fy, (px - s[node, 0]) * fy - (py - s[node, 1]) * fx + moment)


@njit(cache=True, inline="always")
def log_dense(
    rec_f: np.ndarray,
    rs: np.ndarray,
    n_nodes: int,
    slot: int,
    s: np.ndarray,
    node: int,
    px: float,
    py: float,
    fx: float,
    fy: float,
    moment: float,
) -> None:
    """Add force (fx, fy) at world (px, py) plus ``moment`` on ``node`` to the dense rows of belt slot ``slot``
    (0-2; the caller checks that the log is on)."""
    row = slot * n_nodes + node
    b = rs[S_BUFFER]
    rec_f[b, row, 0] += fx
    rec_f[b, row, 1] += fy
    rec_f[b, row, 2] += (px - s[node, 0]) * fy - (py - s[node, 1]) * fx + moment


@njit(cache=True, inline="always")
def log_generalized(
    rec_i: np.ndarray, rec_f: np.ndarray, rs: np.ndarray, slot: int, node: int, fx: float, fy: float, moment: float
) -> None:
    """Log the generalized force (fx, fy, ``moment`` about the node) on ``node`` under ``slot`` (when the log is
    on): for callers that have the moment arm already (``sim/vehicle/loss_kernel.py``)."""
    if node < 0 or rs[S_ON] == 0:
        return
    b = rs[S_BUFFER]
    n = rs[S_COUNT0 + b]
    if n >= rec_i.shape[1]:
        rs[S_DROPPED] += 1
        return
    rec_i[b, n, 0] = slot
    rec_i[b, n, 1] = node
    row = rec_f.shape[1] - rec_i.shape[1] + n
    rec_f[b, row, 0] = fx
    rec_f[b, row, 1] = fy
    rec_f[b, row, 2] = moment
    rs[S_COUNT0 + b] = n + 1


def new_log(capacity: int, n_nodes: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empty, switched-off force log (rec_i, rec_f, rec_state) of an element of ``n_nodes`` nodes, with room
    for ``capacity`` records a call."""
    rec_f = np.zeros((2, 3 * n_nodes + capacity, 3))
    state = np.zeros(6, dtype=np.int64)
    state[S_POWER] = 1
    return np.zeros((2, capacity, 2), dtype=np.int64), rec_f, state
