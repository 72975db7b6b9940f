"""Sizes of the linkage's joints and stops that the model builds and the loss audit re-evaluates (a leaf of
``sim.vehicle``: the audit rows need them without importing the model that imports the audit). SI units."""

from __future__ import annotations

import numpy as np

from telasto.sim.model import BEARING_STIFFNESS_N_PER_M
from telasto.sim_contract.vehicle_rig import VehicleRig

JOINT_STIFFNESS_N_PER_M = BEARING_STIFFNESS_N_PER_M  # revolute joints as stiff as the axle bearings
FRONT_STOP_LEVER_M = 0.5  # the front stops act between the ski centre and a chassis point this far above it


def effective_mass_kg(rig: VehicleRig, name: str, at: tuple[float, float]) -> float:
    """The inertia a joint at ``at`` feels from body ``name``: min(m, I / r^2), r from the body's cm.

    Why: a joint off the cm of a light link (swings, pull truss) drives its rotation, whose effective mass
    is I / r^2; the bushing damping must be sized on it or the explicit step goes unstable.
    """
    body = rig.body(name)
    r2 = float(np.sum((np.asarray(at) - np.asarray(body.cm)) ** 2))
    return body.mass_kg if r2 < 1e-12 else min(body.mass_kg, body.inertia_kgm2 / r2)
