"""The compiled road contact and one-sided springs of the full vehicle (sim/vehicle/road.py, limits.py).

Each law is written once and evaluated two ways: compiled into Exudyn connectors (the time step) and with numpy
(the sampled outputs). These tests check that both agree, and the physics of small systems: a block sliding on
the road stops at the Coulomb deceleration mu_d g, a block resting on it carries its weight, a mass hanging on a
strap stretches it by m g / k, a stop engages only beyond its clearance.
"""

from __future__ import annotations

import builtins
import math
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from telasto.sim.engine import eii, exu
from telasto.sim.vehicle.limits import OneSidedSprings, one_sided_force_n
from telasto.sim.vehicle.profile import NUMPY_OPS, profile_height_m
from telasto.sim.vehicle.road import RoadLaw, _segment_function, _wheel_function
from telasto.sim_contract.rig import ContactParams

G = 9.81
ASPHALT = ContactParams(  # the seeded .spf road values (thesis figure 33)
    stiffness_n_per_m=2e5,
    exponent=1.0,
    max_damping_ns_per_m=2000.0,
    penetration_depth_m=1e-3,
    mu_static=0.9,
    mu_dynamic=0.7,
    stiction_velocity_m_s=0.1,
    friction_velocity_m_s=0.5,
)


def _system() -> tuple[Any, Any, Any]:
    system = exu.SystemContainer()
    mbs = system.AddSystem()
    ground = mbs.AddObject(eii.ObjectGround(referencePosition=[0, 0, 0]))
    origin = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
    return system, mbs, origin


def _block(mbs: Any, xy: tuple[float, float], v: tuple[float, float], mass: float) -> tuple[Any, Any]:
    node = mbs.AddNode(eii.NodePoint2D(referenceCoordinates=list(xy), initialVelocities=list(v)))
    body = mbs.AddObject(eii.ObjectMassPoint2D(nodeNumber=node, mass=mass))
    weight_marker = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=1))
    mbs.AddLoad(eii.LoadCoordinate(markerNumber=weight_marker, load=-mass * G))
    return node, mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))


def _solve(mbs: Any, end_s: float, step_s: float = 2e-5) -> None:
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ss.timeIntegration.endTime = end_s
    ss.timeIntegration.numberOfSteps = round(end_s / step_s)
    ss.timeIntegration.verboseMode = 0
    ss.solution.file.write = False
    exu.SolveDynamic(mbs, ss, solverType=exu.DynamicSolverType.VelocityVerlet)


@pytest.mark.parametrize("profile", [(), ((-1.0, 0.0), (0.0, 0.02), (0.5, 0.01), (2.0, 0.01))])
def test_the_compiled_road_law_equals_the_numpy_one(profile: tuple[tuple[float, float], ...]) -> None:
    """Connector force of the compiled law = RoadLaw with numpy, over sticking, sliding, lifting states."""
    law = RoadLaw(ASPHALT, 0.0, profile, offset_m=0.004)
    states = [  # (x, z, vx, vz): pressing slowly, sliding fast, sliding in the STEP zone, pulling off, off the road
        (-0.3, 0.0035, 0.05, -0.01),
        (0.1, 0.0, 3.0, 0.0),
        (0.25, 0.01, -0.3, 0.02),
        (0.4, 0.0139, 0.5, 0.5),
        (1.0, 0.05, 1.0, 0.0),
    ]
    for x, z, vx, vz in states:
        _, mbs, origin = _system()
        _, marker = _block(mbs, (x, z), (vx, vz), 1.0)
        function = _segment_function(mbs, law)
        connector = mbs.AddObject(
            eii.ObjectConnectorCartesianSpringDamper(markerNumbers=[origin, marker], springForceUserFunction=function)
        )
        mbs.Assemble()
        compiled = -np.asarray(mbs.GetObjectOutput(connector, exu.OutputVariableType.Force))[:2]
        fx, fz = law.force(np.array([x]), np.array([z]), np.array([vx]), np.array([vz]), NUMPY_OPS)
        assert compiled == pytest.approx([fx[0], fz[0]], rel=1e-9, abs=1e-9), (x, z, vx, vz)


def test_the_adams_friction_law_pieces() -> None:
    """mu_s v / v_s below the stiction velocity, mu_s at it, mu_d from the friction velocity on; opposing."""
    law = RoadLaw(ASPHALT, 0.0, ())
    slip = np.array([0.05, 0.1, 0.5, 2.0, -2.0])
    mu = -law.friction_n(slip, np.ones_like(slip), NUMPY_OPS)
    assert mu == pytest.approx([0.45, 0.9, 0.7, 0.7, -0.7])


