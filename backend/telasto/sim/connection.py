"""The segment connection (thesis 4.1, Table 1) as a compiled (exudyn.symbolic) force law.

Each connection joins the rear joint of one segment to the front joint of the next. In the joint frame of
the first segment (x along the segment, y its normal in the side view, SI): the longitudinal force follows
the measured polynomial F(u) = sum k_i u^i (continued linearly outside the measured stretch range, so a wild
state cannot flip the force), the shear force is linear, the bending moment follows its polynomial in the
relative angle, all with viscous damping. Stiffness and damping are scaled by the frequency-scaling factor
at the loop frequency. (The hysteretic loss model acts in the compiled track element only: ``chain.py``.)"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from telasto.sim.rubber import MaxwellBranches, constant_loss_branches
from telasto.sim_contract.rig import SegmentConnection

# The MTS tests strained the belt from -1 to 2 mm (thesis 4.1); the polynomial is not trusted outside.
STRETCH_RANGE_M = (-1.0e-3, 2.0e-3)  # default when the rig gives no valid stretch
BENDING_RANGE_RAD = (-1.2, 1.2)  # beyond ~70 deg of bending per joint the fit is continued linearly


@dataclass(frozen=True)
class ConnectionLaw:
    """The scaled coefficients of one connection, SI."""

    longitudinal_poly_n: tuple[float, ...]
    longitudinal_damping_ns_per_m: float
    shear_stiffness_n_per_m: float
    shear_damping_ns_per_m: float
    bending_poly_nm: tuple[float, ...]
    bending_damping_nms_per_rad: float
    stretch_range_m: tuple[float, float] = STRETCH_RANGE_M
    loss_model: str = "viscous"  # "hysteretic": the damping fields are unused, the loss factor acts (rubber.py)
    loss_factor: float = 0.0
    loss_band_hz: tuple[float, float] | None = None
    reference_frequency_hz: float | None = None

    def branches(self) -> MaxwellBranches | None:
        """The hysteretic law's Maxwell branches (stiffness ratios to the measured storage), None if viscous."""
        if self.loss_model != "hysteretic" or self.loss_band_hz is None or self.reference_frequency_hz is None:
            return None
        return constant_loss_branches(self.loss_factor, self.loss_band_hz, self.reference_frequency_hz)

    def longitudinal_force_n(self, stretch_m: float) -> float:
        return _clamped_poly(self.longitudinal_poly_n, self.stretch_range_m, stretch_m)

    def longitudinal_force_array_n(self, stretch_m: np.ndarray) -> np.ndarray:
        """``longitudinal_force_n`` for an array of stretches (m), vectorised."""
        lo, hi = self.stretch_range_m
        s_lo, s_hi = _end_slopes(self.longitudinal_poly_n, self.stretch_range_m)
        u = np.asarray(stretch_m, dtype=float)
        xc = np.clip(u, lo, hi)
        return np.asarray(
            _poly(self.longitudinal_poly_n, xc) + s_lo * np.minimum(u - lo, 0.0) + s_hi * np.maximum(u - hi, 0.0)
        )

    def bending_moment_nm(self, angle_rad: float) -> float:
        return _clamped_poly(self.bending_poly_nm, BENDING_RANGE_RAD, angle_rad)

    def max_longitudinal_stiffness_n_per_m(self) -> float:
        grid = np.linspace(*self.stretch_range_m, 61)
        return float(max(_poly_slope(self.longitudinal_poly_n, u) for u in grid))


def frequency_factor(points: Sequence[tuple[float, float]], frequency_hz: float) -> float:
    """Linear interpolation in the (frequency_hz, factor) table, held at its ends; 1 without a table."""
    if not points:
        return 1.0
    freqs = [f for f, _ in points]
    factors = [k for _, k in points]
    return float(np.interp(frequency_hz, freqs, factors))


