"""Rubber's hysteretic loss as a causal law: a generalized Maxwell (Wiechert) model fitted to a loss factor.

Rubber loses nearly the same fraction of its stored energy per cycle whatever the rate (a loss factor
tan delta = E''/E' roughly constant over frequency); a viscous damper's loss per cycle grows with the
frequency. The exact "constant tan delta" law is not causal (its force would anticipate the motion), so the
belt uses the causal law closest to it: an equilibrium spring ``k_inf`` in parallel with Maxwell branches
(spring ``k_i`` in series with a dashpot ``k_i tau_i``) whose relaxation times are log-spaced over the band of
frequencies the belt sees, their stiffnesses fitted (non-negative least squares) so that tan delta = eta over
that band. Kramers-Kronig then fixes the rest: with a constant tan delta the storage stiffness must rise with
frequency, about as f^(2 arctan(eta) / pi) (thesis Table 1 shows exactly that rise: docs/physics.md, rubber).

Stiffnesses here are ratios to the storage stiffness at the reference frequency (the frequency the material
was measured at); multiply by that stiffness (N/m or Nm/rad) for one direction of a joint.

Time stepping (``BranchState.step``, and the same formula in the compiled kernel): exact for a deformation
that is linear within the step, unconditionally stable for any relaxation time,
``sigma_i(t+h) = exp(-h/tau_i) sigma_i(t) + k_i tau_i (1 - exp(-h/tau_i)) (x(t+h) - x(t)) / h``.
The dashpot of branch i dissipates ``sigma_i^2 / (k_i tau_i)`` (W, with sigma in N and k in N/m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

FIT_POINTS_PER_DECADE = 24
REFERENCE_ROW_WEIGHT = 1.0e3  # the storage at the reference frequency is a constraint, not one more point


@dataclass(frozen=True)
class MaxwellBranches:
    """A Wiechert model in units of the storage stiffness at ``reference_hz``: equilibrium stiffness ratio,
    branch stiffness ratios and relaxation times (s)."""

    equilibrium: float
    stiffness: tuple[float, ...]
    relaxation_s: tuple[float, ...]
    reference_hz: float

    def _terms(self, frequency_hz: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        w = 2.0 * math.pi * np.asarray(frequency_hz, dtype=float)[..., None]
        wt = w * np.asarray(self.relaxation_s)
        return wt**2 / (1.0 + wt**2), wt / (1.0 + wt**2)

    def storage(self, frequency_hz: float | np.ndarray) -> np.ndarray:
        """Storage stiffness ratio E'(f) / E'(f_ref)."""
        real, _ = self._terms(frequency_hz)
        return np.asarray(self.equilibrium + real @ np.asarray(self.stiffness))

    def loss(self, frequency_hz: float | np.ndarray) -> np.ndarray:
        """Loss stiffness ratio E''(f) / E'(f_ref)."""
        _, imag = self._terms(frequency_hz)
        return np.asarray(imag @ np.asarray(self.stiffness))

    def loss_factor(self, frequency_hz: float | np.ndarray) -> np.ndarray:
        """tan delta = E'' / E' at ``frequency_hz``."""
        ratio: np.ndarray = self.loss(frequency_hz) / self.storage(frequency_hz)
        return ratio

    def instantaneous(self) -> float:
        """Stiffness ratio against a step of deformation (all dashpots locked): what an explicit step sees."""
        return self.equilibrium + float(sum(self.stiffness))


