"""The segment connections of the track chain in Exudyn (thesis 4.1, Table 1): three formulations.

Each connection joins the rear joint of one segment to the front joint of the next (closed loop). Exudyn plane:
telasto (x, z) -> Exudyn (X, Y); angles about +Z.

- ``isotropic`` (default, fastest): the longitudinal law linearised at the secant of the polynomial at the
  operating tension (static target plus the centrifugal tension m' v^2 of the fastest target speed), which
  reproduces the belt's mean stretch at speed, plus a bending spring. In the compiled track element (the
  default) the joint acts in the joint frame (the bisector of the two segments): that secant along the belt,
  the rig's shear stiffness across it, viscous or hysteretic (``rubber.py``) loss (``CompiledChain``). As
  Exudyn items it is a zero-length Cartesian spring-damper with the one secant stiffness in every in-plane
  direction and viscous damping (the rig's shear stiffness and loss model are not represented). (Updating each joint's
  secant from its own stretch during the run was tried: the switching pumps energy into the chain at the
  tooth-mesh frequency, +66 % torque at 80 km/h; docs/physics.md.)
- ``linear``: Exudyn's RigidBodySpringDamper in the joint frame with separate longitudinal (tangent slope at the
  target tension), shear and bending stiffness.
- ``polynomial``: the same connector with the compiled Table 1 polynomial (``connection.py``); the reference,
  about 1.4x the cost of ``isotropic`` (docs/validation.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from telasto.sim.connection import ConnectionLaw, make_symbolic_force_law
from telasto.sim.engine import eii
from telasto.sim.wrapper import static_stretch_m
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings


def linear_matrices(law: ConnectionLaw, tension_n: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and damping (6x6, joint frame) of the linearised connection: slopes at the tension."""
    stretch = static_stretch_m(law.longitudinal_poly_n, tension_n)
    k_long = sum((i + 1) * c * stretch**i for i, c in enumerate(law.longitudinal_poly_n))
    stiffness = np.diag([k_long, law.shear_stiffness_n_per_m, 0.0, 0.0, 0.0, law.bending_poly_nm[0]])
    damping = np.diag(
        [
            law.longitudinal_damping_ns_per_m,
            law.shear_damping_ns_per_m,
            0.0,
            0.0,
            0.0,
            law.bending_damping_nms_per_rad,
        ]
    )
    return stiffness, damping


def operating_tension_n(rig: Type1Rig, settings: SimSettings) -> float:
    """Static target tension plus the centrifugal tension m' v^2 at the fastest target speed (N)."""
    mass_per_m = rig.track.segment_mass_kg / rig.track.pitch_m
    speed = settings.max_speed_kmh() / 3.6
    return rig.tensioner.target_tension_n + mass_per_m * speed**2


def isotropic_stiffness_n_per_m(law: ConnectionLaw, tension_n: float) -> float:
    """Secant F(u)/u of the longitudinal polynomial at the stretch carrying ``tension_n``; k1 at zero tension."""
    stretch = static_stretch_m(law.longitudinal_poly_n, tension_n)
    if stretch <= 0.0:
        return max(law.longitudinal_poly_n[0], law.shear_stiffness_n_per_m)
    return tension_n / stretch


def isotropic_joint_stiffness_n_per_m(rig: Type1Rig, settings: SimSettings, law: ConnectionLaw) -> float:
    """The ``isotropic`` joint's one stiffness (N/m): the secant at the run's operating tension."""
    return isotropic_stiffness_n_per_m(law, operating_tension_n(rig, settings))


def longitudinal_stiffness_n_per_m(rig: Type1Rig, settings: SimSettings, law: ConnectionLaw) -> float | None:
    """The joint's constant longitudinal stiffness of the linear formulations (N/m); None for the polynomial."""
    if settings.connection_law == "isotropic":
        return isotropic_joint_stiffness_n_per_m(rig, settings, law)
    if settings.connection_law == "linear":
        return float(linear_matrices(law, rig.tensioner.target_tension_n)[0][0, 0])
    return None


def add_connections(
    mbs: Any, rig: Type1Rig, settings: SimSettings, law: ConnectionLaw, markers: list[tuple[Any, Any]]
) -> Any:
    """Add the closed loop of connections in the formulation ``settings.connection_law``.

    ``markers`` are (front, rear) rigid-body markers of the segments in loop order. Returns what must stay alive
    while the system runs (the compiled force law of ``polynomial``), else None.
    """
    if settings.connection_law == "isotropic":
        _add_isotropic(mbs, law, isotropic_joint_stiffness_n_per_m(rig, settings, law), markers)
        return None
    if settings.connection_law == "linear":
        stiffness, damping = linear_matrices(law, rig.tensioner.target_tension_n)
        force_law: Any = 0
    else:
        stiffness, damping = np.zeros((6, 6)), np.zeros((6, 6))
        force_law = make_symbolic_force_law(mbs, law)
    n = len(markers)
    for k in range(n):
        mbs.AddObject(
            eii.ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[markers[k][1], markers[(k + 1) % n][0]],
                stiffness=stiffness,
                damping=damping,
                springForceTorqueUserFunction=force_law,
            )
        )
    return force_law if settings.connection_law == "polynomial" else None


