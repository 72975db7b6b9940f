"""The loss budget's end-of-step accounting (``sim/audit_kernel.py``) checked on a one-mass oscillator.

Exudyn's explicit Velocity Verlet, as the runs set it up (``run.simulation_settings``: no end-of-step
accelerations, a massless ``ObjectGenericODE2`` force user function reading the system's stage state):
- the pre-step before call j sees the end-of-step state j, and call j's force acts at that position with the
  half-step velocity; the velocity update is v(j+1) - v(j) = h (F(j) + F(j+1)) / (2 m), to round-off;
- so the kinetic energy changes by exactly h/4 (F(j) + F(j+1)) (v(j) + v(j+1)) summed over the forces, which
  ``settle_step`` computes from logged forces: the damper's logged work and the spring's close the kinetic
  energy's change to round-off, and the damper's work agrees with the mechanical energy lost to O(h^2).
"""

from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as eii  # noqa: N813 (the name Exudyn's examples use)
import numpy as np
import pytest
from telasto.sim.audit_kernel import settle_step
from telasto.sim.kernel_base import S_COUNT0, new_log

MASS_KG, K_N_PER_M, C_NS_PER_M, X0_M = 1.0, 1.0e4, 20.0, 0.01  # omega 100 rad/s, damping ratio 0.1


def _oscillator(step_s: float, end_s: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    """Calls (spring force, damper force, stage velocity) and pre-steps (x, v) of a damped mass on X."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node = mbs.AddNode(eii.NodePoint2D(referenceCoordinates=[0, 0], initialCoordinates=[X0_M, 0]))
    mbs.AddObject(eii.MassPoint2D(nodeNumber=node, mass=MASS_KG))
    sd = mbs.systemData
    calls: list[tuple[float, float, float]] = []
    pre: list[tuple[float, float]] = []

    def force(mbs_: object, t: float, item: int, q: object, q_t: object) -> list[float]:
        x, v = sd.GetODE2Coordinates(copy=False)[0], sd.GetODE2Coordinates_t(copy=False)[0]
        calls.append((-K_N_PER_M * x, -C_NS_PER_M * v, v))
        return [-K_N_PER_M * x - C_NS_PER_M * v, 0.0]

    def pre_step(mbs_: object, t: float) -> bool:
        pre.append((sd.GetODE2Coordinates(copy=False)[0], sd.GetODE2Coordinates_t(copy=False)[0]))
        return True

    mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=[node], forceUserFunction=force))
    mbs.Assemble()
    mbs.SetPreStepUserFunction(pre_step)
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime, ti.numberOfSteps, ti.verboseMode = end_s, round(end_s / step_s), 0
    ti.explicit.computeEndOfStepAccelerations = False
    ti.explicit.computeMassMatrixInversePerBody = False
    ss.solution.file.write = False
    exu.config.printToConsole = False
    try:
        exu.SolveDynamic(mbs, ss, solverType=exu.DynamicSolverType.VelocityVerlet)
    finally:
        exu.config.printToConsole = True
    n = len(pre)
    return np.array(calls)[:n], np.array(pre)


def _logged_work_j(forces: np.ndarray, v: np.ndarray, step_s: float) -> float:
    """The energy (J) ``settle_step`` takes for the force ``forces[j]`` (X) logged at call j (at state j), with
    the end-of-step velocities v[j]: over the steps 0 -> len(v) - 1."""
    rec_i, rec_f, rs = new_log(1)
    energy, v_prev = np.zeros(1), np.array([v[0], 0.0, 0.0])
    idx = np.array([0], dtype=np.int64)
    for j in range(len(v)):  # call j, then the pre-step that sees state j closes the step (j - 1 -> j)
        b = rs[0]
        rec_f[b, 0] = (forces[j], 0.0, 0.0)
        rs[S_COUNT0 + b] = 1
        v_j = np.array([v[j], 0.0, 0.0])
        settle_step(rec_i, rec_f, rs, idx, v_prev, v_j, 0.25 * step_s if j > 0 else 0.0, energy)
        v_prev[:] = v_j  # the caller's part, after all its logs (settle_step's contract)
    return float(energy[0])


def test_velocity_verlet_updates_the_velocity_with_the_mean_of_two_calls() -> None:
    h = 1e-3
    calls, pre = _oscillator(h)
    force = calls[:, 0] + calls[:, 1]
    v = pre[:, 1]
    assert np.diff(v) == pytest.approx(0.5 * h * (force[:-1] + force[1:]) / MASS_KG, abs=1e-15)
    assert calls[1:, 2] == pytest.approx(v[:-1] + 0.5 * h * force[:-1] / MASS_KG, abs=1e-15)  # the half step


@pytest.mark.parametrize("step_s", [1e-3, 5e-4])
def test_the_logged_work_closes_the_kinetic_energy_and_converges_in_the_square_of_the_step(step_s: float) -> None:
    calls, pre = _oscillator(step_s)
    x, v = pre[:, 0], pre[:, 1]
    lost_j = _logged_work_j(calls[:, 1], v, step_s)  # the damper's
    spring_j = _logged_work_j(calls[:, 0], v, step_s)
    kinetic_change_j = 0.5 * MASS_KG * (v[-1] ** 2 - v[0] ** 2)
    assert -lost_j - spring_j == pytest.approx(kinetic_change_j, abs=1e-14)  # the scheme's own balance
    mechanical = 0.5 * MASS_KG * v**2 + 0.5 * K_N_PER_M * x**2
    drop_j = mechanical[0] - mechanical[-1]
    # the spring's trapezoid error, ~ (omega h)^2 / 2 of the energy that went through it: 5e-3 at omega h = 0.1
    assert lost_j == pytest.approx(drop_j, rel=0.6 * (100.0 * step_s) ** 2)
