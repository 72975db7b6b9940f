"""Tractive effort of a track: eq. (13) integrated numerically, and Wong's closed form for uniform pressure.

SI units; x runs along a flat contact from its front (x = 0, where shearing starts) to its rear (x = l).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from telasto.terra.relations import shear_strength_pa

Profile = Callable[[npt.NDArray[np.float64]], npt.NDArray[np.float64]]
_GAUSS_ORDER = 24  # nodes per panel; with the graded panels below the integral is exact to ~1e-14


def _graded_breakpoints(length_m: float, boundary_layer_m: float) -> npt.NDArray[np.float64]:
    """Panel ends 0, s, 2s, 4s, ... up to l: dense where exp(-x/s) varies, sparse where it has settled."""
    points = [0.0]
    step = max(boundary_layer_m, length_m * 1e-9)
    while points[-1] + step < length_m:
        points.append(points[-1] + step)
        step *= 2.0
    points.append(length_m)
    return np.asarray(points)


def integrate_along_contact(integrand: Profile, length_m: float, boundary_layer_m: float) -> float:
    """Integral of ``integrand(x)`` over [0, l] by composite Gauss-Legendre on geometrically graded panels.

    ``boundary_layer_m`` is the length over which the integrand changes fastest near x = 0 (K / i for
    the Janosi-Hanamoto curve); panels double in length away from it.
    """
    nodes, weights = np.polynomial.legendre.leggauss(_GAUSS_ORDER)
    edges = _graded_breakpoints(length_m, boundary_layer_m)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    x = (mid[:, None] + half[:, None] * nodes[None, :]).ravel()
    w = (half[:, None] * weights[None, :]).ravel()
    return float(np.sum(w * integrand(x)))


Array = npt.NDArray[np.float64]
ShearCurve = Callable[[Array, Array], Array]


def tractive_effort_curve_n(
    width_m: float,
    length_m: float,
    slip: float,
    cohesion_pa: float,
    friction_angle_rad: float,
    pressure_pa: float | Profile,
    shear_of: ShearCurve,
    shear_length_m: float,
) -> float:
    """Eq. (13) for any shear curve: F = b * integral of tau(tau_max(p(x)), j = i x) dx over a flat contact.

    ``shear_of(tau_max, j)`` gives the shear stress (Pa) from the Mohr-Coulomb strength (eq. 9) and the shear
    displacement (m); ``shear_length_m`` is its displacement scale (K, or K_w), used to grade the quadrature.
    """

    def shear_at(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        pressure = pressure_pa(x) if callable(pressure_pa) else np.full_like(x, pressure_pa)
        strength = np.asarray(shear_strength_pa(pressure, cohesion_pa, friction_angle_rad), dtype=float)
        return np.asarray(shear_of(strength, slip * x), dtype=float)

    boundary_layer_m = shear_length_m / slip if slip > 0.0 else length_m
    return width_m * integrate_along_contact(shear_at, length_m, boundary_layer_m)


def tractive_effort_numerical_n(
    width_m: float,
    length_m: float,
    slip: float,
    cohesion_pa: float,
    friction_angle_rad: float,
    shear_modulus_k_m: float,
    pressure_pa: float | Profile,
) -> float:
    """Tractive effort F = b * integral over the contact of tau(p(x), j(x)) dx (thesis eq. 13; Wong p. 163).

    Flat contact (cos alpha = 1), shear displacement j = i x (eq. 8), Janosi-Hanamoto shear (eq. 10).
    ``pressure_pa`` is either a uniform pressure or a function of x (array in, array out).
    """

    def janosi_hanamoto(strength: Array, j: Array) -> Array:  # eq. 10 on a given strength
        return strength * -np.expm1(-j / shear_modulus_k_m)

    return tractive_effort_curve_n(
        width_m,
        length_m,
        slip,
        cohesion_pa,
        friction_angle_rad,
        pressure_pa,
        janosi_hanamoto,
        shear_modulus_k_m,
    )


def developed_fraction(slip: npt.ArrayLike, length_m: float, shear_modulus_k_m: float) -> npt.NDArray[np.float64]:
    """1 - K/(i l) (1 - exp(-i l / K)): the fraction of the full shear strength developed over the contact.

    Written as 1 + expm1(-x)/x with x = i l / K, with its series x/2 - x^2/6 for small x (0 at i = 0), so it
    stays accurate and finite down to zero slip.
    """
    x = np.asarray(slip, dtype=float) * length_m / shear_modulus_k_m
    small = np.abs(x) < 1e-6
    safe_x = np.where(small, 1.0, x)
    exact = 1.0 + np.expm1(-safe_x) / safe_x
    return np.where(small, x / 2.0 - x * x / 6.0, exact)


def tractive_effort_closed_form_n(
    area_m2: float,
    load_n: float,
    cohesion_pa: float,
    friction_angle_rad: float,
    slip: npt.ArrayLike,
    length_m: float,
    shear_modulus_k_m: float,
) -> npt.NDArray[np.float64]:
    """Wong's closed form for uniform pressure: F = (A c + W tan phi) [1 - K/(i l) (1 - exp(-i l/K))].

    Eq. (13) integrated analytically with j = i x and p = W / A (Wong 4th ed. sec. 2.5, "Bekker's method",
    thesis p. 147-149). Vectorised over ``slip``.
    """
    max_effort_n = area_m2 * shear_strength_pa(load_n / area_m2, cohesion_pa, friction_angle_rad)
    return max_effort_n * developed_fraction(slip, length_m, shear_modulus_k_m)
