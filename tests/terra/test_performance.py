"""Track performance and slip curve: physics checks and bad input."""

from __future__ import annotations

import math
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError
from telasto.terra.models import CurveCase, TrackCase, describe_validation_error
from telasto.terra.performance import slip_curve, track_performance
from telasto.terra.soil import TerraInputError

SWEDISH = {
    "n": 1.44,
    "kc": 10550.0,
    "kphi": 66080.0,
    "cohesion_pa": 6000.0,
    "friction_angle_deg": 20.7,
    "shear_modulus_k_m": 0.003,
}


def case(**changes: Any) -> dict[str, Any]:
    base: dict[str, Any] = {
        "width_m": 0.4,
        "contact_length_m": 2.0,
        "load_n": 1962.0,
        "slip": 0.0125,
        "soil": dict(SWEDISH),
    }
    base.update(changes)
    return base


def test_attachment1_case_by_hand() -> None:
    result = track_performance(TrackCase.model_validate(case()))
    assert result.pressure_pa == pytest.approx(2452.5, rel=1e-12)  # 1962 / 0.8
    # z = (2452.5 / (10550/0.4 + 66080))^(1/1.44) = (2452.5 / 92455)^0.69444 = 0.0265264^0.69444
    #   = 0.0804141 m
    assert result.sinkage_m == pytest.approx(0.0804141, rel=1e-6)
    # R_c = b p z / (n + 1) (since p = k z^n) = 0.4 * 2452.5 * 0.0804141 / 2.44 = 32.3304 N
    assert result.compaction_resistance_n == pytest.approx(0.4 * 2452.5 * 0.0804141 / 2.44, rel=1e-6)
    assert result.tractive_effort_n == pytest.approx(4876.5725, rel=1e-8)
    assert result.tractive_effort_n == pytest.approx(result.tractive_effort_closed_form_n, rel=1e-6)
    assert result.shear_displacement_max_m == pytest.approx(0.025, rel=1e-12)  # i l
    # 6926.7225 * (1 - e^(-0.025/0.003)) = 6926.7225 * 0.9997599 = 6925.0576 Pa
    assert result.shear_stress_rear_pa == pytest.approx(6925.0576, rel=1e-7)
    assert result.drawbar_pull_n == pytest.approx(result.tractive_effort_n - result.compaction_resistance_n)
    assert result.mobile
    assert result.grouser_force_per_width_n_per_m is None


def test_mass_and_force_give_the_same_case() -> None:
    by_mass = track_performance(TrackCase.model_validate({**case(), "load_n": None, "mass_kg": 200.0}))
    by_force = track_performance(TrackCase.model_validate(case()))
    assert by_mass == by_force


def test_weight_balance_pressure_times_area_carries_the_load() -> None:
    result = track_performance(TrackCase.model_validate(case(load_n=3000.0, width_m=0.5, contact_length_m=3.0)))
    assert result.pressure_pa * 0.5 * 3.0 == pytest.approx(3000.0, rel=1e-12)


def test_grouser_outputs() -> None:
    result = track_performance(
        TrackCase.model_validate(case(grouser_height_m=0.03, grouser_spacing_m=0.0762, soil_unit_weight_n_m3=2000.0))
    )
    n_phi = math.tan(math.radians(45 + 20.7 / 2)) ** 2  # 2.0925
    # 0.5 * 2000 * 0.03^2 * N_phi + 2452.5 * 0.03 * N_phi + 2 * 6000 * 0.03 * sqrt(N_phi)
    expected = 0.5 * 2000 * 0.03**2 * n_phi + 2452.5 * 0.03 * n_phi + 2 * 6000 * 0.03 * math.sqrt(n_phi)
    assert result.grouser_force_per_width_n_per_m == pytest.approx(expected, rel=1e-12)
    assert result.bulldozing_length_limit_m == pytest.approx(0.03 / math.tan(math.radians(45 - 20.7 / 2)))
    assert result.grousers_bulldoze is True
    assert result.side_wall_thrust_n is not None and result.side_wall_thrust_n > 2 * 2.0 * 0.03 * 6000.0
    assert not any("unit_weight" in note for note in result.notes)


def test_slip_curve_starts_at_minus_the_resistance_and_rises_towards_full_strength() -> None:
    curve = slip_curve(CurveCase.model_validate({**case(), "slip_points": 11}))
    assert curve.slip[0] == 0.0 and curve.slip[-1] == 1.0 and len(curve.slip) == 11
    assert curve.tractive_effort_n[0] == 0.0
    assert curve.drawbar_pull_n[0] == pytest.approx(-curve.compaction_resistance_n)
    assert all(b >= a for a, b in zip(curve.tractive_effort_n, curve.tractive_effort_n[1:], strict=False))
    assert curve.tractive_effort_n[-1] <= curve.max_tractive_effort_n
    single = track_performance(TrackCase.model_validate(case(slip=0.5)))
    assert curve.tractive_effort_n[5] == pytest.approx(single.tractive_effort_n, rel=1e-12)


