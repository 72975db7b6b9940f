"""Tractive effort: eq. (13) integrated numerically against Wong's closed form, limits and properties."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from telasto.terra import traction

PHI = math.radians(20.7)


def test_closed_form_attachment1_by_hand() -> None:
    # A tau_max = 0.8 m^2 * 6926.7225 Pa = 5541.3780 N; i l / K = 0.0125 * 2 / 0.003 = 8.3333
    # F = 5541.3780 * [1 - (0.003/0.025)(1 - e^-8.3333)] = 5541.3780 * (1 - 0.12 * 0.99975990) = 4876.5725 N
    value = traction.tractive_effort_closed_form_n(0.8, 1962.0, 6000.0, PHI, 0.0125, 2.0, 0.003)
    assert float(value) == pytest.approx(4876.5725, rel=1e-8)


def test_closed_form_limits() -> None:
    full = 0.8 * (6000.0 + 2452.5 * math.tan(PHI))
    # no slip: no shear displacement, no tractive effort; series branch and exact branch agree at the seam
    assert float(traction.tractive_effort_closed_form_n(0.8, 1962.0, 6000.0, PHI, 0.0, 2.0, 0.003)) == 0.0
    # near zero the fraction is x/2 - x^2/6 + x^3/24 with x = i l / K: one x below, one above the seam (1e-6)
    x = np.array([1e-9, 1.5e-6, 1e-3])
    fraction = traction.developed_fraction(x * 0.003 / 2.0, 2.0, 0.003)
    np.testing.assert_allclose(fraction, x / 2 - x**2 / 6 + x**3 / 24, rtol=1e-9)
    # i l >> K: the whole contact works at full strength, F -> A c + W tan phi
    far = traction.tractive_effort_closed_form_n(0.8, 1962.0, 6000.0, PHI, 1.0, 2.0, 1e-6)
    assert float(far) == pytest.approx(full, rel=1e-6)


def test_numerical_integral_equals_closed_form_attachment1() -> None:
    numerical = traction.tractive_effort_numerical_n(0.4, 2.0, 0.0125, 6000.0, PHI, 0.003, 2452.5)
    closed = float(traction.tractive_effort_closed_form_n(0.8, 1962.0, 6000.0, PHI, 0.0125, 2.0, 0.003))
    assert numerical == pytest.approx(closed, rel=1e-6)


@settings(max_examples=150, deadline=None)
@given(
    slip=st.floats(1e-4, 1.0),
    length_m=st.floats(0.3, 5.0),
    width_m=st.floats(0.1, 1.0),
    k_m=st.floats(5e-4, 0.2),
    pressure_pa=st.floats(100.0, 50000.0),
    cohesion_pa=st.floats(0.0, 20000.0),
    phi_deg=st.floats(0.0, 45.0),
)
def test_numerical_integral_equals_closed_form_everywhere(
    slip: float,
    length_m: float,
    width_m: float,
    k_m: float,
    pressure_pa: float,
    cohesion_pa: float,
    phi_deg: float,
) -> None:
    phi = math.radians(phi_deg)
    area = width_m * length_m
    numerical = traction.tractive_effort_numerical_n(width_m, length_m, slip, cohesion_pa, phi, k_m, pressure_pa)
    closed = float(
        traction.tractive_effort_closed_form_n(area, pressure_pa * area, cohesion_pa, phi, slip, length_m, k_m)
    )
    assert numerical == pytest.approx(closed, rel=1e-6)


def test_numerical_integral_with_a_linear_pressure_profile() -> None:
    # p(x) = p0 (0.5 + x/l): F = b [c I0 + tan(phi) p0 (0.5 I0 + I1 / l)] with a = i/K and
    # I0 = int (1 - e^{-ax}) dx = l - (1 - e^{-al})/a,
    # I1 = int x (1 - e^{-ax}) dx = l^2/2 - [1/a^2 - e^{-al}(l/a + 1/a^2)]
    b, length, slip, k, c, p0 = 0.4, 2.0, 0.05, 0.02, 3000.0, 2000.0
    a = slip / k
    i0 = length - (1.0 - math.exp(-a * length)) / a
    i1 = length**2 / 2.0 - (1.0 / a**2 - math.exp(-a * length) * (length / a + 1.0 / a**2))
    expected = b * (c * i0 + math.tan(PHI) * p0 * (0.5 * i0 + i1 / length))
    value = traction.tractive_effort_numerical_n(b, length, slip, c, PHI, k, lambda x: p0 * (0.5 + x / length))
    assert value == pytest.approx(expected, rel=1e-9)


@settings(max_examples=100, deadline=None)
@given(
    slips=st.lists(st.floats(0.0, 1.0), min_size=2, max_size=8),
    k_m=st.floats(5e-4, 0.2),
    length_m=st.floats(0.3, 5.0),
)
def test_tractive_effort_is_monotone_in_slip_and_bounded_by_the_shear_strength(
    slips: list[float], k_m: float, length_m: float
) -> None:
    ordered = np.sort(np.asarray(slips))
    area, load = 0.4 * length_m, 1962.0
    efforts = traction.tractive_effort_closed_form_n(area, load, 6000.0, PHI, ordered, length_m, k_m)
    bound = area * 6000.0 + load * math.tan(PHI)  # A c + W tan phi
    assert np.all(np.diff(efforts) >= -1e-9 * bound)
    assert np.all(efforts >= 0.0)
    assert np.all(efforts <= bound * (1 + 1e-12))
