"""Hard-road contact of the full vehicle as compiled connectors (type 2; thesis 5.12, figure 33 .spf values).

Side view, SI; Exudyn plane (X, Y) = telasto (x, z), x rearward, z up. Every track segment touches the road at
the middle of its outer surface, the lugs standing ``lug_height_m`` proud of it; the front wheel at its lowest
point. Normal force: the linear law of ``telasto.library.to_vehicle.hard_road_contact`` (k pen) plus the IMPACT
damping ramped in over the penetration depth (thesis eq. 20); friction: Adams' CONTACT law, linear up to mu_s
at the stiction velocity, then the STEP cubic to mu_d at the friction velocity. The road is flat or a profile
z(x), piecewise linear and held at its ends.

The law is written once (``RoadLaw``) over an ``ops`` namespace: ``exudyn.symbolic`` compiles it into the
connectors' user functions (no Python in the time step: a Cartesian spring-damper per segment from a ground
point to its contact point, a rigid-body spring-damper to the front wheel, which also sees the wheel's spin),
and numpy evaluates it for the sampled outputs. (Why not a GeneralContact road strip: see ``contacts.py``.)
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

import numpy as np

from telasto.sim.engine import eii
from telasto.sim.vehicle.bound_model import BoundModel
from telasto.sim.vehicle.profile import NUMPY_OPS, profile_height_m, profile_slope
from telasto.sim_contract.rig import ContactParams
from telasto.sim_contract.vehicle_rig import HardRoad, VehicleRig


def _step01(r: Any) -> Any:
    """Adams STEP from 0 at r = 0 to 1 at r = 1, for r already clipped to [0, 1]."""
    return r * r * (3.0 - 2.0 * r)


@dataclass(frozen=True)
class RoadLaw:
    """One road contact: surface ``profile`` (or flat ``surface_z_m``), the .spf law, a height offset (lugs).

    Written for small expression trees (the compiled form evaluates a tree per call and per reuse): a flat
    road skips the profile, and everything is gated by ``where(pen > 0, ...)``, which the compiled
    ``IfThenElse`` short-cuts for the segments off the road."""

    contact: ContactParams
    surface_z_m: float
    profile: tuple[tuple[float, float], ...]
    offset_m: float = 0.0

    def frame(self, x: Any, ops: Any) -> tuple[Any, Any, Any, Any, Any]:
        """(height + offset, normal x, normal z, tangent x, tangent z) of a profiled road at ``x``."""
        h = profile_height_m(self.profile, x, ops) + self.offset_m
        s = profile_slope(self.profile, x)
        norm = ops.sqrt(1.0 + s * s)
        return h, -s / norm, 1.0 / norm, 1.0 / norm, s / norm

    def force(self, x: Any, z: Any, vx: Any, vz: Any, ops: Any) -> tuple[Any, Any]:
        """(x, z) force (N) of the road on a contact point at (x, z) moving at (vx, vz)."""
        if not self.profile:
            pen = self.surface_z_m + self.offset_m - z
            normal = self.normal_n(pen, -vz, ops)
            fx, fz = self.friction_n(vx, normal, ops), normal
        else:
            h, nx, nz, tx, tz = self.frame(x, ops)
            pen = (h - z) * nz
            normal = self.normal_n(pen, -(vx * nx + vz * nz), ops)
            friction = self.friction_n(vx * tx + vz * tz, normal, ops)
            fx, fz = normal * nx + friction * tx, normal * nz + friction * tz
        zero = 0.0 * pen
        return ops.where(pen > 0.0, fx, zero), ops.where(pen > 0.0, fz, zero)

    def normal_n(self, pen: Any, pen_rate: Any, ops: Any) -> Any:
        """k pen + the IMPACT damping (ramped in over the penetration depth), never pulling (for pen > 0)."""
        c = self.contact
        r = ops.min(ops.max(pen * (1.0 / c.penetration_depth_m), 0.0), 1.0)
        damping = c.max_damping_ns_per_m * _step01(r)
        return ops.max(c.stiffness_n_per_m * pen + damping * pen_rate, 0.0)

    def friction_n(self, slip: Any, normal: Any, ops: Any) -> Any:
        """Coulomb friction opposing ``slip`` (m/s): mu_s slip / v_s below v_s, then STEP to mu_d at v_f."""
        c = self.contact
        speed = ops.abs(slip)
        span = max(c.friction_velocity_m_s - c.stiction_velocity_m_s, 1e-9)
        ramp = ops.min(speed * (1.0 / c.stiction_velocity_m_s), 1.0)
        fade = _step01(ops.min(ops.max((speed - c.stiction_velocity_m_s) * (1.0 / span), 0.0), 1.0))
        mu = c.mu_static * ramp + (c.mu_dynamic - c.mu_static) * fade
        return -ops.sign(slip) * mu * normal


class RoadGround:
    """Road connectors for every segment and the front wheel; ``totals`` evaluates the outputs when sampled."""

    def __init__(self, mbs: Any, rig: VehicleRig, bottoms: list[Any], front_marker: Any) -> None:
        assert isinstance(rig.terrain, HardRoad)
        self.rig, self.road = rig, rig.terrain
        tr = rig.track_system.track
        self.r_j, self.pitch = 0.5 * tr.thickness_m, tr.pitch_m
        road = self.road
        self.track_law = RoadLaw(road.contact, road.surface_z_m, road.profile, tr.lug_height_m)
        self.front_law = RoadLaw(rig.front.contact, road.surface_z_m, road.profile)
        ground = mbs.AddObject(eii.ObjectGround(referencePosition=[0, 0, 0]))
        origin = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
        frame = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
        self.keep_alive = [_segment_function(mbs, self.track_law), _wheel_function(mbs, self.front_law, rig)]
        self.connectors = [
            mbs.AddObject(
                eii.ObjectConnectorCartesianSpringDamper(
                    markerNumbers=[origin, m], springForceUserFunction=self.keep_alive[0]
                )
            )
            for m in bottoms
        ]
        self.front_connector = mbs.AddObject(
            eii.ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[frame, front_marker], springForceTorqueUserFunction=self.keep_alive[1]
            )
        )
        self._mbs: Any = None
        self._seg0 = self._front = 0
        self._reference = np.zeros((len(bottoms), 3))
        self._front_ref = np.zeros(2)

    def bind(self, model: BoundModel) -> None:
        """Take the state indices after the system is assembled."""
        self._mbs = model.mbs
        self._seg0 = model.mbs.GetNodeODE2Index(model.segment_nodes[0])
        self._front = model.mbs.GetNodeODE2Index(model.nodes["front"])
        self._reference = model.segment_reference
        self._front_ref = model.placement.point(self.rig.front.center)

    def apply(self, mbs: Any, t: float, step: int) -> None:
        """Nothing to do in the step: the connectors compute the road forces."""

    def totals(self) -> list[float]:
        """Track (normal, thrust, 0) N, deepest penetration mm, front (normal, x force) N, contact length mm,
        mean slip speed of the flat contact over the road (m/s, rearward)."""
        q = np.asarray(self._mbs.systemData.GetODE2Coordinates(copy=False))
        qt = np.asarray(self._mbs.systemData.GetODE2Coordinates_t(copy=False))
        n = len(self.connectors)
        poses = self._reference + q[self._seg0 : self._seg0 + 3 * n].reshape(n, 3)
        vel = qt[self._seg0 : self._seg0 + 3 * n].reshape(n, 3)
        a = poses[:, 2]
        outward = np.column_stack([np.sin(a), -np.cos(a)])
        point = poses[:, :2] + self.r_j * outward
        v_point = vel[:, :2] + vel[:, 2:3] * self.r_j * np.column_stack([-outward[:, 1], outward[:, 0]])
        fx, fz = self.track_law.force(point[:, 0], point[:, 1], v_point[:, 0], v_point[:, 1], NUMPY_OPS)
        pen, slip = self._penetration_and_slip(point, v_point)
        front = self._front_force(q, qt)
        inside = pen > 0
        flat = inside & (np.abs(np.sin(a)) < 0.1)  # the slip of the flat contact, not the tips
        return [
            float(np.sum(fz)),
            float(-np.sum(fx)),  # track thrust on the road, forward (-x) positive
            0.0,
            float(np.max(pen, initial=0.0)) * 1e3,
            float(front[1]),
            float(front[0]),
            (float(np.ptp(point[inside, 0])) + self.pitch) * 1e3 if inside.any() else 0.0,
            float(np.mean(slip[flat])) if flat.any() else 0.0,
        ]

    def _penetration_and_slip(self, point: np.ndarray, v_point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Penetration (m) of the lug tips into the road and their slip speed along it (m/s)."""
        law = self.track_law
        if not law.profile:
            return law.surface_z_m + law.offset_m - point[:, 1], v_point[:, 0]
        h, _, nz, tx, tz = law.frame(point[:, 0], NUMPY_OPS)
        return (h - point[:, 1]) * nz, v_point[:, 0] * tx + v_point[:, 1] * tz

    def _front_force(self, q: np.ndarray, qt: np.ndarray) -> tuple[float, float]:
        """(x, z) road force on the front wheel from the state (the same law as its connector)."""
        i, radius = self._front, self.rig.front.radius_m
        x, z = self._front_ref[0] + q[i], self._front_ref[1] + q[i + 1]
        fx, fz = self.front_law.force(
            np.array([x]),
            np.array([z - radius]),
            np.array([qt[i] + qt[i + 2] * radius]),
            np.array([qt[i + 1]]),
            NUMPY_OPS,
        )
        return float(fx[0]), float(fz[0])


