"""Belly (skid plate) contact of the full vehicle on snow: thesis 3.1.3, eq. 12 (Wong 2008 p. 162-163).

Side view, SI, telasto frame (x rearward, z up). The belly is a polyline fixed to the chassis, cut into cells
of at most ``CELL_M``. A cell below the snow carries the normal pressure ``SnowGround`` gives it (Bekker,
eq. 6, with the terrain's rut memory) and the belly shear stress tau_b: Janosi-Hanamoto (eq. 10) on the
Mohr-Coulomb strength c + p tan(phi) (eq. 9) of the terrain's soil, at the shear displacement of a plate that
does not move with the ground (eq. 8 with slip i = 1: j = l, the distance from the contact's leading edge).
This is how Adams computes its hull contact ("the same way as steps 1-4", thesis 5.13) with the hull soil
being the terrain's soil. The shear opposes the cell's sliding, regularised below ``REG_SPEED_M_S`` so that a
standing sled sees no chattering drag. The sum acts on the chassis as one force and one moment about its cm;
its rearward (+x) part is the belly drag R_be of eq. 12.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from telasto.sim_contract.vehicle_rig import Belly, VehicleRig
from telasto.terra import relations
from telasto.terra.soil import SoilParameters

CELL_M = 0.01  # belly cells along the skid plate
REG_SPEED_M_S = 0.1  # sliding speed below which the shear is scaled down linearly (as the skis' drag)


def belly_cells(belly: Belly) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(centres (k, 2), lengths (k,), unit tangents front->rear (k, 2)) of the belly cells, nominal frame."""
    pts = np.asarray(belly.points, dtype=float)
    centres, lengths, tangents = [], [], []
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        span = float(np.hypot(*(b - a)))
        if span <= 0.0:
            continue
        n = max(1, math.ceil(span / CELL_M))
        s = (np.arange(n) + 0.5) / n
        centres.append(a + s[:, None] * (b - a))
        lengths.append(np.full(n, span / n))
        tangents.append(np.tile((b - a) / span, (n, 1)))
    return np.vstack(centres), np.concatenate(lengths), np.vstack(tangents)


def leading_distance_m(lengths: np.ndarray, wet: np.ndarray, forward: bool) -> np.ndarray:
    """Distance along the belly from the leading edge of each cell's wet stretch to the cell centre (m).

    ``forward``: the plate slides towards its front (-x end), so the front end of a wet stretch leads."""
    order = np.arange(len(lengths)) if forward else np.arange(len(lengths))[::-1]
    out = np.zeros(len(lengths))
    run = 0.0
    for k in order:
        if not wet[k]:
            run = 0.0
            continue
        out[k] = run + 0.5 * lengths[k]
        run += lengths[k]
    return out


