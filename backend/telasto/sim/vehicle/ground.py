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
* skis: Bekker pressure on the ski plates (fresh snow) and their compaction resistance (Bekker's R_c).
The horizontal component of the normal force on an inclined segment is the track's compaction resistance.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from telasto.sim.vehicle_rig import SoftSoil, VehicleRig
from telasto.terra import grousers, relations

if TYPE_CHECKING:
    from telasto.sim.vehicle.model import VehicleModel

RUT_CELL_M = 0.005  # resolution of the terrain memory along x
FLAT_SIN = 0.1  # segments within ~6 deg of horizontal count as the flat contact (slip measurement)
SNOW_EVERY_STEPS = 2  # snow loads are refreshed this often (the controller's default period)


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
        self.totals_now = [0.0] * 8
        self.contact_length_m = self.slip_speed_m_s = 0.0
        self._last_t: float | None = None
        self._seg0 = self._front = 0
        self._reference = np.zeros((n, 3))
        self._front_ref = np.zeros(2)

    def bind(self, model: VehicleModel) -> None:
        """Take the state indices after the system is assembled."""
        self._seg0 = model.mbs.GetNodeODE2Index(model.segment_nodes[0])
        self._front = model.mbs.GetNodeODE2Index(model.nodes["front"])
        self._reference = model.segment_reference
        self._front_ref = model.placement.point(self.rig.front.center)

    def pressure_pa(self, depth: np.ndarray, width: float) -> np.ndarray:
        s = self.soil
        return np.asarray(relations.bekker_pressure_pa(np.clip(depth, 0.0, None), width, s.n, s.kc, s.kphi))

    def apply(self, mbs: Any, t: float, step: int) -> None:
        """Refresh the segment and ski loads (every ``SNOW_EVERY_STEPS`` steps)."""
        if (step - 1) % SNOW_EVERY_STEPS:
            return
        dt = 0.0 if self._last_t is None else t - self._last_t
        self._last_t = t
        q = np.asarray(mbs.systemData.GetODE2Coordinates(copy=False))
        qt = np.asarray(mbs.systemData.GetODE2Coordinates_t(copy=False))
        n = len(self.loads)
        poses = self._reference + q[self._seg0 : self._seg0 + 3 * n].reshape(n, 3)
        vel = qt[self._seg0 : self._seg0 + 3 * n].reshape(n, 3)
        forces, depth = self._segment_forces(poses, vel, dt)
        for k in np.flatnonzero(np.any(forces != self.forces, axis=1)):
            mbs.SetLoadParameter(self.loads[k], "loadVector", [forces[k, 0], forces[k, 1], 0.0])
        self.forces = forces
        ski = self._ski(q, qt)
        mbs.SetLoadParameter(self.front_load, "loadVector", [ski[0], ski[1], 0.0])
        normal = np.column_stack([np.sin(poses[:, 2]), -np.cos(poses[:, 2])])
        along_normal = -np.sum(forces * normal, axis=1)  # the normal (pressure) part of each load
        pressure_x = along_normal * -normal[:, 0]
        self.totals_now = [
            float(np.sum(forces[:, 1])),
            float(-np.sum(forces[:, 0] - pressure_x)),  # shear thrust, forward (-x) positive
            float(np.sum(pressure_x)),  # compaction (normal-force) resistance of the track, +x
            float(np.max(depth[self.contact], initial=0.0)),
            ski[1],
            ski[0],
            self.contact_length_m,
            self.slip_speed_m_s,
        ]

    def _segment_forces(self, poses: np.ndarray, vel: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        s = self.soil
        a = poses[:, 2]
        normal = np.column_stack([np.sin(a), -np.cos(a)])  # outward from the loop (down on the lower run)
        tangent = np.column_stack([np.cos(a), np.sin(a)])
        bottom = poses[:, :2] + self.r_j * normal
        depth = self.snow.surface_z_m - bottom[:, 1]
        cells = np.clip(((bottom[:, 0] - self.x0) / RUT_CELL_M).astype(int), 0, len(self.rut) - 1)
        rut = self.rut[cells]
        fresh = self.pressure_pa(depth, self.width)
        reload = self.pressure_pa(rut, self.width) * np.clip(
            1.0 - (rut - depth) / self.snow.rebound_m, 0.0, 1.0
        )
        p = np.where(depth >= rut, fresh, reload)
        p = np.where((normal[:, 1] < -0.5) & (depth > 0.0), p, 0.0)
        contact = p > 0.0
        xs = bottom[contact, 0]
        self.contact_length_m = float(np.ptp(xs)) + 2 * self.half if len(xs) else 0.0
        spin = vel[:, 2:3] * self.r_j * np.column_stack([-normal[:, 1], normal[:, 0]])
        v_t = np.sum((vel[:, :2] + spin) * tangent, axis=1)  # belt slip speed over the ground
        # slip from the flat part only: where the belt enters the snow it moves forward over it (approach)
        ref = float(np.angle(np.mean(np.exp(1j * a[contact])))) if contact.any() else 0.0  # circular mean
        flat = contact & (np.abs(np.sin(a - ref)) < FLAT_SIN)  # near the run's median angle (pitched run)
        self.slip_speed_m_s = float(np.mean(v_t[flat])) if flat.any() else 0.0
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
        forces = -(p * self.area)[:, None] * normal - (np.sign(self.j) * shear)[:, None] * tangent
        self._remember(bottom[contact], tangent[contact])
        return forces, depth

    def _remember(self, bottom: np.ndarray, tangent: np.ndarray) -> None:
        """Keep the deepest sinkage reached under each pressing segment's length (the rut)."""
        if len(bottom) == 0:
            return
        offsets = np.arange(-self.half, self.half + 1e-12, RUT_CELL_M)
        pts = bottom[:, None, :] + offsets[None, :, None] * tangent[:, None, :]
        depth = (self.snow.surface_z_m - pts[..., 1]).ravel()
        cells = np.clip(((pts[..., 0] - self.x0) / RUT_CELL_M).astype(int).ravel(), 0, len(self.rut) - 1)
        np.maximum.at(self.rut, cells, depth)

    def _ski(self, q: np.ndarray, qt: np.ndarray) -> tuple[float, float]:
        """(x, z) force of the snow on the skis: Bekker pressure on the plates, compaction resistance backwards."""
        f, s = self.rig.front, self.soil
        if f.kind != "skis":
            return 0.0, 0.0
        z = self._front_ref[1] + q[self._front + 1] - f.radius_m
        depth = max(self.snow.surface_z_m - z, 0.0)
        lift = (
            f.count
            * f.ski_width_m
            * f.ski_length_m
            * float(self.pressure_pa(np.array([depth]), f.ski_width_m)[0])
        )
        drag = f.count * float(relations.compaction_resistance_n(depth, f.ski_width_m, s.n, s.kc, s.kphi))
        # opposes the ski's motion; regularised over 0.1 m/s so a standing sled sees no chattering drag
        return drag * float(np.clip(-qt[self._front] / 0.1, -1.0, 1.0)), lift

    def totals(self) -> list[float]:
        """Track (normal, thrust, resistance) N, deepest sinkage mm, ski (lift, drag) N, contact length mm,
        mean slip speed of the belt over the snow (m/s, rearward)."""
        t = self.totals_now
        return [t[0], t[1], t[2], t[3] * 1e3, t[4], t[5], t[6] * 1e3, t[7]]
