"""Thesis Attachment 1 (the worked tractive-effort example) recomputed from its own equations, and audited.

Data of the attachment only: 200 kg on the track, track 0.4 m x 2 m, grousers 3 cm high and 2 cm wide, Swedish
snow (n 1.44, kc 10.55 kN/m^(n+1), kphi 66.08 kN/m^(n+2), c 6 kPa, phi 20.7 deg, K 3 mm, damping 0.001 at
Vz 0.001 m/s), 40 km/h indicated, 39.5 km/h by GPS, sprocket radius 90 mm in the text and 92 mm in "eq. 3".
The attachment numbers its equations 1-9; they are thesis eqs. 5, 6, 7, 8, 9, 10, 11, (12), 13. SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from telasto.terra import grousers, relations, traction

MASS_KG = 200.0
WIDTH_M = 0.4
LENGTH_M = 2.0
GROUSER_HEIGHT_M = 0.03
N, KC, KPHI = 1.44, 10550.0, 66080.0
COHESION_PA, FRICTION_DEG, K_M = 6000.0, 20.7, 0.003
DAMPING, VZ_TABLE_M_S, VZ_FORMULA_M_S = 0.001, 0.001, 0.01
INDICATED_KMH, GPS_KMH = 40.0, 39.5
SPROCKET_RADIUS_EQ_M, SPROCKET_RADIUS_TEXT_M = 0.092, 0.090


@dataclass(frozen=True)
class AuditLine:
    """One row of the attachment: printed figure, its printed expression evaluated, the right figure."""

    quantity: str
    thesis_equation: str
    printed: str
    printed_value: float | None
    printed_expression_value: float | None
    correct_value: float
    unit: str
    finding: str


def _slip() -> float:
    """Eq. 7 with alpha = 0: i = 1 - V / (r omega); omega from the indicated speed and the same radius."""
    omega = INDICATED_KMH / 3.6 / SPROCKET_RADIUS_EQ_M
    return float(relations.slip_from_speeds(SPROCKET_RADIUS_EQ_M, omega, GPS_KMH / 3.6))


def _pressure_lines(pressure: float, sinkage: float) -> list[AuditLine]:
    weight = MASS_KG * relations.G_M_S2
    return [
        AuditLine(
            "p0",
            "eq. 5 (att. 'Eq. 1')",
            "9,81 m/s^2 * 200 kg / (0,4 m * 2 m) + 0,001 * 0,01 m/s = 2452,5 Pa",
            2452.5,
            weight / (WIDTH_M * LENGTH_M) + DAMPING * VZ_FORMULA_M_S,
            pressure,
            "Pa",
            "Right to the printed precision. The formula uses Vz = 0.01 m/s where the parameter table says "
            "0.001 m/s; either way the damping term adds 1e-5 or 1e-6 Pa, so 2452.5 Pa is the static "
            "load only. The damping coefficient's unit is not given (read as Pa s/m).",
        ),
        AuditLine(
            "z",
            "eq. 6 inverted (att. 'Eq. 2')",
            "[2452,5 Pa / (10550 N/m^2,44 / 0,4 m + 66080 N/m^3,44)]^(1/1,44) = 0,080414",
            0.080414,
            (2452.5 / (KC / WIDTH_M + KPHI)) ** (1.0 / N),
            sinkage,
            "m",
            "Right, in metres (80.4 mm): kc and kphi were correctly turned from kN to N. The unit cell of "
            "the attachment is unreadable in the text; the sinkage is more than twice the 30 mm grouser "
            "height, so the whole track, not only the grousers, runs below the snow surface.",
        ),
    ]


def _slip_lines(slip: float) -> list[AuditLine]:
    return [
        AuditLine(
            "i",
            "eq. 7 (att. 'Eq. 3')",
            "(0,5 km/h / 3.6) / (0.092 m * 40 km/h / 3,6 / 0.092 m) = 1,25 %",
            0.0125,
            (0.5 / 3.6) / (SPROCKET_RADIUS_EQ_M * INDICATED_KMH / 3.6 / SPROCKET_RADIUS_EQ_M),
            slip,
            "-",
            "Right: i = 1 - 39.5/40 = 0.0125. The radius cancels because the same 92 mm converts the "
            "indicated speed to omega and back; the 90 mm of the text plays no part (the thesis sled has "
            "92 mm, sec. 6 eq. 22). Were omega measured and r really 90 mm, r omega = 39.13 km/h < 39.5 km/h "
            "and the slip would be negative (-0.94 %), impossible for a driving track.",
        ),
        AuditLine(
            "j",
            "eq. 8 (att. 'Eq. 4')",
            "2 m - (1 - 0,0125) * 2 m = 0,025",
            0.025,
            LENGTH_M - (1.0 - 0.0125) * LENGTH_M,
            slip * LENGTH_M,
            "m",
            "Right: j = i l = 0.025 m at the rear of the contact (x = l); but the next line does not use it.",
        ),
    ]


def _shear_lines(slip: float, pressure: float) -> list[AuditLine]:
    phi = math.radians(FRICTION_DEG)
    strength = float(relations.shear_strength_pa(pressure, COHESION_PA, phi))
    j_rear = slip * LENGTH_M
    return [
        AuditLine(
            "tau_max",
            "eq. 9 (att. 'Eq. 5')",
            "6 000 Pa + 2452,5 Pa * tan20,7 = 6926,72 Pa",
            6926.72,
            6000.0 + 2452.5 * math.tan(phi),
            strength,
            "Pa",
            "Right.",
        ),
        AuditLine(
            "tau",
            "eq. 10 (att. 'Eq. 6')",
            "6926,72 Pa * (1 - e^(-0,0125 m / 0,003 m)) = 6819,33 Pa",
            6819.33,
            6926.72 * (1.0 - math.exp(-0.0125 / 0.003)),
            float(relations.janosi_hanamoto_shear_pa(pressure, j_rear, COHESION_PA, phi, K_M)),
            "Pa",
            "Wrong input: the exponent uses the slip 0.0125 as if it were a displacement in metres. With "
            "its own j = 0.025 m the shear stress at the rear is 6925.06 Pa.",
        ),
    ]


def _force_lines(slip: float, pressure: float, sinkage: float) -> list[AuditLine]:
    phi = math.radians(FRICTION_DEG)
    area_m2 = WIDTH_M * LENGTH_M
    resistance = float(relations.compaction_resistance_n(sinkage, WIDTH_M, N, KC, KPHI))
    effort = traction.tractive_effort_numerical_n(WIDTH_M, LENGTH_M, slip, COHESION_PA, phi, K_M, pressure)
    return [
        AuditLine(
            "R_t",
            "eq. 11 (att. 'Eq. 7')",
            "0,4 m * 1962 * 2 m = 1962",
            1962.0,
            0.4 * 1962.0 * 2.0,
            resistance,
            "N",
            "Wrong twice: the product printed is 1569.6, not 1962, and it multiplies the weight (N) by the "
            "area (m^2), which is not a force. Eq. 11 for a flat contact (alpha = 0) gives 0; the motion "
            "resistance of a flat track comes from making its rut, b (kc/b + kphi) z^(n+1)/(n+1) = 32.3 N "
            "(1.6 % of the weight, not 100 %).",
        ),
        AuditLine(
            "F",
            "eq. 13 (att. 'Eq. 9')",
            "0,4 m * 6819,33 Pa * 2 m = 2727,73 N",
            2727.73,
            0.4 * 6819.33 * 2.0,
            effort,
            "N",
            "Wrong twice: the printed product is 5455.46 N (2727.73 is 0.4 m * 6819.33 Pa, the 2 m dropped), "
            "and the shear stress of the rear point is applied to the whole contact, whereas j grows from 0 "
            "at the front. Eq. 13 integrated (j = i x) gives 4876.57 N, the same as Wong's closed form "
            f"A tau_max [1 - K/(i l)(1 - e^(-i l/K))]; at full shear {area_m2 * 6926.72:.1f} N.",
        ),
        AuditLine(
            "F_d",
            "eq. 14",
            "(not computed in the attachment)",
            None,
            None,
            float(relations.drawbar_pull_n(effort, resistance)),
            "N",
            "Drawbar pull F - R_t with the corrected figures (no belly contact, eq. 12 = 0).",
        ),
    ]


def _grouser_lines(pressure: float) -> list[AuditLine]:
    phi = math.radians(FRICTION_DEG)
    weight = MASS_KG * relations.G_M_S2
    return [
        AuditLine(
            "l_s",
            "eq. 17",
            "(grousers ignored in the attachment)",
            None,
            None,
            float(grousers.bulldozing_length_limit_m(GROUSER_HEIGHT_M, phi)),
            "m",
            "Bulldozing limit of the 30 mm grousers. Whether they bulldoze cannot be decided: the "
            "attachment gives no grouser spacing.",
        ),
        AuditLine(
            "F_p / b",
            "eq. 15-16",
            "(grousers ignored in the attachment)",
            None,
            None,
            float(grousers.grouser_force_per_width_n_per_m(GROUSER_HEIGHT_M, 0.0, pressure, COHESION_PA, phi)),
            "N/m",
            "Terzaghi force of one grouser per metre of width, with q = p0 and WITHOUT the weight term: "
            "the attachment gives no unit weight of the snow.",
        ),
        AuditLine(
            "H_side",
            "eq. 19",
            "(grousers ignored in the attachment)",
            None,
            None,
            float(grousers.side_wall_thrust_n(LENGTH_M, GROUSER_HEIGHT_M, WIDTH_M, weight, COHESION_PA, phi)),
            "N",
            "Grouser side-wall thrust over the 2 m contact at full shear (2 l h c + W tan phi 0.64 "
            "(h/b) arccot(h/b)); the attachment leaves it out.",
        ),
    ]


def audit_attachment1() -> list[AuditLine]:
    """Every line of Attachment 1 with the printed figure and the figure its own equations give."""
    slip = _slip()
    pressure = float(
        relations.normal_pressure_pa(MASS_KG * relations.G_M_S2, WIDTH_M * LENGTH_M, DAMPING, VZ_TABLE_M_S)
    )
    sinkage = float(relations.bekker_sinkage_m(pressure, WIDTH_M, N, KC, KPHI))
    return (
        _pressure_lines(pressure, sinkage)
        + _slip_lines(slip)
        + _shear_lines(slip, pressure)
        + _force_lines(slip, pressure, sinkage)
        + _grouser_lines(pressure)
    )
