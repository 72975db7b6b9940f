"""GeneralContact of the full vehicle: the type-1 contacts (track on sprocket, wheels, rail) on moving holders.

Exudyn plane: telasto (x, z) -> Exudyn (X, Y), lateral along Z. Same contact laws as ``telasto.sim.contacts``
(IMPACT mapped to the linear law at the damping depth); the difference: the rail strip and the clip guide are
attached to the moving rails body (not static).

The ground is NOT in the GeneralContact. Measured: a joint sphere touching both the rail strip above and a road
strip below registers only ONE triangle contact (the rail's), so a road strip under the lower run carried
almost nothing (the resting vehicle's road reaction was ~1.8 kN of its 3.3 kN weight). The ground acts through
per-body loads instead (``road.py``, ``ground.py``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from telasto.sim import contacts as ct
from telasto.sim.wrapper import TrackWrap, joint_radius_m
from telasto.sim_contract.vehicle_rig import VehicleRig

SEARCH_CELL_M = 0.12  # search-tree cell along the driving direction


def add_vehicle_contact(
    mbs: Any,
    rig: VehicleRig,
    wrap: TrackWrap,
    handles: dict[str, Any],
    box: tuple[np.ndarray, np.ndarray],
    phase: float,
) -> Any:
    """The one GeneralContact; ``handles`` holds the markers: segments, wheels, sprocket, rails."""
    ts = rig.track_system
    gc = mbs.AddGeneralContact()
    gc.verboseMode = 0
    gc.sphereSphereContact = True
    gc.SetFrictionPairings(ct.friction_matrix(ts))
    gc.SetFrictionProportionalZone(ts.rail.contact.stiction_velocity_m_s)
    r_j = joint_radius_m(ts)
    for front, _ in handles["segments"]:
        gc.AddSphereWithMarker(
            front,
            radius=r_j,
            contactStiffness=ct.TRACK_SPHERE_STIFFNESS_N_PER_M,
            contactDamping=0.0,
            frictionMaterialIndex=ct.MAT_TRACK,
        )
    for wheel in ts.wheels:
        lin = ct.linear_contact(wheel.contact)
        gc.AddSphereWithMarker(
            handles["wheels"][wheel.name],
            radius=wheel.radius_m,
            contactStiffness=ct.holder_sphere_stiffness(lin.stiffness_n_per_m),
            contactDamping=lin.damping_ns_per_m,
            frictionMaterialIndex=ct.MAT_WHEEL,
        )
    ct.add_sprocket_spheres(mbs, gc, ts, {"sprocket": handles["sprocket"]}, phase, r_j)
    _add_rail_strips(gc, rig, wrap, handles["rails"], handles["rails_cm"], r_j)
    lo, hi = box
    cells = max(8, int((hi[0] - lo[0]) / SEARCH_CELL_M))
    gc.SetSearchTreeBox(pMin=[float(lo[0]), float(lo[1]), -0.1], pMax=[float(hi[0]), float(hi[1]), 0.1])
    gc.SetSearchTreeCellSize(numberOfCells=[cells, 12, 1])
    return gc


def _add_rail_strips(
    gc: Any, rig: VehicleRig, wrap: TrackWrap, rails_marker: Any, rails_cm: np.ndarray, r_j: float
) -> None:
    """Sliding surface and clip guide in the rails' body frame (nominal geometry minus the rails' cm); moving
    triangles (``staticTriangles=False``): they follow the rails body every step. (A row of rail spheres
    instead collides with the support wheels.)"""
    ts = rig.track_system
    lin = ct.linear_contact(ts.rail.contact)
    k = ct.holder_sphere_stiffness(lin.stiffness_n_per_m)
    for polyline, facing_out in (
        (ct.rail_surface_polyline(wrap, r_j), True),
        (ct.guide_polyline(ts, r_j), False),
    ):
        local = [(x - float(rails_cm[0]), z - float(rails_cm[1])) for x, z in polyline]
        points, trigs = ct.strip_mesh(local, 0.5 * ts.track.width_m, facing_out)
        gc.AddTrianglesRigidBodyBased(
            rigidBodyMarkerIndex=rails_marker,
            contactStiffness=k,
            contactDamping=lin.damping_ns_per_m,
            frictionMaterialIndex=ct.MAT_RAIL,
            pointList=points,
            triangleList=trigs,
            staticTriangles=False,
        )
