"""Ground forces of the full vehicle: the hard road's normal force (diagnostic) and the soft-snow loads.

Side view, SI, telasto frame (x rearward, z up). Snow (type 3, thesis 3.1, 5.13): per track segment whose
outer surface is below the snow surface, the terramechanics relations of ``telasto.terra`` (one
implementation) give the loads, refreshed once every few steps by the compiled update (``snow_kernel.py``)
and carried by the compiled track element (with ``track_element="exudyn"``: one Exudyn load per segment):

* normal: Bekker pressure p(z) (eq. 6) on the segment area while the segment goes deeper than the rut the
  terrain remembers at its x (the deepest sinkage reached there so far); shallower than the rut the snow
  unloads elastically over the terrain's ``rebound_m`` (so a following segment carries load only where it runs deeper);
* shear: Janosi-Hanamoto (eq. 10) on the shear displacement each segment has accumulated since it entered
  the snow (the dynamic form of j = i x), opposing the belt's slip; capped per segment at the Terzaghi
  grouser force (eq. 16) when the bulldozing check (eq. 17) says the lugs push their own wedges;
* skis: Bekker pressure on the ski plates (fresh snow) and their compaction resistance (Bekker's R_c);
* belly (``belly.py``): the skid plate's cells below the snow carry the same memory pressure and the belly
  shear stress (eq. 12), on the chassis; they leave their rut in the same memory.
The horizontal component of the normal force on an inclined segment is the track's compaction resistance.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from telasto.sim.vehicle import snow_kernel as sk
from telasto.sim.vehicle.belly import BellyContact
from telasto.sim.vehicle.bound_model import BoundModel
from telasto.sim_contract.vehicle_rig import CHASSIS, SoftSoil, VehicleRig
from telasto.terra import grousers, relations

if TYPE_CHECKING:
    from telasto.sim.track_element import TrackElement

RUT_CELL_M = 0.005  # resolution of the terrain memory along x
FLAT_SIN = 0.1  # segments within ~6 deg of horizontal count as the flat contact (slip measurement)
SNOW_EVERY_STEPS = 2  # snow loads are refreshed every 2 steps (~4.8 kHz; every step costs +30 %, docs/vehicle.md)


class NoBearingError(ValueError):
    """The snow cannot carry the vehicle (raised before the run)."""

    def __init__(self, field: str, reason: str) -> None:
        super().__init__(f"{field}: {reason}")
        self.field, self.reason = field, reason


def check_bearing(rig: VehicleRig, weight_n: float) -> None:
    """Refuse a snow that cannot carry the vehicle: no Bekker modulus, or a sinkage deeper than the belt can go."""
    snow = rig.terrain
    assert isinstance(snow, SoftSoil)
    s, tr = snow.soil, rig.track_system.track
    modulus = relations.bekker_modulus(s.kc, s.kphi, tr.width_m)
    if modulus <= 0:
        raise NoBearingError(
            "terrain.soil",
            f"kc/b + kphi = {modulus:.4g} <= 0 for '{snow.soil_name}': the snow carries no load",
        )
    length = float(np.ptp([w.center[0] for w in rig.track_system.wheels]))
    pressure = weight_n / (tr.width_m * length)
    sinkage = float(relations.bekker_sinkage_m(pressure, tr.width_m, s.n, s.kc, s.kphi))
    limit = 0.25  # m: the belt's lower run would bury the whole rear suspension
    if not math.isfinite(sinkage) or sinkage > limit:
        raise NoBearingError(
            "terrain.soil",
            f"'{snow.soil_name}' cannot carry the vehicle: the static sinkage under {weight_n:.0f} N on "
            f"{tr.width_m:.3f} m x {length:.2f} m would be {sinkage:.3g} m (> {limit} m)",
        )


def snow_params(rig: VehicleRig, x0_m: float) -> np.ndarray:
    """The compiled update's parameter vector (``snow_kernel.P_*``): soil, surface, rut grid, belt geometry."""
    snow = rig.terrain
    assert isinstance(snow, SoftSoil)
    s, tr = snow.soil, rig.track_system.track
    phi = math.radians(s.friction_angle_deg)
    limit = float(grousers.bulldozing_length_limit_m(tr.lug_height_m, phi))
    bulldoze = bool(tr.lug_height_m > 0 and grousers.grousers_bulldoze(limit, tr.pitch_m))
    values = {
        sk.P_N: s.n,
        sk.P_KC: s.kc,
        sk.P_KPHI: s.kphi,
        sk.P_C: s.cohesion_pa,
        sk.P_PHI: phi,
        sk.P_K: s.shear_modulus_k_m,
        sk.P_GAMMA: snow.unit_weight_n_m3,
        sk.P_SURFACE: snow.surface_z_m,
        sk.P_REBOUND: snow.rebound_m,
        sk.P_X0: x0_m,
        sk.P_CELL: RUT_CELL_M,
        sk.P_RJ: 0.5 * tr.thickness_m,
        sk.P_HALF: 0.5 * tr.pitch_m,
        sk.P_WIDTH: tr.width_m,
        sk.P_AREA: tr.width_m * tr.pitch_m,
        sk.P_LUG: tr.lug_height_m,
        sk.P_BULLDOZE: float(bulldoze),
        sk.P_SKI_MU: snow.ski_friction_coefficient,
    }
    assert len(values) == sk.N_PARAMS
    return np.array([values[k] for k in range(sk.N_PARAMS)], dtype=float)


