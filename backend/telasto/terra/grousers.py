"""Grouser relations of thesis sec. 3.2 (Terzaghi passive pressure, bulldozing, side walls), SI units.

Depth z is measured down from the soil surface in front of the grouser; forces per unit grouser width in N/m.
"""

from __future__ import annotations

import numpy as np

from telasto.terra.relations import FloatOrArray


def flow_value(friction_angle_rad: FloatOrArray) -> FloatOrArray:
    """Terzaghi's flow value N_phi = tan^2(45 deg + phi/2) (eq. 15; Wong p. 104)."""
    return np.tan(np.pi / 4.0 + friction_angle_rad / 2.0) ** 2


def passive_pressure_pa(
    depth_m: FloatOrArray,
    unit_weight_n_m3: float,
    surcharge_pa: float,
    cohesion_pa: float,
    friction_angle_rad: float,
) -> FloatOrArray:
    """Passive earth pressure sigma_p = gamma z N_phi + q N_phi + 2 c sqrt(N_phi) (eq. 15; Wong p. 104).

    ``unit_weight_n_m3`` is gamma_s (N/m^3), ``surcharge_pa`` is q, the pressure on the soil surface.
    """
    n_phi = flow_value(friction_angle_rad)
    return unit_weight_n_m3 * depth_m * n_phi + surcharge_pa * n_phi + 2.0 * cohesion_pa * np.sqrt(n_phi)


def grouser_force_per_width_n_per_m(
    grouser_depth_m: FloatOrArray,
    unit_weight_n_m3: float,
    surcharge_pa: float,
    cohesion_pa: float,
    friction_angle_rad: float,
) -> FloatOrArray:
    """F_p = integral of sigma_p dz over 0..h_b (thesis eq. 16; Wong p. 105), per unit grouser width.

    = gamma h^2 N_phi / 2 + q h N_phi + 2 c h sqrt(N_phi).
    """
    h = grouser_depth_m
    n_phi = flow_value(friction_angle_rad)
    return 0.5 * unit_weight_n_m3 * h * h * n_phi + surcharge_pa * h * n_phi + 2.0 * cohesion_pa * h * np.sqrt(n_phi)


def bulldozing_length_limit_m(grouser_depth_m: FloatOrArray, friction_angle_rad: float) -> FloatOrArray:
    """l_s = h_b / tan(45 deg - phi/2) (thesis eq. 17; MSC 2020d): the Rankine passive zone length ahead."""
    return grouser_depth_m / np.tan(np.pi / 4.0 - friction_angle_rad / 2.0)


def grousers_bulldoze(bulldozing_length_m: FloatOrArray, grouser_spacing_m: FloatOrArray) -> FloatOrArray:
    """True where each grouser pushes its own passive wedge, i.e. spacing > l_s.

    Why this direction: l_s is the length of the passive zone in front of a grouser; when the next
    grouser stands inside it (spacing <= l_s) the soil between them is trapped and moves with the track
    (thesis Fig. 8), so the track shears along its grouser tips (eq. 18) instead. The thesis text states
    the inequality both ways; this follows its physical description ("bulldozing happens when the distance
    between the grousers is so large").
    """
    return np.greater(grouser_spacing_m, bulldozing_length_m)


def trapped_soil_traction_n(
    shoe_area_m2: FloatOrArray,
    tip_shear_pa: FloatOrArray,
    soil_shear_pa: FloatOrArray,
    tip_area_ratio: FloatOrArray,
) -> FloatOrArray:
    """F_long = A_shoe (tau_ext gr + tau_int (1 - gr)) when no bulldozing occurs (thesis eq. 18; MSC 2020d).

    ``tip_shear_pa`` is tau_ext (grouser tip on soil), ``soil_shear_pa`` tau_int (moving soil on undisturbed
    soil), ``tip_area_ratio`` gr = grouser tip area / segment area, in 0..1.
    """
    return shoe_area_m2 * (tip_shear_pa * tip_area_ratio + soil_shear_pa * (1.0 - tip_area_ratio))


def side_wall_thrust_n(
    grouser_length_m: FloatOrArray,
    grouser_depth_m: FloatOrArray,
    segment_width_m: FloatOrArray,
    vertical_load_n: FloatOrArray,
    cohesion_pa: float,
    friction_angle_rad: float,
) -> FloatOrArray:
    """H_side = 2 l_g h c + W tan(phi) (0.64 (h/b) arccot(h/b)) (thesis eq. 19; MSC 2020d; Bekker via Wong).

    arccot(h/b) is taken as atan(b/h) in (0, pi/2) for h, b > 0.
    """
    ratio = grouser_depth_m / segment_width_m
    return 2.0 * grouser_length_m * grouser_depth_m * cohesion_pa + vertical_load_n * np.tan(
        friction_angle_rad
    ) * 0.64 * ratio * np.arctan(1.0 / ratio)
