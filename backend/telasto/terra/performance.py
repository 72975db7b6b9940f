"""Tractive performance of one snowmobile track on a flat snow surface (thesis sec. 3.1, Bekker/Wong method).

Uniform pressure over a flat contact of width b and length l (the slide rails keep the pressure roughly
constant, thesis sec. 3.1.1); x rearward from the front of the contact. SI units throughout.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from telasto.terra import grousers, relations, traction
from telasto.terra.models import CurveCase, SlipCurve, TrackCase, TrackPerformance
from telasto.terra.soil import SoilParameters, TerraInputError


def case_load_n(case: TrackCase) -> float:
    """The vertical load carried by the track, N (mass times g = 9.81 m/s^2 when given as a mass)."""
    if case.load_n is not None:
        return case.load_n
    assert case.mass_kg is not None  # the model guarantees exactly one of the two
    return case.mass_kg * relations.G_M_S2


def _pressure_and_sinkage(case: TrackCase, soil: SoilParameters) -> tuple[float, float]:
    """Contact pressure (eq. 5) and Bekker sinkage (inverse of eq. 6); TerraInputError if it cannot carry."""
    area_m2 = case.width_m * case.contact_length_m
    if not 0.0 < area_m2 < math.inf:
        raise TerraInputError("width_m", f"width_m * contact_length_m = {area_m2:.3g} m^2 is out of range")
    if not 0.0 < case_load_n(case) / area_m2 < math.inf:
        raise TerraInputError("load_n", "the load over the contact area gives no finite pressure")
    pressure = float(
        relations.normal_pressure_pa(case_load_n(case), area_m2, soil.damping_pa_s_m, case.vertical_speed_m_s)
    )
    if not pressure < math.inf:
        raise TerraInputError("vertical_speed_m_s", "the damping term makes the pressure infinite")
    if pressure <= 0.0:
        raise TerraInputError("vertical_speed_m_s", f"the damping term makes the pressure {pressure:.6g} Pa <= 0")
    modulus = relations.bekker_modulus(soil.kc, soil.kphi, case.width_m)
    if modulus <= 0.0:
        raise TerraInputError(
            "soil",
            f"kc/b + kphi = {modulus:.6g} N/m^(n+2) <= 0 at width {case.width_m} m: this snow cannot carry any load",
        )
    sinkage = float(relations.bekker_sinkage_m(pressure, case.width_m, soil.n, soil.kc, soil.kphi))
    if not math.isfinite(sinkage):
        raise TerraInputError("soil", "the sinkage is not finite: this snow cannot carry the load")
    if case.max_sinkage_m is not None and sinkage > case.max_sinkage_m:
        raise TerraInputError(
            "max_sinkage_m",
            f"the snow cannot carry the load: sinkage {sinkage:.4g} m exceeds max_sinkage_m {case.max_sinkage_m:.4g} m",
        )
    return pressure, sinkage


def _require_finite(values: dict[str, Any]) -> None:
    """Refuse, naming the first output, results that overflowed (inputs far outside physical ranges)."""
    for key, value in values.items():
        numbers = value if isinstance(value, list) else [value]
        if any(isinstance(number, float) and not math.isfinite(number) for number in numbers):
            raise TerraInputError("case", f"{key} is not finite: the inputs are outside any physical range")


def shear_curve_of(soil: SoilParameters) -> tuple[traction.ShearCurve, float]:
    """The soil's shear curve tau(tau_max, j) and its displacement scale (K for eq. 10, K_w for eq. 21), m."""
    if soil.shear_curve == "hump":
        kr, kw = soil.residual_ratio_kr, soil.peak_displacement_kw_m
        assert kr is not None and kw is not None  # SoilParameters requires both for the hump curve

        def hump(strength: traction.Array, j: traction.Array) -> traction.Array:
            return np.asarray(relations.hump_shear_pa(strength, j, kr, kw), dtype=float)

        return hump, kw
    k = soil.shear_modulus_k_m

    def janosi_hanamoto(strength: traction.Array, j: traction.Array) -> traction.Array:
        return strength * -np.expm1(-j / k)

    return janosi_hanamoto, k


def _tractive_effort_n(case: TrackCase, soil: SoilParameters, pressure: float, slip: float) -> float:
    phi = math.radians(soil.friction_angle_deg)
    curve, scale_m = shear_curve_of(soil)
    return traction.tractive_effort_curve_n(
        case.width_m, case.contact_length_m, slip, soil.cohesion_pa, phi, pressure, curve, scale_m
    )


def _closed_form_n(case: TrackCase, soil: SoilParameters, pressure: float) -> float | None:
    """Wong's closed form beside the integral; None for the hump curve, which it does not cover."""
    if soil.shear_curve != "janosi_hanamoto":
        return None
    area_m2 = case.width_m * case.contact_length_m
    load_n = pressure * area_m2  # includes the (tiny) damping term so that p = W / A holds
    phi = math.radians(soil.friction_angle_deg)
    return float(
        traction.tractive_effort_closed_form_n(
            area_m2, load_n, soil.cohesion_pa, phi, case.slip, case.contact_length_m, soil.shear_modulus_k_m
        )
    )


