"""Hard-road contact of the full vehicle as per-body loads (type 2; thesis 5.12, figure 33 .spf values).

Side view, SI, telasto frame (x rearward, z up). Every track segment touches the road at the middle of its
outer surface, the lugs standing ``lug_height_m`` proud of it; the front wheel at its lowest point. Normal
force: the linear law of ``telasto.library.to_vehicle.hard_road_contact`` (k pen) plus the IMPACT damping
ramped in over the penetration depth (thesis eq. 20); friction: Adams' CONTACT law, linear up to mu_s at the
stiction velocity, then the STEP cubic to mu_d at the friction velocity. Refreshed every step in the pre-step
function (why not a GeneralContact road strip: see ``contacts.py``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from telasto.sim.rig import ContactParams
from telasto.sim.vehicle.placement import ground_height_m
from telasto.sim.vehicle_rig import HardRoad, VehicleRig

if TYPE_CHECKING:
    from telasto.sim.vehicle.model import VehicleModel

SLOPE_DX_M = 0.01  # finite difference for the road's slope (profiled roads)


def step_cubic(x: np.ndarray, x0: float, h0: float, x1: float, h1: float) -> np.ndarray:
    """Adams STEP element-wise: h0 below x0, h1 above x1, the cubic in between."""
    r = np.clip((x - x0) / (x1 - x0), 0.0, 1.0)
    return h0 + (h1 - h0) * r * r * (3.0 - 2.0 * r)


def contact_forces(
    c: ContactParams, pen: np.ndarray, pen_rate: np.ndarray, slip: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(normal N >= 0, friction N opposing ``slip``) of penetrations ``pen`` (m) and slip speeds (m/s)."""
    inside = pen > 0.0
    damping = step_cubic(pen, 0.0, 0.0, c.penetration_depth_m, c.max_damping_ns_per_m)
    normal = np.where(inside, np.clip(c.stiffness_n_per_m * pen + damping * pen_rate, 0.0, None), 0.0)
    speed = np.abs(slip)
    mu = np.where(
        speed < c.stiction_velocity_m_s,
        c.mu_static * speed / c.stiction_velocity_m_s,
        step_cubic(speed, c.stiction_velocity_m_s, c.mu_static, c.friction_velocity_m_s, c.mu_dynamic),
    )
    return normal, -np.sign(slip) * mu * normal


