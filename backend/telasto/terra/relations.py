"""Terramechanics relations of thesis chapter 3 (track-terrain interaction), each in SI units.

Every function works on floats and, where natural, on numpy arrays (element-wise), so that a future soft-snow
simulation can call it per track segment. Sources: thesis = "Evaluation of a snowmobile track motion
resistances with multibody dynamics simulation" (Oulu 2022) equation numbers; Wong = J.Y. Wong, Theory of
Ground Vehicles, 4th ed. (2008), pages as cited by the thesis; MSC 2020d = Adams ATV toolkit documentation,
soft soil.

Lengths are along the contact from its front (where shearing starts), x rearward as in `telasto.frames`.
Pressures and stresses in Pa, forces in N, angles in rad unless the name ends in ``_deg``.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

# A float, or a numpy array of them for element-wise (per-segment) use.
FloatOrArray = float | npt.NDArray[np.float64]
G_M_S2 = 9.81  # standard gravity as used by the thesis (Attachment 1)


def normal_pressure_pa(
    load_n: FloatOrArray,
    area_m2: FloatOrArray,
    damping_pa_s_m: float = 0.0,
    vertical_speed_m_s: FloatOrArray | float = 0.0,
) -> FloatOrArray:
    """Normal pressure under a track (segment) as a uniform strip load plus soil damping.

    Thesis eq. (5); Wong p. 91 (uniform strip load), MSC 2015e s8-8 (damping term): p0 = F/A + c * Vz.
    ``damping_pa_s_m`` is c in Pa s/m, ``vertical_speed_m_s`` is Vz (positive into the soil).
    """
    return load_n / area_m2 + damping_pa_s_m * vertical_speed_m_s


def bekker_modulus(kc: float, kphi: float, width_m: FloatOrArray) -> FloatOrArray:
    """The Bekker sinkage modulus kc/b + kphi in N/m^(n+2); ``kc`` in N/m^(n+1), ``kphi`` in N/m^(n+2)."""
    return kc / width_m + kphi


def bekker_pressure_pa(
    sinkage_m: FloatOrArray, width_m: FloatOrArray, n: float, kc: float, kphi: float
) -> FloatOrArray:
    """Bekker pressure-sinkage p = (kc/b + kphi) z^n (thesis eq. 6; Wong p. 127).

    ``width_m`` is b, the smaller dimension of the contact; ``sinkage_m`` is z >= 0.
    """
    return bekker_modulus(kc, kphi, width_m) * np.power(sinkage_m, n)


def bekker_sinkage_m(
    pressure_pa: FloatOrArray, width_m: FloatOrArray, n: float, kc: float, kphi: float
) -> FloatOrArray:
    """Sinkage from pressure, the inverse of eq. (6): z = (p / (kc/b + kphi))^(1/n).

    Raises ValueError when kc/b + kphi <= 0: such a soil gives no bearing at that width (no finite sinkage).
    """
    modulus = np.asarray(bekker_modulus(kc, kphi, width_m), dtype=float)
    if np.any(modulus <= 0.0):
        raise ValueError(f"kc/b + kphi = {float(np.min(modulus)):.6g} N/m^(n+2) <= 0: the soil carries no load")
    return np.power(np.asarray(pressure_pa, dtype=float) / modulus, 1.0 / n)


def compaction_resistance_n(
    sinkage_m: FloatOrArray, width_m: FloatOrArray, n: float, kc: float, kphi: float
) -> FloatOrArray:
    """Motion resistance of one track making a rut of depth z: R_c = b (kc/b + kphi) z^(n+1) / (n+1).

    The work per unit travel of pressing the soil to sinkage z (integral of eq. 6 over z, times b);
    Bekker's track compaction resistance, Wong 4th ed. sec. 2.5 (thesis p. 147 "Bekker's method").
    """
    modulus = bekker_modulus(kc, kphi, width_m)
    return width_m * modulus * np.power(sinkage_m, n + 1.0) / (n + 1.0)


def slip_from_speeds(
    sprocket_radius_m: FloatOrArray, sprocket_speed_rad_s: FloatOrArray, ground_speed_m_s: FloatOrArray
) -> FloatOrArray:
    """Track slip i = 1 - V / (r omega) (thesis eq. 7 with alpha = 0, Attachment 1 "eq. 3"; Wong p. 160).

    Positive when the track runs faster than the ground (driving). Raises ValueError for r omega <= 0.
    """
    theoretical_m_s = np.asarray(sprocket_radius_m * sprocket_speed_rad_s, dtype=float)
    if np.any(theoretical_m_s <= 0.0):
        raise ValueError("sprocket_radius_m * sprocket_speed_rad_s must be > 0")
    return 1.0 - ground_speed_m_s / theoretical_m_s


def slip_velocity_m_s(
    sprocket_radius_m: FloatOrArray,
    sprocket_speed_rad_s: FloatOrArray,
    slip: FloatOrArray,
    angle_rad: FloatOrArray | float = 0.0,
) -> FloatOrArray:
    """Slip velocity of a track point: V_j = r omega [1 - (1 - i) cos alpha] (thesis eq. 7; Wong p. 160)."""
    return sprocket_radius_m * sprocket_speed_rad_s * (1.0 - (1.0 - slip) * np.cos(angle_rad))  # type: ignore


def shear_displacement_m(
    distance_along_m: FloatOrArray, horizontal_distance_m: FloatOrArray, slip: FloatOrArray
) -> FloatOrArray:
    """Shear displacement j = l - (1 - i) x_p (thesis eq. 8; Wong p. 161).

    ``distance_along_m`` is l, measured along the track from where shearing starts;
    ``horizontal_distance_m`` is x_p, its horizontal projection. For a flat contact l = x_p and j = i x.
    """
    return distance_along_m - (1.0 - slip) * horizontal_distance_m


def shear_strength_pa(pressure_pa: FloatOrArray, cohesion_pa: float, friction_angle_rad: float) -> FloatOrArray:
    """Mohr-Coulomb shear strength tau_max = c + p tan(phi) (thesis eq. 9; Wong p. 97)."""
    return cohesion_pa + pressure_pa * np.tan(friction_angle_rad)


def janosi_hanamoto_shear_pa(
    pressure_pa: FloatOrArray,
    shear_displacement: FloatOrArray,
    cohesion_pa: float,
    friction_angle_rad: float,
    shear_modulus_k_m: float,
) -> FloatOrArray:
    """Shear stress tau = (c + p tan phi)(1 - exp(-j/K)) (thesis eq. 10; Wong p. 141; Adams shear type 1).

    ``shear_displacement`` is j in m (not the slip), ``shear_modulus_k_m`` is K in m (> 0).
    """
    strength = shear_strength_pa(pressure_pa, cohesion_pa, friction_angle_rad)
    return strength * -np.expm1(-shear_displacement / shear_modulus_k_m)  # type: ignore


def hump_shear_pa(
    shear_strength: FloatOrArray,
    shear_displacement: FloatOrArray,
    residual_ratio_kr: float,
    peak_displacement_kw_m: float,
) -> FloatOrArray:
    """Shear curve with a peak (frozen snow), thesis eq. (21), Adams ATV shear type 3 (MSC 2020d).

    tau = tau_max K_r [1 + (1/(K_r (1 - 1/e)) - 1) exp(1 - j/K_w)] [1 - exp(-j/K_w)].
    It passes through tau_max at j = K_w and falls towards K_r tau_max as j grows; its true maximum lies
    slightly off K_w (1.0065 tau_max at 0.88 K_w for K_r = 0.5), so K_w is the peak only approximately.
    Wong 4th ed. sec. 2.4, the "hump" shear curve (page not checked here).
    """
    j_over_kw = np.asarray(shear_displacement, dtype=float) / peak_displacement_kw_m
    hump = 1.0 + (1.0 / (residual_ratio_kr * (1.0 - np.exp(-1.0))) - 1.0) * np.exp(1.0 - j_over_kw)
    return shear_strength * residual_ratio_kr * hump * -np.expm1(-j_over_kw)


def motion_resistance_profile_n(
    width_m: float, lengths_m: npt.ArrayLike, pressures_pa: npt.ArrayLike, angles_rad: npt.ArrayLike
) -> float:
    """External motion resistance R_t = b * integral of p sin(alpha) dl (thesis eq. 11; Wong p. 163).

    Samples of p and alpha at positions ``lengths_m`` along the contact, integrated by the trapezoidal rule.
    A flat contact (alpha = 0) gives 0: use `compaction_resistance_n` for the rut of a flat track.
    """
    integrand = np.asarray(pressures_pa, dtype=float) * np.sin(np.asarray(angles_rad, dtype=float))
    return float(width_m * np.trapezoid(integrand, np.asarray(lengths_m, dtype=float)))


def belly_drag_n(
    belly_width_m: FloatOrArray,
    belly_length_m: FloatOrArray,
    belly_pressure_pa: FloatOrArray,
    belly_shear_pa: FloatOrArray,
    belly_angle_rad: FloatOrArray | float,
) -> FloatOrArray:
    """Belly (skid plate) drag for uniform p_b, tau_b and angle alpha_b (thesis eq. 12; Wong p. 163).

    R_be = b_b [l_b p_b sin(alpha_b) + l_b tau_b cos(alpha_b)].
    """
    along = belly_pressure_pa * np.sin(belly_angle_rad) + belly_shear_pa * np.cos(belly_angle_rad)
    return belly_width_m * belly_length_m * along


def belly_drag_profile_n(
    belly_width_m: float,
    lengths_m: npt.ArrayLike,
    pressures_pa: npt.ArrayLike,
    shears_pa: npt.ArrayLike,
    angles_rad: npt.ArrayLike,
) -> float:
    """Belly drag from samples: b_b [int p_b sin(alpha_b) dl + int tau_b cos(alpha_b) dl] (thesis eq. 12).

    Trapezoidal rule over ``lengths_m``; equals `belly_drag_n` for uniform samples.
    """
    angles = np.asarray(angles_rad, dtype=float)
    along = np.asarray(pressures_pa, dtype=float) * np.sin(angles) + np.asarray(shears_pa, dtype=float) * np.cos(angles)
    return float(belly_width_m * np.trapezoid(along, np.asarray(lengths_m, dtype=float)))


def drawbar_pull_n(
    tractive_effort: FloatOrArray, motion_resistance: FloatOrArray, belly_drag: FloatOrArray | float = 0.0
) -> FloatOrArray:
    """Drawbar pull F_d = F - R_t - R_be (thesis eq. 14; Wong p. 164)."""
    return tractive_effort - motion_resistance - belly_drag