class SnowGround:
    """Per-segment snow loads with terrain memory; state: rut depth along x and each segment's j (m)."""

    def __init__(
        self,
        mbs: Any,
        rig: VehicleRig,
        bottoms: list[Any],
        front_marker: Any,
        box: tuple[np.ndarray, np.ndarray],
        chassis_marker: Any = None,
        element: TrackElement | None = None,
    ) -> None:
        """``element``: the compiled track element, which then carries the segment loads (else one Exudyn
        load per segment at its outer point, ``bottoms``)."""
        from telasto.sim.engine import eii

        assert isinstance(rig.terrain, SoftSoil)
        self.rig, self.snow, self.soil = rig, rig.terrain, rig.terrain.soil
        tr = rig.track_system.track
        self.half = 0.5 * tr.pitch_m
        self.x0 = float(box[0][0])
        self.rut = np.zeros(int((box[1][0] - box[0][0]) / RUT_CELL_M) + 2)
        self.par = snow_params(rig, self.x0)
        n = len(bottoms)
        self.j, self.contact = np.zeros(n), np.zeros(n, dtype=np.bool_)
        self.loads, self._state = np.zeros((n, 3)), np.zeros((n, sk.N_STATE))  # (X, Y, moment), sk.S_*
        self.element = element  # its ``seg_loads`` become ``self.loads`` at ``bind``
        self._exudyn_loads = (
            []
            if element is not None
            else [mbs.AddLoad(eii.LoadForceVector(markerNumber=m, loadVector=[0.0, 0.0, 0.0])) for m in bottoms]
        )
        self.front_load = mbs.AddLoad(eii.LoadForceVector(markerNumber=front_marker, loadVector=[0.0, 0.0, 0.0]))
        self._ski_now = (0.0, 0.0)
        self.ski_friction_n = 0.0  # the skis' running-surface friction, +x (part of the ski drag)
        self._last_t: float | None = None
        self._seg0 = self._front = 0
        self._reference = np.zeros((n, 3))
        self._front_ref = np.zeros(2)
        self.belly = None if rig.belly is None else BellyContact(mbs, rig, chassis_marker)

    @property
    def forces(self) -> np.ndarray:
        """(n, 2) X, Y snow forces on the segments' outer points of the last update (N)."""
        return self.loads[:, :2]

    def bind(self, model: BoundModel) -> None:
        """Take the state indices after the system is assembled."""
        self._seg0 = model.mbs.GetNodeODE2Index(model.segment_nodes[0])
        self._front = model.mbs.GetNodeODE2Index(model.nodes["front"])
        self._reference = np.ascontiguousarray(model.segment_reference, dtype=float)
        self._front_ref = model.placement.point(self.rig.front.center)
        if self.element is not None:  # the element reads the loads the update writes: no copy per step
            self.loads = self.element.seg_loads
        if self.belly is not None:
            chassis = model.mbs.GetNodeODE2Index(model.nodes[CHASSIS])
            self.belly.bind(chassis, model.placement.point(self.rig.chassis.cm), model.placement.pitch_rad)

    def memory_pressure_pa(self, x: np.ndarray, depth: np.ndarray, width: float) -> np.ndarray:
        """Bekker pressure at sinkage ``depth`` where it is deeper than the rut remembered at ``x``; above the
        rut the elastic unload line over ``rebound_m``; nothing above the snow surface."""
        return sk.memory_pressure(self.par, self.rut, np.asarray(x, dtype=float), np.asarray(depth, dtype=float), width)

    def apply(self, mbs: Any, t: float, step: int) -> None:
        """Refresh the segment, ski and belly loads (every ``SNOW_EVERY_STEPS`` steps); outputs wait for
        ``totals`` (the sampling rate, not the update rate)."""
        if (step - 1) % SNOW_EVERY_STEPS:
            return
        dt = 0.0 if self._last_t is None else t - self._last_t
        self._last_t = t
        q = np.asarray(mbs.systemData.GetODE2Coordinates(copy=False))
        qt = np.asarray(mbs.systemData.GetODE2Coordinates_t(copy=False))
        sk.segment_snow(
            q, qt, self._seg0, self._reference, self.par, self.rut, self.j, self.contact, dt, self.loads, self._state
        )
        if self.element is None:
            for load, (fx, fz, _) in zip(self._exudyn_loads, self.loads, strict=True):
                mbs.SetLoadParameter(load, "loadVector", [fx, fz, 0.0])
        self._ski_now = self._ski(q, qt)
        if self.belly is not None:
            self._belly(mbs, q, qt)
        mbs.SetLoadParameter(self.front_load, "loadVector", [self._ski_now[0], self._ski_now[1], 0.0])

    def _belly(self, mbs: Any, q: np.ndarray, qt: np.ndarray) -> None:
        """Belly cells below the snow: memory pressure on the plate's width, then the chassis load, then the rut."""
        assert self.belly is not None
        if self.belly.lowest_z_m(q) >= self.snow.surface_z_m:  # above the snow: no pressure, no rut to leave
            self.belly.clear(mbs)
            return
        state = self.belly.cells(q, qt)
        centres, tangents = state[0], state[2]
        depth = self.snow.surface_z_m - centres[:, 1]
        p = self.memory_pressure_pa(centres[:, 0], depth, self.belly.belly.width_m)
        self.belly.apply(mbs, self.soil, p, state)
        wet = p > 0.0
        self._remember(centres[wet], tangents[wet], 0.5 * float(np.max(self.belly.lengths)))

    def _remember(self, bottom: np.ndarray, tangent: np.ndarray, half: float) -> None:
        """Keep the deepest sinkage reached under each pressing cell's length (the rut)."""
        sk.remember_all(self.par, self.rut, np.ascontiguousarray(bottom), np.ascontiguousarray(tangent), half)

    def _ski(self, q: np.ndarray, qt: np.ndarray) -> tuple[float, float]:
        """(x, z) force of the snow on the skis: Bekker pressure on the plates, compaction resistance backwards."""
        f = self.rig.front
        if f.kind != "skis":
            return 0.0, 0.0
        z = self._front_ref[1] + float(q[self._front + 1]) - f.radius_m
        fx, fz, self.ski_friction_n = sk.ski_forces(
            self.par, f.count, f.ski_width_m, f.ski_length_m, z, float(qt[self._front])
        )
        return fx, fz

    def totals(self) -> list[float]:
        """Track (normal, thrust, resistance) N, deepest sinkage mm, ski (lift, drag) N, contact length mm,
        mean slip speed of the belt over the snow (m/s, rearward); of the last update."""
        a, bottom_x, depth, v_t = (self._state[:, k] for k in (sk.S_A, sk.S_BX, sk.S_DEPTH, sk.S_VT))
        contact, forces, ski = self.contact, self.forces, self._ski_now
        normal = np.column_stack([np.sin(a), -np.cos(a)])
        pressure_x = np.sum(forces * normal, axis=1) * normal[:, 0]  # x part of the normal (pressure) load
        xs = bottom_x[contact]
        length = float(np.ptp(xs)) + 2 * self.half if len(xs) else 0.0
        # slip from the flat part only: where the belt enters the snow it moves forward over it (approach)
        ref = float(np.angle(np.mean(np.exp(1j * a[contact])))) if contact.any() else 0.0  # circular mean
        flat = contact & (np.abs(np.sin(a - ref)) < FLAT_SIN)  # near the run's median angle (pitched run)
        slip = float(np.mean(v_t[flat])) if flat.any() else 0.0
        return [
            float(np.sum(forces[:, 1])),
            float(-np.sum(forces[:, 0] - pressure_x)),  # shear thrust, forward (-x) positive
            float(np.sum(pressure_x)),  # compaction (normal-force) resistance of the track, +x
            float(np.max(depth[contact], initial=0.0)) * 1e3,
            ski[1],
            ski[0],
            length * 1e3,
            slip,
        ]
