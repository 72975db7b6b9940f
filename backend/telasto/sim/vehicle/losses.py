"""The loss budget of a full-vehicle run (types 2 and 3): where the motor's power goes over the window.

``VehicleAudit`` is the type-1 ``LossAudit`` (``sim/losses.py``) over two force logs, settled at the end of
every step inside the window with Velocity Verlet's discrete work h/4 (F(n) + F(n+1)) . (v(n) + v(n+1)):
- the compiled track element's log: belt bending, longitudinal and shear deformation, each holder's normal
  (impact) and friction force, the wheels' and the sprocket's bearings and the tensioner (``BearingLoss``
  rows, anchored on the bodies that carry them);
- the vehicle's own log (``VehicleForces``, ``loss_kernel.py``): the connectors' dissipative forces at the
  state of the step's force call (end position, half-step velocity): the linkage's revolute bushings, the
  suspension dampers (``<name>`` of the rear spring-dampers, ``front_damper``), the stops; on a hard road the
  road contacts (``road:impact``, ``road:friction``, ``front_wheels:impact``, ``front_wheels:friction``:
  their law evaluated again in numpy); and the held loads as they are set for the next call: the snow on the
  segments (``snow:compaction`` the pressure force, ``snow:shear`` the belt slipping over the snow,
  ``snow:bulldozing`` where the grouser cap held the shear), the skis (``skis:compaction``,
  ``skis:friction``, ``skis:normal``), the belly, the aerodynamic drag (``aero``) and the tow rope
  (``towing``: the drawbar work).
The motor's work: the drive torque of each call times the sprocket's speed relative to the chassis, the same
way. The change of the energy stored in the system over the window (the budget's ``stored_change_w``: kinetic
and gravity energy of every body and segment, elastic energy of the linkage's springs and bushings) closes
the budget in a window that is not periodic. Not stored: the belt's joints, the contacts' springs and the
snow's elastic rebound (their change over the window is part of the remainder, with the trapezoid error of
the conservative forces). RK44 runs have no budget (the connectors' call state is Velocity Verlet's).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from telasto.sim.kernel_base import new_log
from telasto.sim.losses import LossAudit
from telasto.sim.model import BEARING_FRICTION_ZONE_RAD_S, bearing_damping
from telasto.sim.track_element import BearingLoss
from telasto.sim.vehicle import loss_kernel as lk
from telasto.sim.vehicle import snow_kernel as sk
from telasto.sim.vehicle.audit_rows import (
    ROAD_NAMES,
    AuditRows,
    build_rows,
    kinetic_and_gravity_j,
    log_capacity,
    road_params,
    road_profile,
    update_loads,
)
from telasto.sim.vehicle.road import RoadGround
from telasto.sim.wrapper import TrackWrap, rail_direction
from telasto.sim_contract.vehicle_rig import CHASSIS, VehicleRig


def vehicle_bearings(
    rig: VehicleRig, wrap: TrackWrap, frame: Any, wheel_markers: dict[str, Any], sprocket_marker: Any
) -> tuple[BearingLoss, ...]:
    """The wheels', the sprocket's and the tensioner's dampers and bearing friction as the element accounts
    them (the same values ``model._add_wheels`` / ``_add_sprocket`` give their connectors), anchored on the
    carrying body (``frame(body, point, direction=None)``: a rigid marker on it)."""
    ts = rig.track_system
    carrier = dict(rig.wheel_bodies)
    c_sprocket = bearing_damping(ts.sprocket.mass_kg)
    out = [BearingLoss("sprocket", sprocket_marker, frame(CHASSIS, ts.sprocket.center), c_sprocket, c_sprocket)]
    for w in ts.wheels:
        center = np.array(wrap.idler_center if w.on_tensioner else w.center)
        c = bearing_damping(w.mass_kg)
        torque, zone = w.bearing_torque_nm, BEARING_FRICTION_ZONE_RAD_S
        if w.on_tensioner:  # along the rail: the tensioner's damper, in the frame of the anchor turned onto it
            e = np.asarray(rail_direction(ts), dtype=float)
            anchor = frame(carrier[w.name], center, e)
            out.append(
                BearingLoss(
                    w.name,
                    wheel_markers[w.name],
                    anchor,
                    ts.tensioner.damping_ns_per_m,
                    c,
                    friction_torque_nm=torque,
                    friction_zone_rad_s=zone,
                    kind="tensioner",
                )
            )
        else:
            out.append(
                BearingLoss(
                    w.name,
                    wheel_markers[w.name],
                    frame(carrier[w.name], center),
                    c,
                    c,
                    friction_torque_nm=torque,
                    friction_zone_rad_s=zone,
                )
            )
    return tuple(out)


class VehicleForces:
    """The vehicle's own force elements as a logged source of the audit: their slots (``rows.names``), their
    force log (a record's node is its node's first ODE2 index: ``idx`` is the identity) and how they are
    logged once per step (``VehicleAudit``)."""

    def __init__(self, model: Any, ref: np.ndarray) -> None:
        self.model, self.ref = model, ref
        self.rows: AuditRows = build_rows(model)
        self.power_names = self.rows.names
        self.idx = np.arange(ref.shape[0], dtype=np.int64)
        self.log = new_log(log_capacity(self.rows, len(model.segment_nodes)))
        self._seg0 = model.mbs.GetNodeODE2Index(model.segment_nodes[0])
        names = self.rows.names
        self._snow_slot = names.index("snow:compaction") if "snow:compaction" in names else -1
        self._road = model.ground if isinstance(model.ground, RoadGround) else None
        if self._road is not None:
            g = self._road
            self._road_slots = np.array([names.index(n) for n in ROAD_NAMES], dtype=np.int64)
            self._road_laws = (road_params(g.track_law), road_params(g.front_law), *road_profile(g.track_law))
            front = (g._front, g._front_ref[0], g._front_ref[1], g.rig.front.radius_m)
            self._road_front = np.array(front, dtype=float)
            self._seg_ref = np.ascontiguousarray(g._reference, dtype=float)
        self._snow_state = getattr(model.ground, "_state", np.zeros((1, sk.N_STATE)))
        self._r_j = 0.5 * model.rig.track_system.track.thickness_m
        assert (sk.S_A, sk.S_PUSH, sk.S_SHEAR, sk.S_CAPPED) == (0, 4, 5, 6)  # the columns log_held reads
        self._v_half = np.zeros(ref.shape[0])

    def log_call(self, q: np.ndarray, q_prev: np.ndarray, h: float) -> None:
        """The forces of the step's call (end position ``q``, half-step velocity (q - q_prev) / h) of the
        connectors and, on a road, of the contacts (their law's compiled twin, ``loss_kernel.road_law``)."""
        r = self.rows
        lk.log_connectors(q, q_prev, h, self.ref, r.bushings, r.lines, r.sliders, self._v_half, self.log)
        if self._road is not None:
            track, front, xs, zs = self._road_laws
            seg0, r_j = self._seg0, self._r_j
            args = (self._seg_ref, seg0, r_j, track, front, xs, zs, self._road_front, self._road_slots, self.log)
            lk.log_road(q, self._v_half, *args)

    def log_held(self, aero_n: float) -> None:
        """The loads the next step holds (the ground, the controller and the recorder have set them)."""
        update_loads(self.model, self.rows.loads, aero_n)
        lk.log_held(self.rows.loads, self._seg0, self._snow_state, self._r_j, self._snow_slot, self.log)


class VehicleAudit(LossAudit):
    """``LossAudit``'s end-of-step accounting over the track element's log and the vehicle's own
    (``VehicleForces``); the motor's torque works on the sprocket's speed relative to the chassis, and the
    stored energy is the kinetic, gravity and suspension-spring energy (``stored_energy_j``)."""

    def __init__(self, model: Any, window: tuple[float, float]) -> None:
        mbs = model.mbs
        n = mbs.systemData.GetODE2Coordinates().shape[0]
        self.model, self.ref = model, np.zeros((n, 3))
        for node in [*model.nodes.values(), *model.segment_nodes]:
            i = mbs.GetNodeODE2Index(node)
            self.ref[i] = mbs.GetNode(node)["referenceCoordinates"]
        self.vehicle = VehicleForces(model, self.ref)
        spr, ch = (mbs.GetNodeODE2Index(model.nodes[k]) + 2 for k in ("sprocket", CHASSIS))
        super().__init__(model.general_contact, window, spr, np.zeros(n), True, (self.vehicle,))
        self._chassis_angle = ch
        self._q_prev = np.zeros(n)
        self.aero_n = 0.0  # the drag the next step holds (the recorder sets it before ``step``)

    def _omega(self, v: np.ndarray) -> float:
        return float(v[self._angle] - v[self._chassis_angle])

    def _stored_prev_j(self) -> float:
        return self.stored_energy_j(self._q_prev, self._v_prev)

    def _log_closed_call(self, mbs: Any, h: float) -> None:
        self.vehicle.log_call(mbs.systemData.GetODE2Coordinates(copy=False), self._q_prev, h)

    def _log_next_call(self, mbs: Any) -> None:
        self._q_prev[:] = mbs.systemData.GetODE2Coordinates(copy=False)
        self.vehicle.log_held(self.aero_n)

    def stored_energy_j(self, q: np.ndarray, qt: np.ndarray) -> float:
        """Kinetic, gravity and suspension-spring energy of the state (J)."""
        r = self.vehicle.rows
        elastic = lk.elastic_energy_j(np.asarray(q), self.ref, r.bushings, r.lines, r.sliders)
        return kinetic_and_gravity_j(self.model, self.ref, np.asarray(q), np.asarray(qt)) + elastic