def nnls(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x >= 0 minimising |a x - b| (Lawson and Hanson's active set method, 1974, ch. 23). Here, not from
    scipy.optimize: importing that costs ~0.5 s of CPU in every run's process for a fit of a few unknowns."""
    n = a.shape[1]
    x, passive = np.zeros(n), np.zeros(n, dtype=bool)
    tol = 10.0 * np.finfo(float).eps * np.abs(a).sum(axis=0).max() * max(a.shape)
    for _ in range(3 * n):
        w = a.T @ (b - a @ x)  # the negative gradient: a free unknown with w > 0 would lower the residual
        if passive.all() or np.max(np.where(passive, -np.inf, w)) <= tol:
            break
        passive[int(np.argmax(np.where(passive, -np.inf, w)))] = True
        while True:
            z = np.zeros(n)
            z[passive] = np.linalg.lstsq(a[:, passive], b, rcond=None)[0]
            if np.all(z[passive] > 0.0):
                x = z
                break
            blocking = passive & (z <= 0.0)  # step from x towards z until the first unknown reaches 0
            alpha = np.min(x[blocking] / (x[blocking] - z[blocking]))
            x = x + alpha * (z - x)
            passive &= x > tol
            x[~passive] = 0.0
    return x


@lru_cache(maxsize=64)  # a fit takes ~1 ms; every model build asks for the same few
def constant_loss_branches(
    loss_factor: float, band_hz: tuple[float, float], reference_hz: float, branches_per_decade: float = 1.0
) -> MaxwellBranches:
    """The Wiechert model with tan delta ~ ``loss_factor`` over ``band_hz`` and storage 1 at ``reference_hz``.

    Relaxation times 1 / (2 pi f_i) with f_i log-spaced from the band's low to its high end; equilibrium and
    branch stiffnesses >= 0 (a passive material) from least squares of E'' - eta E' = 0 on a log grid over the
    band. ``loss_factor`` 0 gives a plain spring (no branch)."""
    low, high = band_hz
    if not 0.0 < low < high:
        raise ValueError(f"loss band {band_hz} Hz: need 0 < low < high")
    if loss_factor < 0.0:
        raise ValueError(f"loss factor {loss_factor}: must be >= 0")
    if loss_factor == 0.0:
        return MaxwellBranches(1.0, (), (), reference_hz)
    decades = math.log10(high / low)
    n = max(2, math.ceil(decades * branches_per_decade) + 1)
    taus = 1.0 / (2.0 * math.pi * np.logspace(math.log10(low), math.log10(high), n))
    grid = np.logspace(math.log10(low), math.log10(high), max(8, round(decades * FIT_POINTS_PER_DECADE)))
    trial = MaxwellBranches(0.0, tuple([0.0] * n), tuple(taus), reference_hz)
    real, imag = trial._terms(grid)
    rows = np.hstack([-loss_factor * np.ones((len(grid), 1)), imag - loss_factor * real])  # E'' - eta E'
    ref_real, _ = trial._terms(reference_hz)
    rows = np.vstack([rows, REFERENCE_ROW_WEIGHT * np.hstack([[1.0], ref_real])])
    rhs = np.zeros(len(rows))
    rhs[-1] = REFERENCE_ROW_WEIGHT
    weights = nnls(rows, rhs)
    fitted = MaxwellBranches(float(weights[0]), tuple(float(k) for k in weights[1:]), tuple(taus), reference_hz)
    scale = 1.0 / float(fitted.storage(reference_hz))  # exactly 1 at the reference
    return MaxwellBranches(
        fitted.equilibrium * scale, tuple(k * scale for k in fitted.stiffness), tuple(taus), reference_hz
    )


@dataclass
class BranchState:
    """One deformation direction with its Maxwell branches, stepped in time (the reference implementation of
    the kernel's update; tests). Stiffness ``k_ref`` (N/m) scales the ratios of ``branches``."""

    branches: MaxwellBranches
    k_ref: float
    x: float = 0.0
    sigma: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        if self.sigma.size != len(self.branches.stiffness):
            self.sigma = np.zeros(len(self.branches.stiffness))

    def force(self) -> float:
        """Force (N) at the current state: equilibrium spring plus branch stresses."""
        return self.k_ref * self.branches.equilibrium * self.x + float(self.sigma.sum())

    def step(self, x_new: float, h: float) -> float:
        """Advance by ``h`` (s) to deformation ``x_new`` (linear within the step); returns the new force (N)."""
        tau = np.asarray(self.branches.relaxation_s)
        k = self.k_ref * np.asarray(self.branches.stiffness)
        decay = np.exp(-h / tau)
        self.sigma = decay * self.sigma + k * tau * (1.0 - decay) * (x_new - self.x) / h
        self.x = x_new
        return self.force()

    def dissipation_w(self) -> float:
        """Power the dashpots dissipate now (W): sum sigma_i^2 / (k_i tau_i)."""
        k = self.k_ref * np.asarray(self.branches.stiffness)
        c = k * np.asarray(self.branches.relaxation_s)
        active = c > 0.0
        return float(np.sum(self.sigma[active] ** 2 / c[active]))


def loss_per_cycle_j(state: BranchState, amplitude: float, frequency_hz: float, cycles: int = 12) -> float:
    """Energy (J) the law takes in the last of ``cycles`` harmonic cycles x = a sin(w t): the closed work
    integral of the force over the deformation (trapezoid, 400 steps per cycle)."""
    steps = 400
    h = 1.0 / (frequency_hz * steps)
    work, force = 0.0, state.force()
    for i in range(1, cycles * steps + 1):
        x_old = state.x
        x = amplitude * math.sin(2.0 * math.pi * frequency_hz * i * h)
        new_force = state.step(x, h)
        if i > (cycles - 1) * steps:
            work += 0.5 * (force + new_force) * (x - x_old)
        force = new_force
    return work