class RoadGround:
    """Per-segment and front-wheel road loads; ``totals`` gives the last (normal, thrust, 0, max pen)."""

    def __init__(self, mbs: Any, rig: VehicleRig, bottoms: list[Any], front_marker: Any) -> None:
        import exudyn.itemInterface as eii  # noqa: N813 (the name Exudyn's examples use)

        assert isinstance(rig.terrain, HardRoad)
        self.rig, self.road = rig, rig.terrain
        tr = rig.track_system.track
        self.r_j, self.lugs, self.pitch = 0.5 * tr.thickness_m, tr.lug_height_m, tr.pitch_m
        self.loads = [
            mbs.AddLoad(eii.LoadForceVector(markerNumber=m, loadVector=[0.0, 0.0, 0.0])) for m in bottoms
        ]
        self.front_load = mbs.AddLoad(
            eii.LoadForceVector(markerNumber=front_marker, loadVector=[0.0, 0.0, 0.0])
        )
        self.front_torque = mbs.AddLoad(
            eii.LoadTorqueVector(markerNumber=front_marker, loadVector=[0.0, 0.0, 0.0])
        )
        self.forces = np.zeros((len(bottoms), 2))
        self._flat_normal = np.tile([0.0, 1.0], (len(bottoms), 1))
        self._flat_tangent = np.tile([1.0, 0.0], (len(bottoms), 1))
        self._front_xz = np.zeros(2)
        zero = np.zeros(len(bottoms))
        self._last: tuple[np.ndarray, ...] = (zero, zero, np.zeros((len(bottoms), 2)), zero)
        self._seg0 = self._front = 0
        self._reference = np.zeros((len(bottoms), 3))
        self._front_ref = np.zeros(2)

    def bind(self, model: VehicleModel) -> None:
        """Take the state indices after the system is assembled."""
        self._seg0 = model.mbs.GetNodeODE2Index(model.segment_nodes[0])
        self._front = model.mbs.GetNodeODE2Index(model.nodes["front"])
        self._reference = model.segment_reference
        self._front_ref = model.placement.point(self.rig.front.center)

    def _frame(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Road height, unit normal and unit tangent (+x) at ``x`` (a flat road skips the profile lookups)."""
        if not self.road.profile:
            ones = np.ones_like(x)
            return ones * self.road.surface_z_m, self._flat_normal[: len(x)], self._flat_tangent[: len(x)]
        h = ground_height_m(self.rig, x)
        slope = (ground_height_m(self.rig, x + SLOPE_DX_M) - ground_height_m(self.rig, x - SLOPE_DX_M)) / (
            2 * SLOPE_DX_M
        )
        norm = np.sqrt(1.0 + slope**2)
        return (
            h,
            np.column_stack([-slope, np.ones_like(slope)]) / norm[:, None],
            np.column_stack([np.ones_like(slope), slope]) / norm[:, None],
        )

    def apply(self, mbs: Any, t: float, step: int) -> None:
        """Refresh the loads from the current state (every step: the contact damping needs it)."""
        q = np.asarray(mbs.systemData.GetODE2Coordinates(copy=False))
        qt = np.asarray(mbs.systemData.GetODE2Coordinates_t(copy=False))
        n = len(self.loads)
        poses = self._reference + q[self._seg0 : self._seg0 + 3 * n].reshape(n, 3)
        vel = qt[self._seg0 : self._seg0 + 3 * n].reshape(n, 3)
        a = poses[:, 2]
        outward = np.column_stack([np.sin(a), -np.cos(a)])
        point = poses[:, :2] + self.r_j * outward
        v_point = vel[:, :2] + vel[:, 2:3] * self.r_j * np.column_stack([-outward[:, 1], outward[:, 0]])
        h, normal, tangent = self._frame(point[:, 0])
        pen = (h + self.lugs - point[:, 1]) * normal[:, 1]
        slip = np.sum(v_point * tangent, axis=1)
        fn, ft = contact_forces(self.road.contact, pen, -np.sum(v_point * normal, axis=1), slip)
        forces = fn[:, None] * normal + ft[:, None] * tangent
        for k in np.flatnonzero(np.any(forces != self.forces, axis=1)):
            mbs.SetLoadParameter(self.loads[k], "loadVector", [forces[k, 0], forces[k, 1], 0.0])
        self.forces = forces
        self._front_xz = self._front_force(mbs, q, qt)
        self._last = (a, pen, point, slip)  # totals are evaluated only when sampled

    def _front_force(self, mbs: Any, q: np.ndarray, qt: np.ndarray) -> np.ndarray:
        """Load the front wheel (force at its centre plus the friction moment); returns the (x, z) force."""
        f, i = self.rig.front, self._front
        x, z = self._front_ref[0] + q[i], self._front_ref[1] + q[i + 1]
        h, normal, tangent = self._frame(np.array([x]))
        pen = (h - (z - f.radius_m)) * normal[:, 1]
        v = np.array([qt[i] + qt[i + 2] * f.radius_m, qt[i + 1]])  # contact point: v + omega x (0, -R)
        fn, ft = contact_forces(f.contact, pen, -(normal @ v), tangent @ v)
        force = fn[0] * normal[0] + ft[0] * tangent[0]
        mbs.SetLoadParameter(self.front_load, "loadVector", [force[0], force[1], 0.0])
        # moment of the contact force about the centre: r = (0, -R) -> r x F = R F_x
        mbs.SetLoadParameter(self.front_torque, "loadVector", [0.0, 0.0, f.radius_m * force[0]])
        return np.asarray(force, dtype=float)

    def totals(self) -> list[float]:
        """Track (normal, thrust, 0) N, deepest penetration mm, front (normal, x force) N, contact length mm,
        mean slip speed of the flat contact over the road (m/s, rearward)."""
        a, pen, point, slip = self._last
        inside = pen > 0
        flat = inside & (np.abs(np.sin(a)) < 0.1)  # the slip of the flat contact, not the tips
        return [
            float(np.sum(self.forces[:, 1])),
            float(-np.sum(self.forces[:, 0])),  # track thrust on the road, forward (-x) positive
            0.0,
            float(np.max(pen, initial=0.0)) * 1e3,
            float(self._front_xz[1]),
            float(self._front_xz[0]),
            (float(np.ptp(point[inside, 0])) + self.pitch) * 1e3 if inside.any() else 0.0,
            float(np.mean(slip[flat])) if flat.any() else 0.0,
        ]
