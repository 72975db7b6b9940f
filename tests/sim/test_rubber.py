"""The belt's rubber law (sim/rubber.py): a causal generalized Maxwell model with a loss factor."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.sim.rubber import BranchState, constant_loss_branches, loss_per_cycle_j

ETA, BAND, REFERENCE = 0.25, (0.5, 2000.0), 5.0
K_REF, AMPLITUDE = 3.35e6, 1.0e-4  # N/m (Table 1, 5 Hz, one connection) and m


def test_the_fit_holds_the_loss_factor_over_the_band_and_the_measured_storage() -> None:
    branches = constant_loss_branches(ETA, BAND, REFERENCE)
    band = np.logspace(math.log10(2 * BAND[0]), math.log10(BAND[1] / 2), 40)
    assert branches.loss_factor(band) == pytest.approx(ETA, rel=0.05)
    assert float(branches.storage(REFERENCE)) == pytest.approx(1.0, rel=1e-12)
    assert min(branches.stiffness) >= 0.0 and branches.equilibrium > 0.0  # passive: no negative spring


@pytest.mark.parametrize("frequency_hz", [5.0, 50.0, 500.0])
def test_loss_per_cycle_is_pi_eta_k_x0_squared_at_every_rate(frequency_hz: float) -> None:
    """The definition of the loss factor, W = pi eta k' x0^2, with k' the storage stiffness at that rate, by
    time-stepping the law through harmonic cycles (not from the fitted formulas)."""
    branches = constant_loss_branches(ETA, BAND, REFERENCE)
    loss = loss_per_cycle_j(BranchState(branches, K_REF), AMPLITUDE, frequency_hz)
    storage = K_REF * float(branches.storage(frequency_hz))
    assert loss == pytest.approx(math.pi * ETA * storage * AMPLITUDE**2, rel=0.10)


def test_hysteretic_loss_hardly_grows_with_the_rate_while_a_viscous_one_grows_with_it() -> None:
    """From 5 to 500 Hz a viscous damper (the Table 1 c1 at 5 Hz: the same loss there) loses 100x more per
    cycle; rubber only by the rise of its storage stiffness, which Kramers-Kronig ties to the loss factor:
    (f2 / f1)^(2 arctan(eta) / pi) = 2.05 for eta = 0.25 (a causal law cannot do less)."""
    branches = constant_loss_branches(ETA, BAND, REFERENCE)
    hysteretic = [loss_per_cycle_j(BranchState(branches, K_REF), AMPLITUDE, f) for f in (5.0, 50.0, 500.0)]
    damping = ETA * K_REF / (2 * math.pi * REFERENCE)  # the viscous equivalent at 5 Hz
    viscous = [_viscous_loss_per_cycle_j(damping, AMPLITUDE, f) for f in (5.0, 50.0, 500.0)]
    assert viscous[2] / viscous[0] == pytest.approx(100.0, rel=0.02)
    assert viscous[0] == pytest.approx(hysteretic[0], rel=0.05)  # the same loss at the measurement's rate
    kramers_kronig = 100.0 ** (2 * math.atan(ETA) / math.pi)
    assert hysteretic[2] / hysteretic[0] == pytest.approx(kramers_kronig, rel=0.10)
    assert hysteretic[1] / hysteretic[0] < 1.6


def test_without_a_loss_factor_the_law_is_an_elastic_spring() -> None:
    branches = constant_loss_branches(0.0, BAND, REFERENCE)
    for frequency_hz in (5.0, 500.0):
        state = BranchState(branches, K_REF)
        assert abs(loss_per_cycle_j(state, AMPLITUDE, frequency_hz)) < 1e-9 * K_REF * AMPLITUDE**2
        assert state.force() == pytest.approx(K_REF * state.x)


def test_the_branch_update_is_stable_for_any_step() -> None:
    """Exponential integration: a step 100x the shortest relaxation time neither blows up nor loses the
    equilibrium spring (a held deformation relaxes to k_inf x)."""
    branches = constant_loss_branches(ETA, BAND, REFERENCE)
    state = BranchState(branches, K_REF)
    h = 100 * min(branches.relaxation_s)
    state.step(AMPLITUDE, h)
    for _ in range(20000):
        state.step(AMPLITUDE, h)
    assert state.force() == pytest.approx(K_REF * branches.equilibrium * AMPLITUDE, rel=1e-6)


def _viscous_loss_per_cycle_j(damping_ns_per_m: float, amplitude: float, frequency_hz: float) -> float:
    """Closed work integral of F = c dx/dt over one harmonic cycle, stepped like ``loss_per_cycle_j``."""
    steps, w = 400, 2 * math.pi * frequency_hz
    h = 1.0 / (frequency_hz * steps)
    xs = amplitude * np.sin(w * h * np.arange(steps + 1))
    velocities = amplitude * w * np.cos(w * h * np.arange(steps + 1))
    forces = damping_ns_per_m * velocities
    return float(np.sum(0.5 * (forces[1:] + forces[:-1]) * np.diff(xs)))


def test_the_own_nnls_solves_the_kkt_conditions_as_scipy_does() -> None:
    """``rubber.nnls`` (the fit's solver, not scipy's: its import costs every run ~0.5 s) on random problems
    with active bounds: x >= 0, the gradient vanishes on the free unknowns and points out on the bound ones, and
    the solution is scipy's to round-off."""
    from scipy.optimize import nnls as scipy_nnls
    from telasto.sim.rubber import nnls

    rng = np.random.default_rng(7)
    bound = 0
    for _ in range(50):
        a, b = rng.normal(size=(20, 6)), rng.normal(size=20)
        x = nnls(a, b)
        w = a.T @ (b - a @ x)
        assert np.all(x >= 0.0)
        assert np.abs(w[x > 0.0]) == pytest.approx(0.0, abs=1e-12)
        assert np.all(w[x == 0.0] <= 1e-12)
        assert x == pytest.approx(scipy_nnls(a, b)[0], abs=1e-12)
        bound += int(np.sum(x == 0.0))
    assert bound > 20  # the bounds were active, not an unconstrained least squares in disguise
