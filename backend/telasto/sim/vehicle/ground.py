"""Ground forces of the full vehicle: the hard road's normal force (diagnostic) and the soft-snow loads.

Side view, SI, telasto frame (x rearward, z up). Snow (type 3, thesis 3.1, 5.13): per track segment whose
outer surface is below the snow surface, the terramechanics relations of ``telasto.terra`` (one
implementation) give the loads, applied to the segments as force vectors once every few steps:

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
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from telasto.sim.vehicle.belly import BellyContact
from telasto.sim.vehicle_rig import CHASSIS, SoftSoil, VehicleRig
from telasto.terra import grousers, relations

if TYPE_CHECKING:
    from telasto.sim.vehicle.model import VehicleModel

RUT_CELL_M = 0.005  # resolution of the terrain memory along x
FLAT_SIN = 0.1  # segments within ~6 deg of horizontal count as the flat contact (slip measurement)
SNOW_EVERY_STEPS = 4  # snow loads are refreshed this often: 2.4 kHz, the controller's default period (docs/vehicle.md)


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
    ) -> None:
        import exudyn.itemInterface as eii  # noqa: N813 (the name Exudyn's examples use)

        assert isinstance(rig.terrain, SoftSoil)
        self.rig, self.snow, self.soil = rig, rig.terrain, rig.terrain.soil
        self.phi = math.radians(self.soil.friction_angle_deg)
        tr = rig.track_system.track
        self.width, self.area = tr.width_m, tr.width_m * tr.pitch_m
        self.half, self.r_j, self.lug = 0.5 * tr.pitch_m, 0.5 * tr.thickness_m, tr.lug_height_m
        limit = float(grousers.bulldozing_length_limit_m(tr.lug_height_m, self.phi))
        self.bulldoze = bool(tr.lug_height_m > 0 and grousers.grousers_bulldoze(limit, tr.pitch_m))
        self.x0 = float(box[0][0])
        self.rut = np.zeros(int((box[1][0] - box[0][0]) / RUT_CELL_M) + 2)
        n = len(bottoms)
        self.j, self.contact = np.zeros(n), np.zeros(n, dtype=bool)
        self.forces = np.zeros((n, 2))
        self.loads = [
            mbs.AddLoad(eii.LoadForceVector(markerNumber=m, loadVector=[0.0, 0.0, 0.0])) for m in bottoms
        ]
        self.front_load = mbs.AddLoad(
            eii.LoadForceVector(markerNumber=front_marker, loadVector=[0.0, 0.0, 0.0])
        )
        self._ski_now = (0.0, 0.0)
        self._state = (np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n))  # a, bottom x, depth, v_t
        self._last_t: float | None = None
        self._seg0 = self._front = 0
        self._reference = np.zeros((n, 3))
        self._front_ref = np.zeros(2)
        self.belly = None if rig.belly is None else BellyContact(mbs, rig, chassis_marker)

    def bind(self, model: VehicleModel) -> None:
        """Take the state indices after the system is assembled."""
        self._seg0 = model.mbs.GetNodeODE2Index(model.segment_nodes[0])
        self._front = model.mbs.GetNodeODE2Index(model.nodes["front"])
        self._reference = model.segment_reference
        self._front_ref = model.placement.point(self.rig.front.center)
        if self.belly is not None:
            chassis = model.mbs.GetNodeODE2Index(model.nodes[CHASSIS])
            self.belly.bind(chassis, model.placement.point(self.rig.chassis.cm), model.placement.pitch_rad)

    def pressure_pa(self, depth: np.ndarray, width: float) -> np.ndarray:
        s = self.soil
        return np.asarray(relations.bekker_pressure_pa(np.maximum(depth, 0.0), width, s.n, s.kc, s.kphi))

    def memory_pressure_pa(self, x: np.ndarray, depth: np.ndarray, width: float) -> np.ndarray:
        """Bekker pressure at sinkage ``depth`` where it is deeper than the rut remembered at ``x``; above the
        rut the elastic unload line over ``rebound_m``; nothing above the snow surface."""
        rut = self.rut[self._cells(x)]
        fresh = self.pressure_pa(depth, width)
        unload = np.minimum(np.maximum(1.0 - (rut - depth) / self.snow.rebound_m, 0.0), 1.0)
        reload = self.pressure_pa(rut, width) * unload
        return np.where(depth > 0.0, np.where(depth >= rut, fresh, reload), 0.0)

    def _cells(self, x: np.ndarray) -> np.ndarray:
        # np.minimum/np.maximum: np.clip costs ~5x more on arrays this small (the update runs at 2.4 kHz)
        return np.minimum(np.maximum(((x - self.x0) / RUT_CELL_M).astype(int), 0), len(self.rut) - 1)

    def apply(self, mbs: Any, t: float, step: int) -> None:
        """Refresh the segment, ski and belly loads (every ``SNOW_EVERY_STEPS`` steps); outputs wait for
        ``totals`` (the sampling rate, not the update rate)."""
        if (step - 1) % SNOW_EVERY_STEPS:
            return
        dt = 0.0 if self._last_t is None else t - self._last_t
        self._last_t = t
        q = np.asarray(mbs.systemData.GetODE2Coordinates(copy=False))
        qt = np.asarray(mbs.systemData.GetODE2Coordinates_t(copy=False))
        n = len(self.loads)
        poses = self._reference + q[self._seg0 : self._seg0 + 3 * n].reshape(n, 3)
        vel = qt[self._seg0 : self._seg0 + 3 * n].reshape(n, 3)
        forces = self._segment_forces(poses, vel, dt)
        for k in np.flatnonzero((forces != self.forces).any(axis=1)):
            mbs.SetLoadParameter(self.loads[k], "loadVector", [forces[k, 0], forces[k, 1], 0.0])
        self.forces = forces
        self._ski_now = self._ski(q, qt)
        if self.belly is not None:
            self._belly(mbs, q, qt)
        mbs.SetLoadParameter(self.front_load, "loadVector", [self._ski_now[0], self._ski_now[1], 0.0])

    def _segment_forces(self, poses: np.ndarray, vel: np.ndarray, dt: float) -> np.ndarray:
        """Loads (n, 2) on the segments' outer-surface points; updates j, the contact flags and the rut.

        A segment's outward normal is (sin a, -cos a) (down on the lower run), its tangent (cos a, sin a)."""
        s = self.soil
        a = poses[:, 2]
        sin_a, cos_a = np.sin(a), np.cos(a)
        bottom_x, bottom_z = poses[:, 0] + self.r_j * sin_a, poses[:, 1] - self.r_j * cos_a
        depth = self.snow.surface_z_m - bottom_z
        p = np.where(cos_a > 0.5, self.memory_pressure_pa(bottom_x, depth, self.width), 0.0)  # facing down
        contact = p > 0.0
        # belt slip speed over the ground along the tangent: v . t + omega r_j (the outer surface's spin)
        v_t = vel[:, 0] * cos_a + vel[:, 1] * sin_a + vel[:, 2] * self.r_j
        self.j = np.where(contact, np.where(self.contact, self.j, 0.0) + v_t * dt, 0.0)
        self.contact = contact
        tau = relations.janosi_hanamoto_shear_pa(
            p, np.abs(self.j), s.cohesion_pa, self.phi, s.shear_modulus_k_m
        )
        shear = np.asarray(tau) * self.area * contact
        if self.bulldoze:  # a lug pushing its own wedge cannot pass more than its passive force (eq. 16)
            cap = grousers.grouser_force_per_width_n_per_m(
                self.lug,
                self.snow.unit_weight_n_m3,
                cast(Any, p),
                s.cohesion_pa,
                self.phi,  # element-wise
            )
            shear = np.minimum(shear, np.asarray(cap) * self.width)
        push, drag = p * self.area, np.sign(self.j) * shear
        forces = np.empty((len(a), 2))
        forces[:, 0] = -push * sin_a - drag * cos_a
        forces[:, 1] = push * cos_a - drag * sin_a
        self._state = (a, bottom_x, depth, v_t)
        if contact.any():
            bottom = np.column_stack([bottom_x[contact], bottom_z[contact]])
            self._remember(bottom, np.column_stack([cos_a[contact], sin_a[contact]]), self.half)
        return forces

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
        """Keep the deepest sinkage reached under each pressing segment's (cell's) length (the rut)."""
        if len(bottom) == 0:
            return
        offsets = np.arange(-half, half + 1e-12, RUT_CELL_M)
        pts = bottom[:, None, :] + offsets[None, :, None] * tangent[:, None, :]
        depth = (self.snow.surface_z_m - pts[..., 1]).ravel()
        np.maximum.at(self.rut, self._cells(pts[..., 0].ravel()), depth)

    def _ski(self, q: np.ndarray, qt: np.ndarray) -> tuple[float, float]:
        """(x, z) force of the snow on the skis: Bekker pressure on the plates, compaction resistance backwards."""
        f, s = self.rig.front, self.soil
        if f.kind != "skis":
            return 0.0, 0.0
        z = self._front_ref[1] + float(q[self._front + 1]) - f.radius_m
        depth = max(self.snow.surface_z_m - z, 0.0)
        if depth == 0.0:  # skis above the snow (plain floats: this runs at the update rate)
            return 0.0, 0.0
        pressure = float(relations.bekker_pressure_pa(depth, f.ski_width_m, s.n, s.kc, s.kphi))
        lift = f.count * f.ski_width_m * f.ski_length_m * pressure
        drag = f.count * float(relations.compaction_resistance_n(depth, f.ski_width_m, s.n, s.kc, s.kphi))
        # opposes the ski's motion; regularised over 0.1 m/s so a standing sled sees no chattering drag
        return drag * min(max(-float(qt[self._front]) / 0.1, -1.0), 1.0), lift

    def totals(self) -> list[float]:
        """Track (normal, thrust, resistance) N, deepest sinkage mm, ski (lift, drag) N, contact length mm,
        mean slip speed of the belt over the snow (m/s, rearward); of the last update."""
        a, bottom_x, depth, v_t = self._state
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
