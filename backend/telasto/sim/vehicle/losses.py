"""The loss budget of a full-vehicle run (types 2 and 3): where the motor's power goes over the window.

Sources, all integrated per step inside the window (``sim/losses.py`` for the track element's slots):
- the compiled track element's slots: belt bending, longitudinal and shear deformation, each holder's normal
  (impact) and friction power, the wheels' and the sprocket's bearings and the tensioner (``BearingLoss``
  rows, anchored on the bodies that carry them);
- the vehicle's own elements (``loss_kernel.py``): the linkage's revolute bushings, the suspension dampers
  (``<name>`` of the rear spring-dampers, ``front_damper``), the stops, and the held loads: the snow on the
  segments (``snow:compaction`` the pressure force, ``snow:shear`` the belt slipping over the snow,
  ``snow:bulldozing`` where the grouser cap held the shear), the skis (``skis:compaction``,
  ``skis:friction``, ``skis:normal``), the belly, the aerodynamic drag (``aero``) and the tow rope
  (``towing``: the drawbar work); on a hard road the road contacts (``road:impact``, ``road:friction``,
  ``front_wheels:impact``, ``front_wheels:friction``; evaluated every ``ROAD_EVERY`` steps, numpy);
- the change of the energy stored in the system over the window (the budget's ``stored_change_w``: kinetic
  and gravity energy of every body and segment, elastic energy of the linkage's springs and bushings), so that
  the budget closes in a window that is not exactly periodic. Not stored: the belt's joints, the contacts'
  springs and the snow's elastic rebound (their change over a steady window is part of the remainder).
The motor's work: the drive torque of each step times the sprocket's rotation relative to the chassis.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from telasto.sim.losses import budget_dict
from telasto.sim.model import BEARING_FRICTION_ZONE_RAD_S
from telasto.sim.model import bearing_damping as _bearing_damping
from telasto.sim.track_element import BearingLoss, TrackElement
from telasto.sim.vehicle import loss_kernel as lk
from telasto.sim.vehicle import snow_kernel as sk
from telasto.sim.vehicle.audit_rows import AuditRows, build_rows, kinetic_and_gravity_j, road_powers, update_loads
from telasto.sim.vehicle.road import RoadGround
from telasto.sim.wrapper import TrackWrap, rail_direction
from telasto.sim_contract.vehicle_rig import CHASSIS, VehicleRig

ROAD_EVERY = 4  # road powers are evaluated in numpy every 4 steps (~2.4 kHz) inside the window


def vehicle_bearings(
    rig: VehicleRig, wrap: TrackWrap, frame: Any, wheel_markers: dict[str, Any], sprocket_marker: Any
) -> tuple[BearingLoss, ...]:
    """The wheels', the sprocket's and the tensioner's dampers and bearing friction as the element accounts
    them (the same values ``model._add_wheels`` / ``_add_sprocket`` give their connectors), anchored on the
    carrying body (``frame(body, point, direction=None)``: a rigid marker on it)."""
    ts = rig.track_system
    carrier = dict(rig.wheel_bodies)
    c_sprocket = _bearing_damping(ts.sprocket.mass_kg)
    out = [BearingLoss("sprocket", sprocket_marker, frame(CHASSIS, ts.sprocket.center), c_sprocket, c_sprocket)]
    for w in ts.wheels:
        center = np.array(wrap.idler_center if w.on_tensioner else w.center)
        c = _bearing_damping(w.mass_kg)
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


class VehicleAudit:
    """Per-step integration of the vehicle's absorbed powers and of the motor's work inside ``window`` (s)."""

    def __init__(self, model: Any, window: tuple[float, float]) -> None:
        self.model, self.window = model, window
        self.element: TrackElement = model.general_contact
        self.rows: AuditRows = build_rows(model)
        mbs = model.mbs
        n = mbs.systemData.GetODE2Coordinates().shape[0]
        self.ref = np.zeros((n, 3))
        for node in [*model.nodes.values(), *model.segment_nodes]:
            i = mbs.GetNodeODE2Index(node)
            self.ref[i] = mbs.GetNode(node)["referenceCoordinates"]
        self._spr, self._ch = (mbs.GetNodeODE2Index(model.nodes[k]) + 2 for k in ("sprocket", CHASSIS))
        self._seg0 = mbs.GetNodeODE2Index(model.segment_nodes[0])
        self.names = [*self.element.power_names, *self.rows.names]
        self.energy_j = np.zeros(len(self.names))
        self._own = np.zeros(len(self.rows.names))
        self._snow_slot = self.rows.names.index("snow:compaction") if "snow:compaction" in self.rows.names else -1
        self._road = isinstance(model.ground, RoadGround)
        self._snow_state = getattr(model.ground, "_state", np.zeros((1, sk.N_STATE)))
        self._r_j = 0.5 * model.rig.track_system.track.thickness_m
        assert (sk.S_A, sk.S_PUSH, sk.S_SHEAR, sk.S_CAPPED) == (0, 4, 5, 6)  # the columns vehicle_power reads
        self.motor_j = self.duration_s = 0.0
        self.stored_j: list[float] = []
        self._last: tuple[float, float, float] | None = None
        self._steps = 0
        self._aero_n = 0.0
        self._closed = False

    def step(self, mbs: Any, t: float, torque_nm: float, aero_n: float) -> None:
        """Close the step that ended at ``t`` and open the next (call at the end of every pre-step, after the
        controller and the ground have set the loads the next step holds; ``aero_n`` the drag it holds).
        Outside the window nothing is read (the element's sums are dropped when the window opens)."""
        w0, w1 = self.window
        if t + 1e-12 < w0 or self._closed:
            return
        q = mbs.systemData.GetODE2Coordinates(copy=False)
        qt = mbs.systemData.GetODE2Coordinates_t(copy=False)
        angle = float(q[self._spr] - q[self._ch])
        element, calls = self.element.take_power()
        if self._last is None:  # the window opens: the element's sums so far are not the window's
            self.stored_j.append(self.stored_energy_j(q, qt))
        elif t <= w1 + 1e-12:
            t0, angle0, torque0 = self._last
            h = t - t0
            self.energy_j[: len(element)] += (h / max(calls, 1)) * element
            self.energy_j[len(element) :] += h * self._own
            self.motor_j += torque0 * (angle - angle0)
            self.duration_s += h
        element[:] = 0.0  # the reader zeroes the element's sums (TrackElement.take_power)
        if t + 1e-12 >= w1:  # the window's last step has closed (or the run goes on past it)
            self.stored_j.append(self.stored_energy_j(q, qt))
            self._closed = True
            return
        self._last = (t, angle, torque_nm)
        self._aero_n = aero_n
        self._own_power(q, qt)

    def _own_power(self, q: np.ndarray, qt: np.ndarray) -> None:
        """The vehicle's absorbed powers at the start of the next step, with the loads it will hold."""
        self._steps += 1
        road = self._own[self._road_slots()].copy() if self._road else None
        r = self.rows
        self._update_loads()
        lk.vehicle_power(
            q,
            qt,
            self.ref,
            r.bushings,
            r.lines,
            r.sliders,
            r.loads,
            self._seg0,
            self._snow_state,
            self._r_j,
            self._snow_slot,
            self._own,
        )
        if self._road:
            self._own[self._road_slots()] = road if (self._steps - 1) % ROAD_EVERY else self._road_power(q, qt)

    def _road_slots(self) -> slice:
        start = self.rows.names.index("road:impact")
        return slice(start, start + 4)

    def _road_power(self, q: np.ndarray, qt: np.ndarray) -> np.ndarray:
        return road_powers(self.model.ground, q, qt)

    def _update_loads(self) -> None:
        update_loads(self.model, self.rows.loads, self._aero_n)

    def stored_energy_j(self, q: np.ndarray, qt: np.ndarray) -> float:
        """Kinetic, gravity and suspension-spring energy of the state (J)."""
        r = self.rows
        elastic = lk.elastic_energy_j(np.asarray(q), self.ref, r.bushings, r.lines, r.sliders)
        return kinetic_and_gravity_j(self.model, self.ref, np.asarray(q), np.asarray(qt)) + elastic

    def budget(self) -> dict[str, Any] | None:
        """Mean powers (W) over the part of the window the run covered; None before the window."""
        if self.duration_s <= 0.0:
            return None
        mechanisms = {n: float(e) / self.duration_s for n, e in zip(self.names, self.energy_j, strict=True)}
        if len(self.stored_j) == 1:  # the run ended inside the window: its final state
            sd = self.model.mbs.systemData
            self.stored_j.append(self.stored_energy_j(sd.GetODE2Coordinates(), sd.GetODE2Coordinates_t()))
        stored = (self.stored_j[1] - self.stored_j[0]) / self.duration_s if len(self.stored_j) == 2 else 0.0
        window = (self.window[0], self.window[0] + self.duration_s)
        return budget_dict(self.motor_j / self.duration_s, mechanisms, stored, window)
