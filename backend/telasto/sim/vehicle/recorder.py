"""Per-step bookkeeping of a full-vehicle run: controller, ground loads, sampling, divergence watch.

Runs in the pre-step user function; reads the Exudyn state through a few vectorised calls. Frame: telasto side
view (x rearward, z up); the vehicle drives towards -x, so its forward speed is -v_x of the chassis. The
controller acts on the sprocket speed relative to the chassis and its reaction torque acts on the chassis.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from telasto.sim.engine import exu
from telasto.sim.recorder import DivergenceWatch
from telasto.sim.track_element import TrackElement
from telasto.sim.vehicle.drive import VehicleDrive
from telasto.sim.vehicle.losses import VehicleAudit
from telasto.sim.vehicle.model import VehicleModel
from telasto.sim.vehicle.poses import PoseLog
from telasto.sim_contract.vehicle_rig import CHASSIS

SETTLE_S = 0.5  # static settle under gravity, sprocket held, before the speed ramp starts
MAX_PITCH_DEG = 45.0
MAX_JOINT_GAP_M = 0.02  # a connection stretched this far is torn: the model diverged
KEYS = (
    "time_s",
    "sprocket_torque_nm",
    "track_speed_kmh",
    "vehicle_speed_kmh",
    "pitch_deg",
    "chassis_z_mm",
    "front_travel_mm",
    "f_spring_mm",
    "r_spring_mm",
    "ground_normal_n",
    "ground_thrust_n",
    "ground_resistance_n",
    "max_sinkage_mm",
    "front_normal_n",
    "front_resistance_n",
    "contact_length_mm",
    "belt_slip_speed_m_s",
    "belly_drag_n",
    "belly_normal_n",
    "belly_contact_mm",
    "rear_bump_stop_n",
    "front_stop_n",
    "aero_drag_n",
    "ski_friction_n",
)


class VehicleRecorder(DivergenceWatch):
    """Callable state of the pre-step user function of a vehicle run."""

    def __init__(self, model: VehicleModel) -> None:
        self.model, self.ground = model, model.ground
        mbs, s = model.mbs, model.settings
        self.drive = VehicleDrive.for_run(model.rig, s)
        self.aero_n = 0.0  # the aerodynamic drag applied, +x (rearward)
        super().__init__()
        self.rows: list[list[float]] = []
        self._next_sample = 0.0
        self._torque = 0.0
        self._n = len(model.segment_nodes)
        self._seg0 = mbs.GetNodeODE2Index(model.segment_nodes[0])
        self._idx = {name: mbs.GetNodeODE2Index(node) for name, node in model.nodes.items()}
        self._springs = {f.name: f for f in model.rig.forces if f.kind == "spring_damper"}
        self._start: dict[str, float] = {}
        self.poses = PoseLog(model)  # segment and body poses at pose_rate_hz (the 3D view)
        # the loss budget needs the compiled element's force log (the Exudyn-item formulation has none) and
        # Velocity Verlet (the vehicle's forces are logged at the state of its one force call a step)
        compiled = isinstance(model.general_contact, TrackElement) and s.integrator == "VelocityVerlet"
        self.audit = VehicleAudit(model, s.window_s) if compiled else None

    def pre_step(self, mbs: Any, t: float) -> bool:
        self.steps += 1
        self.last_time_s = t
        qt = mbs.systemData.GetODE2Coordinates_t(copy=False)
        if (self.steps - 1) % self.model.settings.controller_every_steps == 0:
            omega = float(qt[self._idx["sprocket"] + 2] - qt[self._idx[CHASSIS] + 2])
            self._torque = self.drive.update(t - SETTLE_S, omega if math.isfinite(omega) else 0.0)
            drive, reaction = self.model.torque_loads
            mbs.SetLoadParameter(drive, "loadVector", [0.0, 0.0, self._torque])
            mbs.SetLoadParameter(reaction, "loadVector", [0.0, 0.0, -self._torque])
            self._aero(mbs, float(qt[self._idx[CHASSIS]]))
        self.ground.apply(mbs, t, self.steps)
        if self.audit is not None and t >= self.audit.opens_s:  # after the controller and the ground
            self.audit.aero_n = self.aero_n
            self.audit.step(mbs, t, self._torque)
        if t + 1e-12 >= self._next_sample:
            self._next_sample += 1.0 / self.model.settings.sample_rate_hz
            return self._sample(mbs, t)
        return True

    def _sample(self, mbs: Any, t: float) -> bool:
        q = np.asarray(mbs.systemData.GetODE2Coordinates(copy=False))
        qt = np.asarray(mbs.systemData.GetODE2Coordinates_t(copy=False))
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qt))):
            return self._diverge(t, "non-finite state")
        poses = self.model.segment_reference + q[self._seg0 : self._seg0 + 3 * self._n].reshape(self._n, 3)
        gap = self._max_joint_gap(poses)
        if gap > MAX_JOINT_GAP_M:
            return self._diverge(t, f"a track connection stretched by {gap * 1e3:.0f} mm")
        c = self._idx[CHASSIS]
        pitch = math.degrees(self.model.placement.pitch_rad + float(q[c + 2]))
        if abs(pitch) > MAX_PITCH_DEG:
            return self._diverge(t, f"the vehicle pitched {pitch:.0f} deg")
        omega = float(qt[self._idx["sprocket"] + 2] - qt[c + 2])
        r_eff = self.model.rig.track_system.controller.effective_radius_m
        self.rows.append(
            [
                t,
                self._torque,
                omega * r_eff * 3.6,
                -float(qt[c]) * 3.6,
                pitch,
                float(q[c + 1]) * 1e3,
                self._front_travel_mm(q),
                self._spring_change_mm(mbs, "f_spring_damper"),
                self._spring_change_mm(mbs, "r_spring_damper"),
                *self.ground.totals(),
                *self._belly_and_stops(mbs),
            ]
        )
        if self.poses.due(t):
            self.poses.record(t, q)
        return True

    def _aero(self, mbs: Any, vx: float) -> None:
        """Aerodynamic drag on the chassis for its current speed (refreshed with the controller: the speed
        changes little in 4 steps)."""
        aero = self.model.rig.aero
        if aero is None or self.model.aero_load is None or not math.isfinite(vx):
            return
        self.aero_n = aero.drag_n(vx)
        mbs.SetLoadParameter(self.model.aero_load, "loadVector", [self.aero_n, 0.0, 0.0])

    def _belly_and_stops(self, mbs: Any) -> list[float]:
        """Belly drag (+x) and vertical force N and wetted length mm (type 3); the linkage bump stops' and the
        front travel stops' forces N, compression positive (the front's rebound stop pulling: negative)."""
        belly = getattr(self.ground, "belly", None)
        drag, normal, wet = (0.0, 0.0, 0.0) if belly is None else belly.totals_now
        stops, out = self.model.stops, exu.OutputVariableType

        def tension(name: str) -> float:  # the force vector projected on the line i -> j
            if name not in stops:
                return 0.0
            d = np.asarray(mbs.GetObjectOutput(stops[name], out.Displacement))
            f = np.asarray(mbs.GetObjectOutput(stops[name], out.Force))
            return float(f @ d) / max(float(np.linalg.norm(d)), 1e-12)

        rear = -sum(tension(s.name) for s in self.model.rig.stops)
        ski_friction = float(getattr(self.ground, "ski_friction_n", 0.0))
        front = -(tension("front_bump") + tension("front_rebound"))
        return [drag, normal, wet * 1e3, rear, front, self.aero_n, ski_friction]

    def _max_joint_gap(self, poses: np.ndarray) -> float:
        half = 0.5 * self.model.rig.track_system.track.pitch_m
        axis = np.column_stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])])
        rear = poses[:, :2] + half * axis
        front_next = np.roll(poses[:, :2] - half * axis, -1, axis=0)
        return float(np.max(np.linalg.norm(front_next - rear, axis=1)))

    def _front_travel_mm(self, q: np.ndarray) -> float:
        """Front ski/wheel bump travel (mm, + = compression): its move along the chassis z axis."""
        c, f = self._idx[CHASSIS], self._idx["front"]
        place, rig = self.model.placement, self.model.rig
        angle = place.pitch_rad + float(q[c + 2])
        rel = place.point(rig.front.center) + q[f : f + 2] - place.point(rig.chassis.cm) - q[c : c + 2]
        z_local = -math.sin(angle) * rel[0] + math.cos(angle) * rel[1]
        return float(z_local - (rig.front.center[1] - rig.chassis.cm[1])) * 1e3

    def _spring_change_mm(self, mbs: Any, name: str) -> float:
        """Compression (mm) of a linkage spring relative to its length at t = 0."""
        spring = self._springs.get(name)
        if spring is None:
            return 0.0
        pos = exu.OutputVariableType.Position
        mi = self.model.point_markers[(spring.body_i, round(spring.i_at[0], 9), round(spring.i_at[1], 9))]
        mj = self.model.point_markers[(spring.body_j, round(spring.j_at[0], 9), round(spring.j_at[1], 9))]
        d = np.asarray(mbs.GetMarkerOutput(mj, pos))[:2] - np.asarray(mbs.GetMarkerOutput(mi, pos))[:2]
        length = float(np.hypot(*d))
        start = self._start.setdefault(name, length)
        return (start - length) * 1e3

    def series(self) -> dict[str, np.ndarray]:
        data = np.array(self.rows, dtype=float).reshape(-1, len(KEYS))
        out = {key: data[:, i].copy() for i, key in enumerate(KEYS)}
        # the run page plots the type-1 pair; here both are the drive speed omega_rel x pitch radius
        out["sprocket_speed_kmh"] = out["track_speed_kmh"].copy()
        return out