def isotropic_params(law: ConnectionLaw, stiffness_n_per_m: float) -> np.ndarray:
    """[joint stiffness N/m, joint damping Ns/m, bending stiffness Nm/rad, bending damping Nms/rad] of the
    ``isotropic`` connection: one damping in every in-plane direction, the smaller of Table 1's two."""
    damping = min(law.longitudinal_damping_ns_per_m, law.shear_damping_ns_per_m)
    return np.array([stiffness_n_per_m, damping, law.bending_poly_nm[0], law.bending_damping_nms_per_rad])


@dataclass(frozen=True)
class CompiledChain:
    """The joint laws the compiled track element carries, in the joint frame (SI, one full connection).

    ``params`` = [k_long, c_long, k_shear, c_shear, k_bend, c_bend]: the equilibrium stiffnesses (N/m, N/m,
    Nm/rad) and viscous dampings (zero for the hysteretic law); ``branches`` (10, n): relaxation times (s), the
    Maxwell branch stiffnesses longitudinal, shear (N/m) and bending (Nm/rad), their dashpots k tau and the
    dashpots' inverses (0 for none); n = 0 for the viscous law."""

    params: np.ndarray
    branches: np.ndarray


def joint_frame_chain(law: ConnectionLaw, k_long: float) -> CompiledChain:
    """The compiled joint laws with the longitudinal stiffness ``k_long`` (the secant), the law's shear and
    linear bending stiffness: viscous dampers, or the hysteretic law's Maxwell branches (``rubber.py``) whose
    storage stiffness at the measurement's frequency is those stiffnesses."""
    stiffness = np.array([k_long, law.shear_stiffness_n_per_m, law.bending_poly_nm[0]])
    branches = law.branches()
    if branches is None:
        damping = [law.longitudinal_damping_ns_per_m, law.shear_damping_ns_per_m, law.bending_damping_nms_per_rad]
        return CompiledChain(np.column_stack([stiffness, damping]).ravel(), np.zeros((10, 0)))
    params = np.column_stack([stiffness * branches.equilibrium, np.zeros(3)]).ravel()
    tau = np.asarray(branches.relaxation_s)
    k = np.array([s * np.asarray(branches.stiffness) for s in stiffness]).reshape(3, -1)
    dashpots = k * tau
    inverse = np.divide(1.0, dashpots, out=np.zeros_like(dashpots), where=dashpots > 0.0)
    return CompiledChain(params, np.vstack([tau.reshape(1, -1), k, dashpots, inverse]))


def compiled_chain_params(rig: Type1Rig, settings: SimSettings, law: ConnectionLaw) -> CompiledChain | None:
    """The joints' laws when the compiled track element carries them (``isotropic`` only), else None: then the
    connectors of ``add_connections`` join the segments."""
    if settings.track_element != "compiled" or settings.connection_law != "isotropic":
        return None
    return joint_frame_chain(law, isotropic_joint_stiffness_n_per_m(rig, settings, law))


def step_stiffnesses(rig: Type1Rig, settings: SimSettings, law: ConnectionLaw) -> tuple[float, float, float]:
    """(longitudinal N/m, shear N/m, bending Nm/rad) joint stiffness of the ``isotropic`` formulation that an
    explicit step sees: the hysteretic law's instantaneous stiffness (dashpots locked), else the springs. The
    Exudyn-item joints have one stiffness in every direction."""
    k = isotropic_joint_stiffness_n_per_m(rig, settings, law)
    if settings.track_element != "compiled":
        return k, k, law.bending_poly_nm[0]
    branches = law.branches()
    factor = 1.0 if branches is None else branches.instantaneous()
    return k * factor, law.shear_stiffness_n_per_m * factor, law.bending_poly_nm[0] * factor


def _add_isotropic(mbs: Any, law: ConnectionLaw, stiffness: float, markers: list[tuple[Any, Any]]) -> None:
    """Joint springs on position markers plus bending springs on the angle coordinates (zero when straight).

    The angle coordinate of a 2D rigid node is its rotation from the reference pose, so the bending spring's
    offset removes the reference kink between neighbours (taken in (-pi, pi]: the loop's 2 pi is not a kink).
    """
    _, damping, k_bend, d_bend = isotropic_params(law, stiffness)
    n = len(markers)
    for k in range(n):
        rear, front = mbs.GetMarker(markers[k][1]), mbs.GetMarker(markers[(k + 1) % n][0])
        ends = [
            mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=m["bodyNumber"], localPosition=list(m["localPosition"])))
            for m in (rear, front)
        ]
        mbs.AddObject(
            eii.ObjectConnectorCartesianSpringDamper(
                markerNumbers=ends, stiffness=[stiffness, stiffness, 0.0], damping=[float(damping), float(damping), 0.0]
            )
        )
        nodes = [mbs.GetObject(m["bodyNumber"])["nodeNumber"] for m in (rear, front)]
        angles = [float(mbs.GetNode(node)["referenceCoordinates"][2]) for node in nodes]
        kink = math.remainder(angles[1] - angles[0], 2.0 * math.pi)
        mbs.AddObject(
            eii.ObjectConnectorCoordinateSpringDamper(
                markerNumbers=[mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=nd, coordinate=2)) for nd in nodes],
                stiffness=float(k_bend),
                damping=float(d_bend),
                offset=-kink,
            )
        )