def test_a_sliding_block_stops_at_the_coulomb_deceleration() -> None:
    """Limit case: a block sliding at 2 m/s on the flat road decelerates at mu_d g until it slows below v_f."""
    law = RoadLaw(ASPHALT, 0.0, ())
    mass, v0 = 5.0, 2.0
    z0 = -mass * G / ASPHALT.stiffness_n_per_m  # resting penetration: no vertical bounce
    _, mbs, origin = _system()
    node, marker = _block(mbs, (0.0, z0), (v0, 0.0), mass)
    function = _segment_function(mbs, law)
    mbs.AddObject(
        eii.ObjectConnectorCartesianSpringDamper(markerNumbers=[origin, marker], springForceUserFunction=function)
    )
    t_end = 0.15
    _solve(mbs, t_end)
    v = mbs.GetNodeOutput(node, exu.OutputVariableType.Velocity)[0]
    assert v == pytest.approx(v0 - ASPHALT.mu_dynamic * G * t_end, rel=0.01)
    assert mbs.GetNodeOutput(node, exu.OutputVariableType.Position)[1] == pytest.approx(z0, abs=2e-5)


def test_profile_height_is_numpy_interp_held_at_the_ends() -> None:
    profile = ((0.5, 0.01), (-1.0, 0.0), (0.0, 0.02), (2.0, 0.01))
    x = np.linspace(-3.0, 4.0, 57)
    px, pz = np.array(sorted(profile)).T
    assert profile_height_m(profile, x, NUMPY_OPS) == pytest.approx(np.interp(x, px, pz), abs=1e-12)


FLOATS = SimpleNamespace(min=builtins.min, max=builtins.max)


def test_one_sided_law_acts_only_in_its_sense_and_damping_never_reverses_it() -> None:
    assert one_sided_force_n("tension", 1000.0, 10.0, 0.01, 0.0, FLOATS) == pytest.approx(10.0)
    assert one_sided_force_n("tension", 1000.0, 10.0, -0.01, 0.0, FLOATS) == 0.0
    assert one_sided_force_n("tension", 1000.0, 10.0, 0.001, -10.0, FLOATS) == 0.0  # would push: clipped
    assert one_sided_force_n("compression", 1000.0, 10.0, -0.01, 0.0, FLOATS) == pytest.approx(-10.0)
    assert one_sided_force_n("compression", 1000.0, 10.0, 0.01, 0.0, FLOATS) == 0.0
    assert one_sided_force_n("compression", 1000.0, 10.0, -0.001, 10.0, FLOATS) == 0.0  # would pull: clipped


def _hang(sense: str, start_z: float, free_length: float) -> tuple[float, float]:
    """A 2 kg mass under a ground point (z = 0) on a one-sided spring; returns (final z, final vz)."""
    _, mbs, origin = _system()
    node, marker = _block(mbs, (0.0, start_z), (0.0, 0.0), 2.0)
    springs = OneSidedSprings(mbs)
    springs.add(origin, marker, 4000.0, 2.0 * math.sqrt(4000.0 * 2.0), free_length, sense)  # type: ignore[arg-type]
    _solve(mbs, 0.5, 1e-4)
    return (
        float(mbs.GetNodeOutput(node, exu.OutputVariableType.Position)[1]),
        float(mbs.GetNodeOutput(node, exu.OutputVariableType.Velocity)[1]),
    )


def test_a_strap_carries_a_hanging_mass_at_m_g_over_k() -> None:
    z, vz = _hang("tension", -0.3, 0.3)
    assert -z - 0.3 == pytest.approx(2.0 * G / 4000.0, rel=1e-3)
    assert abs(vz) < 1e-3


def test_a_slack_strap_and_a_stop_beyond_its_clearance_leave_free_fall() -> None:
    """Not engaged: the mass falls freely (z = z0 - g t^2 / 2), whichever sense the element has."""
    z, _ = _hang("tension", -0.1, 5.0)  # strap longer than the fall
    assert z == pytest.approx(-0.1 - 0.5 * G * 0.25, rel=1e-3)
    z, _ = _hang("compression", -0.1, 0.05)  # stop with 50 mm free length: the mass starts 100 mm away
    assert z == pytest.approx(-0.1 - 0.5 * G * 0.25, rel=1e-3)