@pytest.mark.parametrize(
    ("changes", "key"),
    [
        ({"width_m": 0.0}, "width_m"),
        ({"contact_length_m": -2.0}, "contact_length_m"),
        ({"load_n": -1.0}, "load_n"),
        ({"slip": 1.5}, "slip"),
        ({"slip": -0.1}, "slip"),
        ({"slip": "0.1"}, "slip"),
        ({"width_m": float("nan")}, "width_m"),
        ({"soil": {**SWEDISH, "n": 0.0}}, "soil.n"),
        ({"soil": {**SWEDISH, "friction_angle_deg": 90.0}}, "soil.friction_angle_deg"),
        ({"soil": {**SWEDISH, "friction_angle_deg": -1.0}}, "soil.friction_angle_deg"),
        ({"soil": {k: v for k, v in SWEDISH.items() if k != "kphi"}}, "soil.kphi"),
        ({"soil": {**SWEDISH, "kc": "soft"}}, "soil.kc"),
        ({"soil": "no-such-snow"}, "soil"),
        ({"load_n": None}, "give exactly one of load_n"),
        ({"colour": "red"}, "colour"),
    ],
)
def test_bad_input_names_the_key(changes: dict[str, Any], key: str) -> None:
    with pytest.raises(ValidationError) as info:
        TrackCase.model_validate(case(**changes))
    assert key in describe_validation_error(info.value)


def test_a_snow_that_cannot_carry_the_load_is_reported() -> None:
    weak = {**SWEDISH, "kc": -100000.0}  # kc/b + kphi = -250000 + 66080 < 0
    with pytest.raises(TerraInputError, match="cannot carry") as info:
        track_performance(TrackCase.model_validate(case(soil=weak)))
    assert info.value.field == "soil"
    with pytest.raises(TerraInputError, match="sinkage 0.08041 m exceeds max_sinkage_m 0.05 m"):
        track_performance(TrackCase.model_validate(case(max_sinkage_m=0.05)))


# Mostly plausible magnitudes (so the calculation runs), sometimes anything at all (NaN, inf, negative).
finite = st.one_of(st.floats(1e-9, 1e9), st.floats(1e-9, 1.0), st.floats(allow_nan=True, allow_infinity=True))


@settings(max_examples=300, deadline=None)
@given(
    width=finite,
    length=finite,
    load=finite,
    slip=finite,
    n=finite,
    kc=finite,
    kphi=finite,
    c=finite,
    phi=finite,
    k=finite,
    grouser=st.one_of(st.none(), finite),
)
def test_any_numbers_give_a_finite_result_or_a_named_error(
    width: float,
    length: float,
    load: float,
    slip: float,
    n: float,
    kc: float,
    kphi: float,
    c: float,
    phi: float,
    k: float,
    grouser: float | None,
) -> None:
    data = {
        "width_m": width,
        "contact_length_m": length,
        "load_n": load,
        "slip": slip,
        "grouser_height_m": grouser,
        "soil": {
            "n": n,
            "kc": kc,
            "kphi": kphi,
            "cohesion_pa": c,
            "friction_angle_deg": phi,
            "shear_modulus_k_m": k,
        },
    }
    try:
        result = track_performance(TrackCase.model_validate(data))
    except ValidationError as exc:
        assert describe_validation_error(exc)
        return
    except TerraInputError as exc:
        assert exc.field and exc.reason
        return
    for key, value in result.model_dump().items():
        assert not isinstance(value, float) or math.isfinite(value), key


def test_hump_shear_curve_tractive_effort_against_its_analytic_integral() -> None:
    # eq. 13 with eq. 21 and j = i x, a = i / K_w, B = 1/(K_r (1 - 1/e)) - 1:
    # F = b tau_max K_r [l - (1 - e^{-al})/a + B e ((1 - e^{-al})/a - (1 - e^{-2al})/(2a))]
    kr, kw, slip = 0.6, 0.02, 0.05
    frozen = {**SWEDISH, "shear_curve": "hump", "residual_ratio_kr": kr, "peak_displacement_kw_m": kw}
    result = track_performance(TrackCase.model_validate(case(soil=frozen, slip=slip)))
    a, length, b = slip / kw, 2.0, 0.4
    big_b = 1.0 / (kr * (1.0 - math.exp(-1.0))) - 1.0
    e1, e2 = (1.0 - math.exp(-a * length)) / a, (1.0 - math.exp(-2 * a * length)) / (2 * a)
    expected = b * result.shear_strength_pa * kr * (length - e1 + big_b * math.e * (e1 - e2))
    assert result.tractive_effort_n == pytest.approx(expected, rel=1e-9)
    assert result.tractive_effort_closed_form_n is None
    # j at the rear = 0.1 m = 5 K_w: well past the peak, the shear has fallen towards K_r tau_max
    assert kr * result.shear_strength_pa < result.shear_stress_rear_pa < result.shear_strength_pa


def test_hump_curve_needs_its_parameters() -> None:
    with pytest.raises(ValidationError, match="shear_curve 'hump' needs peak_displacement_kw_m"):
        TrackCase.model_validate(case(soil={**SWEDISH, "shear_curve": "hump", "residual_ratio_kr": 0.5}))