def _esym() -> Any:
    """The ``ops`` of the compiled law: Exudyn's symbolic functions (``where`` is its short-cut IfThenElse)."""
    from telasto.sim.engine import exu as exudyn

    esym: Any = exudyn.symbolic  # type: ignore[attr-defined]  # compiled module, not in the stubs
    return SimpleNamespace(
        min=esym.min, max=esym.max, abs=esym.abs, sign=esym.sign, sqrt=esym.sqrt, where=esym.IfThenElse
    )


def _segment_function(mbs: Any, law: RoadLaw) -> Any:
    """Compiled Cartesian spring force: displacement = the contact point's position (ground point at 0)."""
    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    esym = _esym()

    def force(
        mbs: Any, t: Any, itemNumber: Any, displacement: Any, velocity: Any, stiffness: Any, damping: Any, offset: Any
    ) -> list[Any]:
        fx, fz = law.force(displacement[0], displacement[1], velocity[0], velocity[1], esym)
        return [-fx, -fz, 0.0 * fx]  # the connector applies minus its force to the segment (marker 1)

    return CreateSymbolicUserFunction(
        mbs, force, "springForceUserFunction", itemTypeName="ObjectConnectorCartesianSpringDamper"
    )


def _wheel_function(mbs: Any, law: RoadLaw, rig: VehicleRig) -> Any:
    """Compiled rigid-body spring force/torque on the front wheel: its lowest point, its spin included."""
    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    esym, radius = _esym(), rig.front.radius_m

    def force_torque(
        mbs: Any,
        t: Any,
        itemNumber: Any,
        displacement: Any,
        rotation: Any,
        velocity: Any,
        angularVelocity: Any,
        stiffness: Any,
        damping: Any,
        rotJ0: Any,
        rotJ1: Any,
        offset: Any,
    ) -> list[Any]:
        # contact point (0, -R) from the centre: velocity v + omega x r = (v_x + omega R, v_z)
        slip_x = velocity[0] + angularVelocity[2] * radius
        fx, fz = law.force(displacement[0], displacement[1] - radius, slip_x, velocity[1], esym)
        zero = 0.0 * fx
        return [-fx, -fz, zero, zero, zero, -radius * fx]  # moment r x F = R F_x about the centre

    return CreateSymbolicUserFunction(
        mbs, force_torque, "springForceTorqueUserFunction", itemTypeName="ObjectConnectorRigidBodySpringDamper"
    )