def test_a_compression_stop_holds_a_mass_above_it() -> None:
    """The mass resting on a stop (ground point below it): compression m g / k at rest."""
    _, mbs, origin = _system()
    node, marker = _block(mbs, (0.0, 0.1), (0.0, 0.0), 2.0)
    OneSidedSprings(mbs).add(origin, marker, 4000.0, 2.0 * math.sqrt(8000.0), 0.1, "compression")
    _solve(mbs, 0.5, 1e-4)
    z = float(mbs.GetNodeOutput(node, exu.OutputVariableType.Position)[1])
    assert 0.1 - z == pytest.approx(2.0 * G / 4000.0, rel=1e-3)


def test_the_compiled_front_wheel_sees_its_spin_and_gets_the_friction_moment() -> None:
    """Rigid-body connector to a wheel of radius R: the law at the lowest point with its velocity v + omega x r
    = (v_x + omega R, v_z), the force at the centre and the moment R F_x about it."""
    radius = 0.15
    law = RoadLaw(ASPHALT, 0.0, ())
    rig = SimpleNamespace(front=SimpleNamespace(radius_m=radius))
    for vx, omega in ((2.0, -13.0), (2.0, -13.4), (0.0, 0.5), (-1.0, 3.0)):  # rolling, near it, spinning
        _, mbs, _ = _system()
        ground_frame = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=0, localPosition=[0.0, 0.0, 0.0]))
        node = mbs.AddNode(
            eii.NodeRigidBody2D(referenceCoordinates=[0.0, radius - 0.002, 0.0], initialVelocities=[vx, 0.0, omega])
        )
        body = mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=node, mass=10.0, inertia=0.1))
        wheel = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
        function = _wheel_function(mbs, law, rig)  # type: ignore[arg-type]
        connector = mbs.AddObject(
            eii.ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[ground_frame, wheel], springForceTorqueUserFunction=function
            )
        )
        mbs.Assemble()
        force = -np.asarray(mbs.GetObjectOutput(connector, exu.OutputVariableType.ForceLocal))[:2]
        torque = -float(mbs.GetObjectOutput(connector, exu.OutputVariableType.TorqueLocal)[2])
        fx, fz = law.force(np.array([0.0]), np.array([-0.002]), np.array([vx + omega * radius]), np.zeros(1), NUMPY_OPS)
        assert force == pytest.approx([fx[0], fz[0]], rel=1e-9, abs=1e-9)
        assert fz[0] == pytest.approx(ASPHALT.stiffness_n_per_m * 0.002)
        assert torque == pytest.approx(radius * fx[0], rel=1e-9, abs=1e-9)


def test_a_sliding_front_wheel_spins_up_until_it_rolls() -> None:
    """Dynamics (the connector's sign conventions): a wheel set down sliding at 2 m/s without spin is braked by
    friction and spun up clockwise until v_x + omega R ~ 0 (rolling), resting at pen = m g / k."""
    radius, mass = 0.15, 10.0
    law = RoadLaw(ASPHALT, 0.0, ())
    _, mbs, _ = _system()
    ground_frame = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=0, localPosition=[0.0, 0.0, 0.0]))
    z0 = radius - mass * G / ASPHALT.stiffness_n_per_m
    node = mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[0.0, z0, 0.0], initialVelocities=[2.0, 0.0, 0.0]))
    body = mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=node, mass=mass, inertia=0.1))
    weight = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=1))
    mbs.AddLoad(eii.LoadCoordinate(markerNumber=weight, load=-mass * G))
    wheel = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
    function = _wheel_function(mbs, law, SimpleNamespace(front=SimpleNamespace(radius_m=radius)))  # type: ignore[arg-type]
    mbs.AddObject(
        eii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[ground_frame, wheel], springForceTorqueUserFunction=function
        )
    )
    _solve(mbs, 0.3)
    vx = float(mbs.GetNodeOutput(node, exu.OutputVariableType.Velocity)[0])
    omega = float(mbs.GetNodeOutput(node, exu.OutputVariableType.AngularVelocity)[2])
    assert 0.5 < vx < 2.0 - 0.01  # braked
    assert omega < 0.0 and abs(vx + omega * radius) < ASPHALT.stiction_velocity_m_s  # rolling forward (+x)
    assert mbs.GetNodeOutput(node, exu.OutputVariableType.Position)[1] == pytest.approx(z0, abs=2e-5)
