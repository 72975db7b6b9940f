"""Input and output models of the track performance calculation (JSON keys in SI, units in the names).

Shared by the CLI (`telasto terra track --json`) and the REST API (`POST /api/terra/track`): both accept
and return the same JSON. The soil's own parameters and the input error live in ``telasto.terra.soil``.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from telasto.terra.soil import NonNegative, Number, Positive, SoilParameters, TerraInputError
from telasto.terra.soils import resolve_soil


class TrackCase(BaseModel):
    """One track on one snow at one slip. Give the load as ``load_n`` or ``mass_kg`` (g = 9.81 m/s^2)."""

    model_config = ConfigDict(extra="forbid")

    width_m: Positive
    contact_length_m: Positive
    load_n: Positive | None = None
    mass_kg: Positive | None = None
    slip: Annotated[float, Field(strict=True, ge=0.0, le=1.0, allow_inf_nan=False)] = Field(
        description="track slip i, 0..1"
    )
    soil: SoilParameters = Field(description="soil parameters, or the name of a library soil")
    grouser_height_m: Positive | None = None
    grouser_spacing_m: Positive | None = None
    soil_unit_weight_n_m3: NonNegative | None = None
    vertical_speed_m_s: Number = Field(default=0.0, description="Vz of eq. 5, m/s, positive into the snow")
    max_sinkage_m: Positive | None = Field(
        default=None,
        description="snow depth or belly clearance: a deeper sinkage means the snow cannot carry",
    )

    @field_validator("soil", mode="before")
    @classmethod
    def _library_soil(cls, value: object) -> object:
        if isinstance(value, str):
            try:
                return resolve_soil(value)
            except TerraInputError as exc:
                raise ValueError(exc.reason) from exc
        return value

    @model_validator(mode="after")
    def _one_load(self) -> TrackCase:
        if (self.load_n is None) == (self.mass_kg is None):
            raise ValueError("give exactly one of load_n (N) or mass_kg (kg)")
        return self


class CurveCase(TrackCase):
    """A slip sweep: ``slip`` is optional here; ``slip_points`` evenly spaced slips from 0 to 1."""

    slip: Annotated[float, Field(strict=True, ge=0.0, le=1.0, allow_inf_nan=False)] = 0.0
    slip_points: Annotated[int, Field(strict=True, ge=2, le=1001)] = 21


class TrackPerformance(BaseModel):
    """Result of `telasto.terra.performance.track_performance`; all SI, flat contact."""

    load_n: float
    pressure_pa: float
    sinkage_m: float
    compaction_resistance_n: float
    shear_strength_pa: float
    max_tractive_effort_n: float = Field(description="A c + W tan phi: full shear strength over the area")
    tractive_effort_n: float = Field(description="eq. 13 integrated numerically")
    tractive_effort_closed_form_n: float | None = Field(
        description="Wong's closed form for uniform pressure (Janosi-Hanamoto shear only, else null)"
    )
    drawbar_pull_n: float
    shear_displacement_max_m: float = Field(description="j = i l at the rear of the contact")
    shear_stress_rear_pa: float
    mobile: bool = Field(description="drawbar pull >= 0")
    grouser_force_per_width_n_per_m: float | None = None
    bulldozing_length_limit_m: float | None = None
    grousers_bulldoze: bool | None = None
    side_wall_thrust_n: float | None = None
    notes: list[str] = Field(default_factory=list)


class SlipCurve(BaseModel):
    """Tractive effort and drawbar pull over slip (same flat-contact model as `TrackPerformance`)."""

    slip: list[float]
    tractive_effort_n: list[float]
    drawbar_pull_n: list[float]
    compaction_resistance_n: float
    max_tractive_effort_n: float
    sinkage_m: float
    pressure_pa: float


def describe_validation_error(exc: ValidationError) -> str:
    """One line per problem, each naming the key path (e.g. ``soil.n``) and the reason."""
    problems = []
    for error in exc.errors():
        path = ".".join(str(part) for part in error["loc"] if part != "body") or "case"
        problems.append(f"{path}: {error['msg'].removeprefix('Value error, ')}")
    return "; ".join(dict.fromkeys(problems))
