"""Grouser relations (thesis eqs. 15-19) against hand-worked values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.terra import grousers as gr

PHI_30 = math.radians(30.0)


def test_flow_value() -> None:
    # tan^2(45 + 15 deg) = tan^2 60 deg = 3; phi = 0 -> 1
    assert gr.flow_value(PHI_30) == pytest.approx(3.0, rel=1e-12)
    assert gr.flow_value(0.0) == pytest.approx(1.0, rel=1e-12)


def test_passive_pressure_eq15() -> None:
    # 1000 N/m^3 * 0.1 m * 3 + 500 Pa * 3 + 2 * 100 Pa * sqrt 3 = 300 + 1500 + 346.41016 = 2146.41016 Pa
    assert gr.passive_pressure_pa(0.1, 1000.0, 500.0, 100.0, PHI_30) == pytest.approx(2146.41016, rel=1e-8)


def test_grouser_force_eq16_by_hand_and_as_the_integral_of_eq15() -> None:
    # 0.5 * 1000 * 0.1^2 * 3 + 500 * 0.1 * 3 + 2 * 100 * 0.1 * sqrt 3 = 15 + 150 + 34.641016 = 199.641016 N/m
    assert gr.grouser_force_per_width_n_per_m(0.1, 1000.0, 500.0, 100.0, PHI_30) == pytest.approx(199.641016, rel=1e-8)
    nodes, weights = np.polynomial.legendre.leggauss(8)
    z = 0.05 * (nodes + 1.0)
    integral = 0.05 * float(np.sum(weights * gr.passive_pressure_pa(z, 1000.0, 500.0, 100.0, PHI_30)))
    assert gr.grouser_force_per_width_n_per_m(0.1, 1000.0, 500.0, 100.0, PHI_30) == pytest.approx(integral, rel=1e-12)


def test_bulldozing_length_limit_eq17() -> None:
    # 0.05 m / tan(45 - 15 deg) = 0.05 / 0.5773503 = 0.0866025 m; with phi = 0 the wedge is 45 deg: l_s = h
    assert gr.bulldozing_length_limit_m(0.05, PHI_30) == pytest.approx(0.0866025, rel=1e-6)
    assert gr.bulldozing_length_limit_m(0.05, 0.0) == pytest.approx(0.05, rel=1e-12)


def test_bulldozing_happens_only_when_the_next_grouser_is_outside_the_passive_zone() -> None:
    limit = gr.bulldozing_length_limit_m(0.03, math.radians(20.7))  # 0.0434 m
    assert bool(gr.grousers_bulldoze(limit, 0.0762))  # 3 inch pitch: each grouser has its own wedge
    assert not bool(gr.grousers_bulldoze(limit, 0.03))  # closer: the soil is trapped between them


def test_trapped_soil_traction_eq18() -> None:
    # 0.1 m^2 * (1000 Pa * 0.25 + 2000 Pa * 0.75) = 0.1 * 1750 = 175 N
    assert gr.trapped_soil_traction_n(0.1, 1000.0, 2000.0, 0.25) == pytest.approx(175.0, rel=1e-12)


def test_side_wall_thrust_eq19() -> None:
    # 2 * 2 m * 0.03 m * 1000 Pa = 120 N;
    # 1000 N * tan 45 * 0.64 * 0.075 * atan(1/0.075) = 48 * 1.4959299 = 71.80495 N; total 191.80495 N
    value = gr.side_wall_thrust_n(2.0, 0.03, 0.4, 1000.0, 1000.0, math.radians(45.0))
    assert value == pytest.approx(191.80495, rel=1e-7)
