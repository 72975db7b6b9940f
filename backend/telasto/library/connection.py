"""Convert the raw segment-connection table (thesis Table 1, as stored in a track template) to SI values.

The table's numbers have no printed units; the template's ``segment_connection.units`` says how they are read.
This is the one place that turns them into ``telasto.sim_contract.rig.SegmentConnection`` (N, m, rad, for ONE full
connection: the measured half-belt values times ``half_belt_factor``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from telasto.library.specs.templates import ConnectionTable
from telasto.sim_contract.rig import SegmentConnection

FORCE_N = {"kN": 1000.0, "N": 1.0}
LENGTH_M = {"mm": 1e-3, "m": 1.0}
MOMENT_NM = {"kN*mm": 1.0, "N*m": 1.0}
ANGLE_RAD = {"rad": 1.0, "deg": math.pi / 180.0}


def longitudinal_poly_n(table: ConnectionTable) -> tuple[float, ...]:
    """k1..k5 in N/m^i of F(u) = sum k_i u^i for u in m; the fit's constant p0 is dropped so that F(0) = 0."""
    row = table.row("X", table.use.longitudinal)
    force = FORCE_N[table.units.force] * table.units.half_belt_factor
    length = LENGTH_M[table.units.deformation]
    return tuple(force * p / length**i for i, p in enumerate(row.p) if i >= 1)


def segment_connection(table: ConnectionTable, parameters: Mapping[str, float] | None = None) -> SegmentConnection:
    """The SI connection model of the rows chosen in ``table.use`` and the track's rubber ``parameters``
    (``shear_stiffness_n_per_m``, else the X value as thesis 4.1 suggests; the loss-factor parameters of the
    hysteretic loss model)."""
    parameters = parameters or {}
    units = table.units
    factor = units.half_belt_factor
    x_row = table.row("X", table.use.longitudinal)
    yy_row = table.row("YY", table.use.bending)
    poly = longitudinal_poly_n(table)
    # c1 reads as force per deformation rate in the same units; a negative fit value is used by magnitude
    longitudinal_damping = abs(x_row.c1) * FORCE_N[units.force] / LENGTH_M[units.deformation] * factor
    moment = MOMENT_NM[units.moment] * factor
    angle = ANGLE_RAD[units.angle]
    return SegmentConnection(
        longitudinal_poly_n=poly,
        longitudinal_damping_ns_per_m=longitudinal_damping,
        shear_stiffness_n_per_m=parameters.get("shear_stiffness_n_per_m", poly[0]),
        shear_damping_ns_per_m=longitudinal_damping,
        bending_poly_nm=(moment * yy_row.p[1] / angle,),
        bending_damping_nms_per_rad=abs(yy_row.c1) * moment / angle,
        longitudinal_valid_stretch_m=units.valid_stretch_mm / 1000.0,
        **_loss_fields(table, parameters),
    )


def _loss_fields(table: ConnectionTable, parameters: Mapping[str, float]) -> dict[str, Any]:
    """The hysteretic loss model's fields: loss factor, band and the frequency the stiffness rows were measured
    at (the longitudinal row's); nothing for the viscous model."""
    if table.use.loss_model != "hysteretic":
        return {}
    return {
        "loss_model": "hysteretic",
        "loss_factor": parameters["loss_factor"],
        "loss_band_hz": (parameters["loss_band_low_hz"], parameters["loss_band_high_hz"]),
        "reference_frequency_hz": float(table.use.longitudinal),
    }