def scaled_law(conn: SegmentConnection, loop_frequency_hz: float) -> ConnectionLaw:
    """The connection law with stiffness and damping scaled at the track's loop frequency."""
    k = frequency_factor(conn.frequency_scaling, loop_frequency_hz)
    return ConnectionLaw(
        longitudinal_poly_n=tuple(k * c for c in conn.longitudinal_poly_n),
        longitudinal_damping_ns_per_m=k * conn.longitudinal_damping_ns_per_m,
        shear_stiffness_n_per_m=k * conn.shear_stiffness_n_per_m,
        shear_damping_ns_per_m=k * conn.shear_damping_ns_per_m,
        bending_poly_nm=tuple(k * c for c in conn.bending_poly_nm),
        bending_damping_nms_per_rad=k * conn.bending_damping_nms_per_rad,
        stretch_range_m=(STRETCH_RANGE_M[0], conn.longitudinal_valid_stretch_m or STRETCH_RANGE_M[1]),
        loss_model=conn.loss_model,
        loss_factor=conn.loss_factor,
        loss_band_hz=conn.loss_band_hz,
        reference_frequency_hz=conn.reference_frequency_hz,
    )


def _poly(coeffs: Sequence[float], x: Any) -> Any:
    """sum c_i x^(i+1), Horner form (works for floats and symbolic reals)."""
    acc: Any = 0.0
    for c in reversed(coeffs):
        acc = (acc + c) * x
    return acc


def _poly_slope(coeffs: Sequence[float], x: float) -> float:
    return float(sum((i + 1) * c * x**i for i, c in enumerate(coeffs)))


def _end_slopes(coeffs: Sequence[float], bounds: tuple[float, float]) -> tuple[float, float]:
    """Slopes used beyond the range; never below the linear coefficient, so the law stays stiffening."""
    base = max(coeffs[0], 0.0)
    return max(_poly_slope(coeffs, bounds[0]), base), max(_poly_slope(coeffs, bounds[1]), base)


def _clamped_poly(coeffs: Sequence[float], bounds: tuple[float, float], x: float) -> float:
    lo, hi = bounds
    s_lo, s_hi = _end_slopes(coeffs, bounds)
    xc = min(max(x, lo), hi)
    return float(_poly(coeffs, xc) + s_lo * min(x - lo, 0.0) + s_hi * max(x - hi, 0.0))


def _symbolic_clamped_poly(esym: Any, coeffs: Sequence[float], bounds: tuple[float, float], x: Any) -> Any:
    lo, hi = bounds
    s_lo, s_hi = _end_slopes(coeffs, bounds)
    xc = esym.min(esym.max(x, lo), hi)
    return _poly(coeffs, xc) + s_lo * esym.min(x - lo, 0.0) + s_hi * esym.max(x - hi, 0.0)


def make_symbolic_force_law(mbs: Any, law: ConnectionLaw) -> Any:
    """A compiled springForceTorqueUserFunction for ObjectConnectorRigidBodySpringDamper (keep it alive)."""
    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    from telasto.sim.engine import exu as exudyn

    esym: Any = exudyn.symbolic  # type: ignore[attr-defined]  # compiled module, not in the stubs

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
        f_long = _symbolic_clamped_poly(esym, law.longitudinal_poly_n, law.stretch_range_m, displacement[0])
        f_long = f_long + law.longitudinal_damping_ns_per_m * velocity[0]
        f_shear = law.shear_stiffness_n_per_m * displacement[1] + law.shear_damping_ns_per_m * velocity[1]
        m_bend = _symbolic_clamped_poly(esym, law.bending_poly_nm, BENDING_RANGE_RAD, rotation[2])
        m_bend = m_bend + law.bending_damping_nms_per_rad * angularVelocity[2]
        return [f_long, f_shear, 0.0 * displacement[2], 0.0 * displacement[2], 0.0 * displacement[2], m_bend]

    return CreateSymbolicUserFunction(
        mbs,
        force_torque,
        "springForceTorqueUserFunction",
        itemTypeName="ObjectConnectorRigidBodySpringDamper",
    )