def belly_forces(
    soil: SoilParameters,
    width_m: float,
    lengths: np.ndarray,
    tangents: np.ndarray,
    pressure_pa: np.ndarray,
    sliding_m_s: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """(force of the snow on each cell (k, 2), shear stress tau_b (k,)) from the cells' pressure.

    ``tangents`` run front to rear in the world frame, the plate's outward normal is the tangent turned
    clockwise (down for a level plate); ``sliding_m_s`` is each cell's velocity along its tangent."""
    wet = pressure_pa > 0.0
    forward = float(np.sum(sliding_m_s * wet)) <= 0.0
    l_lead = leading_distance_m(lengths, wet, forward)
    j = relations.shear_displacement_m(l_lead, l_lead, 1.0)  # eq. 8, i = 1: j = l
    phi = math.radians(soil.friction_angle_deg)
    tau = relations.janosi_hanamoto_shear_pa(pressure_pa, j, soil.cohesion_pa, phi, soil.shear_modulus_k_m)
    tau = np.where(wet, np.asarray(tau), 0.0)
    area = width_m * lengths
    normal = np.column_stack([tangents[:, 1], -tangents[:, 0]])
    sense = -np.clip(sliding_m_s / REG_SPEED_M_S, -1.0, 1.0)
    forces = -(pressure_pa * area)[:, None] * normal + (sense * tau * area)[:, None] * tangents
    return forces, tau


class BellyContact:
    """The belly cells on the chassis and the force + moment load that carries their snow forces."""

    def __init__(self, mbs: Any, rig: VehicleRig, chassis_marker: Any) -> None:
        from telasto.sim.engine import eii

        assert rig.belly is not None
        self.belly = rig.belly
        self.centres, self.lengths, self.tangents = belly_cells(rig.belly)
        self.local = self.centres - np.asarray(rig.chassis.cm)
        cm = rig.chassis.cm
        self._corners = [(x - cm[0], z - cm[1]) for x, z in rig.belly.points]  # plain floats: tested every step
        self.force = mbs.AddLoad(eii.LoadForceVector(markerNumber=chassis_marker, loadVector=[0.0, 0.0, 0.0]))
        self.torque = mbs.AddLoad(eii.LoadTorqueVector(markerNumber=chassis_marker, loadVector=[0.0, 0.0, 0.0]))
        self.totals_now = [0.0, 0.0, 0.0]  # drag (+x) N, vertical N, contact length m
        self.load_now = (0.0, 0.0, 0.0)  # the load the chassis holds: X, Y force at the cm (N), moment (N m)
        self._loaded = False  # the chassis carries a (non-zero) belly load
        self.last_forces = np.zeros((len(self.lengths), 2))
        self._node = 0
        self._cm0 = np.zeros(2)
        self._pitch0 = 0.0

    def bind(self, chassis_index: int, placed_cm: np.ndarray, pitch_rad: float) -> None:
        self._node, self._cm0, self._pitch0 = chassis_index, placed_cm, pitch_rad

    def lowest_z_m(self, q: np.ndarray) -> float:
        """Height (m) of the plate's lowest corner in the current state, a cheap test before ``cells``: the
        cell centres lie on the straight pieces between the corners, so none is lower."""
        i = self._node
        angle = self._pitch0 + float(q[i + 2])
        s, c = math.sin(angle), math.cos(angle)
        return float(self._cm0[1] + q[i + 1]) + min(x * s + z * c for x, z in self._corners)

    def clear(self, mbs: Any) -> None:
        """No cell below the snow: no load (set once when the belly leaves the snow)."""
        if self._loaded:
            mbs.SetLoadParameter(self.force, "loadVector", [0.0, 0.0, 0.0])
            mbs.SetLoadParameter(self.torque, "loadVector", [0.0, 0.0, 0.0])
            self.last_forces = np.zeros_like(self.last_forces)
            self._loaded = False
        self.totals_now = [0.0, 0.0, 0.0]
        self.load_now = (0.0, 0.0, 0.0)

    def cells(self, q: np.ndarray, qt: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """World (centres, arms from the cm, unit tangents, velocities) of the cells in the current state."""
        i = self._node
        angle = self._pitch0 + float(q[i + 2])
        c, s = math.cos(angle), math.sin(angle)
        rot = np.array([[c, -s], [s, c]])
        arms = self.local @ rot.T
        centres = self._cm0 + q[i : i + 2] + arms
        velocity = qt[i : i + 2] + float(qt[i + 2]) * np.column_stack([-arms[:, 1], arms[:, 0]])
        return centres, arms, self.tangents @ rot.T, velocity

    def apply(self, mbs: Any, soil: SoilParameters, pressure_pa: np.ndarray, state: tuple[np.ndarray, ...]) -> None:
        """Load the chassis with the cells' snow forces (force at the cm and the moment about it)."""
        _, arms, tangents, velocity = state
        sliding = np.sum(velocity * tangents, axis=1)
        forces, _ = belly_forces(soil, self.belly.width_m, self.lengths, tangents, pressure_pa, sliding)
        total = forces.sum(axis=0)
        moment = float(np.sum(arms[:, 0] * forces[:, 1] - arms[:, 1] * forces[:, 0]))
        if np.any(forces != self.last_forces):
            mbs.SetLoadParameter(self.force, "loadVector", [float(total[0]), float(total[1]), 0.0])
            mbs.SetLoadParameter(self.torque, "loadVector", [0.0, 0.0, moment])
            self.load_now = (float(total[0]), float(total[1]), moment)
            self._loaded = True
        self.last_forces = forces
        wet = pressure_pa > 0.0
        self.totals_now = [float(total[0]), float(total[1]), float(np.sum(self.lengths[wet]))]