def _grouser_results(
    case: TrackCase, soil: SoilParameters, pressure: float, load_n: float
) -> tuple[dict[str, Any], list[str]]:
    """Terzaghi grouser force (eq. 15-16), bulldozing limit (eq. 17) and side-wall thrust (eq. 19)."""
    height = case.grouser_height_m
    if height is None:
        return {}, []
    phi = math.radians(soil.friction_angle_deg)
    notes: list[str] = []
    unit_weight = case.soil_unit_weight_n_m3
    if unit_weight is None:
        unit_weight = 0.0
        notes.append("soil_unit_weight_n_m3 not given: the weight term gamma h^2 N_phi / 2 of eq. 16 is left out")
    # Why q = p0: the soil in front of a grouser is loaded by the track's base pressure (Wong's surcharge).
    notes.append("grouser force uses the track pressure p0 as Terzaghi's surcharge q")
    limit = float(grousers.bulldozing_length_limit_m(height, phi))
    results: dict[str, Any] = {
        "grouser_force_per_width_n_per_m": float(
            grousers.grouser_force_per_width_n_per_m(height, unit_weight, pressure, soil.cohesion_pa, phi)
        ),
        "bulldozing_length_limit_m": limit,
        # Side walls of the sheared soil block run along the whole contact on both sides (l_g = l).
        "side_wall_thrust_n": float(
            grousers.side_wall_thrust_n(case.contact_length_m, height, case.width_m, load_n, soil.cohesion_pa, phi)
        ),
    }
    if case.grouser_spacing_m is not None:
        results["grousers_bulldoze"] = bool(grousers.grousers_bulldoze(limit, case.grouser_spacing_m))
    return results, notes


def track_performance(case: TrackCase) -> TrackPerformance:
    """Pressure, sinkage, compaction resistance, tractive effort and drawbar pull of one flat track."""
    with np.errstate(all="ignore"):  # overflow is caught by _require_finite and reported by key
        return _track_performance(case)


def _track_performance(case: TrackCase) -> TrackPerformance:
    soil = case.soil
    pressure, sinkage = _pressure_and_sinkage(case, soil)
    area_m2 = case.width_m * case.contact_length_m
    phi = math.radians(soil.friction_angle_deg)
    resistance = float(relations.compaction_resistance_n(sinkage, case.width_m, soil.n, soil.kc, soil.kphi))
    effort = _tractive_effort_n(case, soil, pressure, case.slip)
    strength = float(relations.shear_strength_pa(pressure, soil.cohesion_pa, phi))
    j_rear = case.slip * case.contact_length_m  # eq. 8 on a flat contact: l = x_p, so j = i l
    drawbar = float(relations.drawbar_pull_n(effort, resistance))
    grouser, notes = _grouser_results(case, soil, pressure, case_load_n(case))
    result = TrackPerformance(
        load_n=case_load_n(case),
        pressure_pa=pressure,
        sinkage_m=sinkage,
        compaction_resistance_n=resistance,
        shear_strength_pa=strength,
        max_tractive_effort_n=area_m2 * strength,
        tractive_effort_n=effort,
        tractive_effort_closed_form_n=_closed_form_n(case, soil, pressure),
        drawbar_pull_n=drawbar,
        shear_displacement_max_m=j_rear,
        shear_stress_rear_pa=float(shear_curve_of(soil)[0](np.array([strength]), np.array([j_rear]))[0]),
        mobile=drawbar >= 0.0,
        notes=notes,
        **grouser,
    )
    _require_finite(result.model_dump())
    return result


def slip_curve(case: CurveCase) -> SlipCurve:
    """Tractive effort (eq. 13, numerical) and drawbar pull (eq. 14) at ``slip_points`` slips from 0 to 1."""
    with np.errstate(all="ignore"):  # overflow is caught by _require_finite and reported by key
        return _slip_curve(case)


def _slip_curve(case: CurveCase) -> SlipCurve:
    soil = case.soil
    pressure, sinkage = _pressure_and_sinkage(case, soil)
    resistance = float(relations.compaction_resistance_n(sinkage, case.width_m, soil.n, soil.kc, soil.kphi))
    slips = np.linspace(0.0, 1.0, case.slip_points)
    efforts = [_tractive_effort_n(case, soil, pressure, float(slip)) for slip in slips]
    strength = float(relations.shear_strength_pa(pressure, soil.cohesion_pa, math.radians(soil.friction_angle_deg)))
    curve = SlipCurve(
        slip=[float(s) for s in slips],
        tractive_effort_n=efforts,
        drawbar_pull_n=[effort - resistance for effort in efforts],
        compaction_resistance_n=resistance,
        max_tractive_effort_n=strength * case.width_m * case.contact_length_m,
        sinkage_m=sinkage,
        pressure_pa=pressure,
    )
    _require_finite(curve.model_dump())
    return curve
