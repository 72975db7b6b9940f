"""The compiled joints (sim/chain_kernel.py): joint-frame springs, hysteretic memory and the power they report."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.sim import chain_kernel as ck
from telasto.sim.chain import joint_frame_chain
from telasto.sim.connection import ConnectionLaw
from telasto.sim.kernel_base import new_log
from telasto.sim.rubber import BranchState, constant_loss_branches, loss_per_cycle_j
from telasto.sim.track_kernel import node_states

HALF = 0.036
LOOP = np.array([[0.0, 0.0, 0.0], [2 * HALF, 0.0, 0.0], [HALF, 1.7 * HALF, 2.1]])  # a loop of three segments


class Chain:
    """A loop of segments at ``reference`` with its joint laws and their memory."""

    def __init__(self, reference: np.ndarray, params: np.ndarray, branches: np.ndarray) -> None:
        self.ref, self.params, self.branches = reference, params, branches
        rel = np.roll(reference[:, 2], -1) - reference[:, 2]
        self.offsets = np.array([math.remainder(d, 2 * math.pi) for d in rel]) - rel
        self.memory, self.clock = ck.new_memory(len(reference), branches.shape[1])
        self.power = np.zeros(3)

    def forces(self, poses: np.ndarray, t: float = 0.0, velocities: np.ndarray | None = None) -> np.ndarray:
        n = len(poses)
        qt = np.zeros(3 * n) if velocities is None else velocities.ravel()
        s = node_states((poses - self.ref).ravel(), qt, self.ref, np.arange(0, 3 * n, 3, dtype=np.int64))
        out = np.zeros(3 * n)
        ck.chain_forces(
            s,
            out,
            np.arange(n, dtype=np.int64),
            self.offsets,
            HALF,
            self.params,
            self.branches,
            self.memory,
            self.clock,
            t,
            self.power,
            new_log(0),
        )
        return out.reshape(n, 3)


def _energy(poses: np.ndarray, chain: Chain, k: tuple[float, float, float]) -> float:
    """(k_l u^2 + k_s v^2 + k_b phi^2) / 2 over the joints, u, v in the bisector frame."""
    total = 0.0
    for a in range(len(poses)):
        b = (a + 1) % len(poses)
        rear = poses[a, :2] + HALF * np.array([math.cos(poses[a, 2]), math.sin(poses[a, 2])])
        front = poses[b, :2] - HALF * np.array([math.cos(poses[b, 2]), math.sin(poses[b, 2])])
        mid = 0.5 * (poses[a, 2] + poses[b, 2])
        d = front - rear
        u, v = d @ [math.cos(mid), math.sin(mid)], d @ [-math.sin(mid), math.cos(mid)]
        phi = poses[b, 2] - poses[a, 2] + chain.offsets[a]
        total += 0.5 * (k[0] * u * u + k[1] * v * v + k[2] * phi * phi)
    return total


def test_joint_frame_springs_are_the_gradient_of_their_energy() -> None:
    """Shear 20x softer than the stretch: still conservative (the turning frame's moment included)."""
    k = (3.0e6, 1.5e5, 5.0)
    chain = Chain(LOOP, np.array([k[0], 0.0, k[1], 0.0, k[2], 0.0]), np.zeros((10, 0)))
    poses = LOOP + np.random.default_rng(1).normal(scale=[2e-4, 2e-4, 0.02], size=(3, 3))
    f = chain.forces(poses)
    grad = np.zeros_like(poses)
    for i in range(3):
        for c in range(3):
            e = np.zeros_like(poses)
            e[i, c] = 1e-7
            grad[i, c] = (_energy(poses + e, chain, k) - _energy(poses - e, chain, k)) / 2e-7
    np.testing.assert_allclose(f, -grad, rtol=1e-5, atol=1e-6 * np.abs(f).max())
    assert np.abs(f[:, :2].sum(axis=0)).max() < 1e-9 * np.abs(f).max()  # internal forces: no net force


@pytest.mark.parametrize("frequency_hz", [5.0, 100.0])
def test_hysteretic_joint_takes_what_the_law_loses_and_reports_it(frequency_hz: float) -> None:
    """Segment 1 of two in-line segments is pulled harmonically along the belt: the work done on the chain
    over a cycle equals the loss the reference law (rubber.BranchState) computes for the two joints' stretch,
    and the power the kernel reports integrates to the same energy (the loss budget closes)."""
    law = ConnectionLaw(
        (3.0e6,),
        0.0,
        1.5e5,
        0.0,
        (5.0,),
        0.0,
        loss_model="hysteretic",
        loss_factor=0.25,
        loss_band_hz=(0.5, 2000.0),
        reference_frequency_hz=5.0,
    )
    compiled = joint_frame_chain(law, 3.0e6)
    reference = np.array([[0.0, 0.0, 0.0], [2 * HALF, 0.0, 0.0]])
    chain = Chain(reference, compiled.params, compiled.branches)
    amplitude, steps, cycles = 1.0e-4, 400, 12
    h = 1.0 / (frequency_hz * steps)
    work, energy, x_old, f_old, p_old = 0.0, 0.0, 0.0, 0.0, 0.0
    for i in range(cycles * steps + 1):
        x = amplitude * math.sin(2 * math.pi * frequency_hz * i * h)
        chain.power[:] = 0.0
        f = chain.forces(reference + [[0.0, 0.0, 0.0], [x, 0.0, 0.0]], t=i * h)[1, 0]
        p = float(chain.power.sum())
        if i > (cycles - 1) * steps:
            work -= 0.5 * (f + f_old) * (x - x_old)  # work the driver does against the chain's force
            energy += 0.5 * (p + p_old) * h
        x_old, f_old, p_old = x, f, p
    branches = constant_loss_branches(0.25, (0.5, 2000.0), 5.0)
    one_joint = loss_per_cycle_j(BranchState(branches, 3.0e6), amplitude, frequency_hz, cycles)
    assert work == pytest.approx(2 * one_joint, rel=0.02)  # both joints of the loop of two stretch by x
    assert energy == pytest.approx(work, rel=0.03)
    assert chain.power[ck.P_JOINT_ACROSS] == 0.0 and chain.power[ck.P_BENDING] == 0.0


def test_a_repeated_call_at_the_same_time_does_not_advance_the_memory() -> None:
    """Integrator stages or sensors may call twice at one time: the second call gives the same force."""
    law = ConnectionLaw(
        (3.0e6,),
        0.0,
        1.5e5,
        0.0,
        (5.0,),
        0.0,
        loss_model="hysteretic",
        loss_factor=0.25,
        loss_band_hz=(0.5, 2000.0),
        reference_frequency_hz=5.0,
    )
    compiled = joint_frame_chain(law, 3.0e6)
    chain = Chain(LOOP, compiled.params, compiled.branches)
    chain.forces(LOOP, t=0.0)
    moved = LOOP + [[0.0, 0.0, 0.0], [1e-4, 0.0, 0.0], [0.0, 0.0, 0.0]]
    first = chain.forces(moved, t=1e-4)
    again = chain.forces(moved, t=1e-4)
    np.testing.assert_array_equal(first, again)
    later = chain.forces(moved, t=2e-4)  # held: the branches relax, the force falls
    assert abs(later[1, 0]) < abs(first[1, 0])
