"""A full power balance of a type-1 run: mean motor power = power dissipated by every damper of the model.

The rig has frictionless, undamped contacts (elastic penalty springs dissipate nothing) and no bearing friction,
so the only losses are the viscous dampers the model builds: the joint dampers (along and across the belt), the
bending springs, the axle bearings and the tensioner. Their power is summed at every time step from the state
(not from the 200 Hz samples, which would alias the kHz joint vibrations) and compared with the motor power
T x omega summed at the same steps. Over a window in steady running the stored (kinetic, elastic, gravity)
energy returns to about the same value, so the two must agree.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest
from telasto.sim.engine import exu
from telasto.sim.model import BuiltModel, bearing_damping, build_model
from telasto.sim.recorder import Recorder
from telasto.sim.run import _solver_type, simulation_settings
from telasto.sim.wrapper import rail_direction
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings
from testkit.rigs import contact, thesis_like_rig

WINDOW_S = (1.6, 2.4)


def lossless_contacts(rig: Type1Rig) -> Type1Rig:
    """No friction, no contact damping, no bearing torque anywhere: contacts become elastic springs."""
    elastic = contact(damping=0.0, mu=0.0)
    return rig.model_copy(
        update={
            "wheels": tuple(w.model_copy(update={"contact": elastic, "bearing_torque_nm": 0.0}) for w in rig.wheels),
            "rail": rig.rail.model_copy(update={"contact": elastic}),
            "sprocket": rig.sprocket.model_copy(update={"contact": elastic}),
        }
    )


@dataclass
class Audit:
    """Per-step sums (J) of motor work and of the work each damper family takes out, inside the window."""

    built: BuiltModel
    motor_j: float = 0.0
    losses_j: dict[str, float] = field(default_factory=lambda: {"joints": 0.0, "bending": 0.0, "holders": 0.0})

    def __post_init__(self) -> None:
        b = self.built
        self.seg = [b.mbs.GetNodeODE2Index(n) for n in b.segment_nodes]
        self.holders = {name: b.mbs.GetNodeODE2Index(n) for name, n in b.holder_nodes.items()}
        self.half = 0.5 * b.rig.track.pitch_m
        self.next = np.roll(np.arange(len(self.seg)), -1)

    def step(self, mbs: Any, t: float, h: float, torque_nm: float) -> None:
        q = np.asarray(mbs.systemData.GetODE2Coordinates(copy=False))
        v = np.asarray(mbs.systemData.GetODE2Coordinates_t(copy=False))
        idx = np.array(self.seg)
        angle = self.built.segment_reference[:, 2] + q[idx + 2]
        omega = v[idx + 2]
        lever = self.half * np.stack((-np.sin(angle), np.cos(angle)), axis=1)  # d(joint)/d(angle) per unit
        vel = v[np.stack((idx, idx + 1), axis=1)]
        rear, front = vel + lever * omega[:, None], vel - lever * omega[:, None]
        dv = front[self.next] - rear
        self.losses_j["joints"] += h * self._joint_power(q, idx, angle, omega, dv)
        self.losses_j["bending"] += (
            h * self.built.law.bending_damping_nms_per_rad * float(np.sum((omega[self.next] - omega) ** 2))
        )
        self.losses_j["holders"] += h * self._holder_power(v)
        self.motor_j += h * torque_nm * float(v[self.holders["sprocket"] + 2])

    def _joint_power(
        self, q: np.ndarray, idx: np.ndarray, angle: np.ndarray, omega: np.ndarray, dv: np.ndarray
    ) -> float:
        """c_l du^2 + c_s dv^2 of the joint-frame dampers: stretch u and shear v in the bisector frame of the
        two segments, their rates taken in that turning frame (sim/chain_kernel.py)."""
        axis = np.stack((np.cos(angle), np.sin(angle)), axis=1)
        centre = self.built.segment_reference[:, :2] + q[np.stack((idx, idx + 1), axis=1)]
        d = (centre - self.half * axis)[self.next] - (centre + self.half * axis)
        mid = angle + 0.5 * np.array([math.remainder(x, 2 * math.pi) for x in angle[self.next] - angle])
        e, n = np.stack((np.cos(mid), np.sin(mid)), axis=1), np.stack((-np.sin(mid), np.cos(mid)), axis=1)
        turn = 0.5 * (omega + omega[self.next])
        du = np.sum(dv * e, axis=1) + turn * np.sum(d * n, axis=1)
        dshear = np.sum(dv * n, axis=1) - turn * np.sum(d * e, axis=1)
        law = self.built.law
        return float(law.longitudinal_damping_ns_per_m * np.sum(du**2) + law.shear_damping_ns_per_m * np.sum(dshear**2))

    def _holder_power(self, v: np.ndarray) -> float:
        rig, power = self.built.rig, 0.0
        masses = {"sprocket": rig.sprocket.mass_kg} | {w.name: w.mass_kg for w in rig.wheels}
        for name, i in self.holders.items():
            c = bearing_damping(masses[name])
            wheel = next((w for w in rig.wheels if w.name == name), None)
            if wheel is not None and wheel.on_tensioner:
                e = rail_direction(rig)
                along = float(v[i] * e[0] + v[i + 1] * e[1])
                across = float(-v[i] * e[1] + v[i + 1] * e[0])
                power += rig.tensioner.damping_ns_per_m * along**2 + c * across**2
            else:
                power += c * float(v[i] ** 2 + v[i + 1] ** 2)
        return power


def run_audited(rig: Type1Rig) -> tuple[Audit, Recorder]:
    settings = SimSettings(speed_kmh=10.0, end_time_s=WINDOW_S[1], window_s=WINDOW_S)
    built = build_model(rig, settings)
    recorder, audit = Recorder(built, None, time.perf_counter()), Audit(built)
    solver = simulation_settings(built)
    h = settings.end_time_s / solver.timeIntegration.numberOfSteps

    def pre_step(mbs: Any, t: float) -> bool:
        keep_going = recorder.pre_step(mbs, t)
        if WINDOW_S[0] <= t < WINDOW_S[1]:
            audit.step(mbs, t, h, recorder._torque)  # the torque that acts during this step
        return keep_going

    built.mbs.SetPreStepUserFunction(pre_step)
    exu.config.printToConsole = False
    try:
        exu.SolveDynamic(built.mbs, solver, solverType=_solver_type(settings.integrator))
    finally:
        exu.config.printToConsole = True
    return audit, recorder


def test_motor_power_equals_the_power_the_dampers_dissipate() -> None:
    audit, recorder = run_audited(lossless_contacts(thesis_like_rig()))
    assert recorder.cause is None, recorder.cause
    duration = WINDOW_S[1] - WINDOW_S[0]
    motor_w = audit.motor_j / duration
    losses_w = {k: j / duration for k, j in audit.losses_j.items()}
    assert motor_w > 5.0  # the dampers do take real power: the balance is not 0 = 0
    assert all(w > 0.01 * motor_w for w in losses_w.values()), losses_w  # every family takes a measurable share
    # measured: 151.7 W motor, 151.0 W dissipated (bending 138, holders 8, joints 5)
    assert sum(losses_w.values()) == pytest.approx(motor_w, rel=0.03), (motor_w, losses_w)


def test_kernel_loss_slots_match_the_independent_audit() -> None:
    """The loss budget's slots (summed in the compiled kernel, ``sim/losses.py``) against this file's numpy
    audit of the same dampers from the state: bending, joints and the holders' bearing dampers."""
    audit, recorder = run_audited(lossless_contacts(thesis_like_rig()))
    assert recorder.losses is not None
    budget = recorder.losses.budget()
    assert budget is not None
    duration = WINDOW_S[1] - WINDOW_S[0]
    slots = budget["mechanisms_w"]
    joints = slots["belt_longitudinal"] + slots["belt_shear"]
    holders = sum(w for n, w in slots.items() if n.endswith((":bearing", ":tensioner")))
    assert slots["belt_bending"] == pytest.approx(audit.losses_j["bending"] / duration, rel=0.02)
    assert joints == pytest.approx(audit.losses_j["joints"] / duration, rel=0.05)
    assert holders == pytest.approx(audit.losses_j["holders"] / duration, rel=0.05)
    assert budget["motor_w"] == pytest.approx(audit.motor_j / duration, rel=0.01)
