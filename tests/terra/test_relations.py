"""Each relation of thesis chapter 3 against a value worked by hand (arithmetic in the comments)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.terra import relations as rel

REL = 1e-12  # hand arithmetic below is exact to the printed digits; only float rounding remains


def test_normal_pressure_eq5_static_plus_damping() -> None:
    # 200 kg * 9.81 / (0.4 m * 2 m) = 1962 / 0.8 = 2452.5 Pa; damping 0.001 Pa s/m * 0.001 m/s = 1e-6 Pa
    assert rel.normal_pressure_pa(1962.0, 0.8, 0.001, 0.001) == pytest.approx(2452.500001, rel=REL)
    assert rel.normal_pressure_pa(1962.0, 0.8) == pytest.approx(2452.5, rel=REL)


def test_bekker_pressure_eq6_and_its_inverse() -> None:
    # b = 0.5 m, kc = 1000 N/m^2, kphi = 20000 N/m^3, n = 1: (1000/0.5 + 20000) * 0.1 = 22000 * 0.1 = 2200 Pa
    assert rel.bekker_pressure_pa(0.1, 0.5, 1.0, 1000.0, 20000.0) == pytest.approx(2200.0, rel=REL)
    # n = 2: 22000 * 0.1^2 = 220 Pa; the inverse gives (220 / 22000)^(1/2) = 0.1 m back
    assert rel.bekker_pressure_pa(0.1, 0.5, 2.0, 1000.0, 20000.0) == pytest.approx(220.0, rel=REL)
    assert rel.bekker_sinkage_m(220.0, 0.5, 2.0, 1000.0, 20000.0) == pytest.approx(0.1, rel=REL)


def test_bekker_sinkage_is_vectorised_and_refuses_a_soil_without_bearing() -> None:
    sinkages = rel.bekker_sinkage_m(np.array([2200.0, 4400.0]), 0.5, 1.0, 1000.0, 20000.0)
    np.testing.assert_allclose(sinkages, [0.1, 0.2], rtol=REL)
    with pytest.raises(ValueError, match="carries no load"):
        rel.bekker_sinkage_m(1000.0, 0.5, 1.0, -20000.0, 1000.0)  # -40000 + 1000 < 0


def test_compaction_resistance_is_the_integral_of_pressure_over_sinkage() -> None:
    # b (kc/b + kphi) z^(n+1)/(n+1) = 0.5 * 22000 * 0.1^2 / 2 = 55 N
    assert rel.compaction_resistance_n(0.1, 0.5, 1.0, 1000.0, 20000.0) == pytest.approx(55.0, rel=REL)
    # physics: the same as b * integral of p(z) dz from 0 to z (work per unit travel), here n = 1.44
    z = np.linspace(0.0, 0.08, 20001)
    work = 0.4 * np.trapezoid(rel.bekker_pressure_pa(z, 0.4, 1.44, 10550.0, 66080.0), z)
    assert rel.compaction_resistance_n(0.08, 0.4, 1.44, 10550.0, 66080.0) == pytest.approx(work, rel=1e-6)


def test_slip_eq7_from_sprocket_and_ground_speed() -> None:
    # r omega = 0.1 m * 100 rad/s = 10 m/s; V = 9 m/s -> i = 1 - 9/10 = 0.1
    assert rel.slip_from_speeds(0.1, 100.0, 9.0) == pytest.approx(0.1, rel=REL)
    assert rel.slip_from_speeds(0.1, 100.0, 10.0) == pytest.approx(0.0, abs=1e-15)  # rolling freely
    with pytest.raises(ValueError, match="must be > 0"):
        rel.slip_from_speeds(0.1, 0.0, 1.0)


def test_slip_velocity_eq7() -> None:
    # 10 m/s * (1 - 0.9 cos 0) = 1 m/s; on a vertical part (alpha = 90 deg) the whole 10 m/s is slip
    assert rel.slip_velocity_m_s(0.1, 100.0, 0.1) == pytest.approx(1.0, rel=REL)
    assert rel.slip_velocity_m_s(0.1, 100.0, 0.1, math.pi / 2) == pytest.approx(10.0, rel=REL)


def test_shear_displacement_eq8() -> None:
    # flat: 2 - 0.9 * 2 = 0.2 m = i l; curved: l = 2.1 m along, x_p = 2 m -> 2.1 - 1.8 = 0.3 m
    assert rel.shear_displacement_m(2.0, 2.0, 0.1) == pytest.approx(0.2, rel=1e-12)
    assert rel.shear_displacement_m(2.1, 2.0, 0.1) == pytest.approx(0.3, rel=1e-12)


def test_mohr_coulomb_eq9() -> None:
    # 1000 Pa + 2000 Pa * tan 45 deg = 3000 Pa
    assert rel.shear_strength_pa(2000.0, 1000.0, math.radians(45.0)) == pytest.approx(3000.0, rel=REL)


def test_janosi_hanamoto_eq10() -> None:
    # at j = K: 3000 * (1 - e^-1) = 3000 * 0.6321205588 = 1896.3616765 Pa; j = 0 -> 0; j >> K -> 3000
    phi = math.radians(45.0)
    assert rel.janosi_hanamoto_shear_pa(2000.0, 0.01, 1000.0, phi, 0.01) == pytest.approx(1896.3616765, rel=1e-9)
    assert rel.janosi_hanamoto_shear_pa(2000.0, 0.0, 1000.0, phi, 0.01) == 0.0
    assert rel.janosi_hanamoto_shear_pa(2000.0, 10.0, 1000.0, phi, 0.01) == pytest.approx(3000.0, rel=REL)


def test_hump_shear_eq21_peak_residual_and_a_point() -> None:
    kr, kw = 0.5, 0.02
    # at j = Kw: tau_max Kr [1 + 1/(Kr(1-1/e)) - 1] (1 - 1/e) = tau_max exactly
    assert rel.hump_shear_pa(1000.0, kw, kr, kw) == pytest.approx(1000.0, rel=1e-12)
    # far along the curve it settles at Kr tau_max = 500 Pa
    assert rel.hump_shear_pa(1000.0, 100 * kw, kr, kw) == pytest.approx(500.0, rel=1e-12)
    # j = 2 Kw: 0.5 [1 + (1/(0.5 * 0.6321206) - 1) e^-1] (1 - e^-2)
    #         = 0.5 [1 + 2.1639534 * 0.3678794] * 0.8646647 = 0.5 * 1.7960702 * 0.8646647 = 0.7765009
    assert rel.hump_shear_pa(1000.0, 2 * kw, kr, kw) == pytest.approx(776.5009, rel=1e-6)
    samples = rel.hump_shear_pa(1000.0, np.linspace(0.0, 10 * kw, 2001), kr, kw)
    # The formula passes through tau_max at Kw but its true maximum lies a little off: for Kr = 0.5 it is
    # 1006.5 Pa at j = 0.88 Kw (sampled here). So "Kw = displacement at the peak" holds only approximately.
    assert float(np.max(samples)) == pytest.approx(1006.53, rel=1e-5)


def test_external_motion_resistance_eq11() -> None:
    # 0.4 m * 1000 Pa * sin(0.1) * 2 m = 0.4 * 1000 * 0.0998334 * 2 = 79.86673 N; a flat contact gives 0
    lengths = np.linspace(0.0, 2.0, 11)
    assert rel.motion_resistance_profile_n(0.4, lengths, np.full(11, 1000.0), np.full(11, 0.1)) == pytest.approx(
        79.86673, rel=1e-6
    )
    assert rel.motion_resistance_profile_n(0.4, lengths, np.full(11, 1000.0), np.zeros(11)) == 0.0


def test_belly_drag_eq12() -> None:
    # 0.5 m * 1 m * (1000 sin 0.1 + 200 cos 0.1) = 0.5 * (99.83342 + 199.00083) = 149.41712 N
    assert rel.belly_drag_n(0.5, 1.0, 1000.0, 200.0, 0.1) == pytest.approx(149.41712, rel=1e-7)


def test_belly_drag_profile_eq12_matches_the_uniform_form_and_adds_up() -> None:
    lengths = np.linspace(0.0, 1.0, 5)
    uniform = rel.belly_drag_profile_n(0.5, lengths, np.full(5, 1000.0), np.full(5, 200.0), np.full(5, 0.1))
    assert uniform == pytest.approx(149.41712, rel=1e-7)
    # pressure rising linearly 0 -> 2000 Pa on a flat belly: only the shear term counts, 0.5 * 200 * 1 = 100 N
    flat = rel.belly_drag_profile_n(0.5, lengths, np.linspace(0.0, 2000.0, 5), np.full(5, 200.0), np.zeros(5))
    assert flat == pytest.approx(100.0, rel=1e-12)


def test_drawbar_pull_eq14() -> None:
    assert rel.drawbar_pull_n(100.0, 30.0, 20.0) == pytest.approx(50.0, rel=REL)
