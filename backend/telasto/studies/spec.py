"""The study spec: a base assembly revision, variants (explicit or a grid) and a list of speeds.

A study file (``examples/studies/*.yaml``) and ``POST /api/studies`` carry the same shape. Changes are
addressed as ``subsystem.parameter`` where ``subsystem`` is the subsystem's role in the assembly (or its name)
and ``parameter`` one of its template's declared parameters, a hardpoint (``hardpoints.NAME``) or a material
reference (a parameter whose declared kind is ``material``).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field, FiniteFloat, field_validator, model_validator

from telasto.library.specs.common import MAX_DB_INT, RevisionNumber, require_finite_values

DEFAULT_MAX_JOBS = 500
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.+=-]{0,119}$"

# Finite only: a NaN or an infinity in a change would pass to the simulation as a design value.
ChangeValue = FiniteFloat | int | str | bool | list[FiniteFloat]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class BaseRef(_Strict):
    assembly: str = Field(min_length=1, description="name of the base assembly")
    revision: RevisionNumber | None = Field(default=None, description="revision; null = the latest")


class VariantSpec(_Strict):
    """One explicit variant: a name and the changes it makes to the base."""

    name: str = Field(pattern=NAME_PATTERN)
    changes: dict[str, ChangeValue] = Field(default_factory=dict)


class GridOption(_Strict):
    """One choice on a grid axis, e.g. a sprocket (teeth and radius change together)."""

    name: str = Field(pattern=NAME_PATTERN)
    changes: dict[str, ChangeValue] = Field(default_factory=dict)


class GridAxis(_Strict):
    """One axis of a grid: either named options, or one parameter and its values."""

    axis: str = Field(pattern=NAME_PATTERN, description="short axis name used in variant names")
    options: list[GridOption] | None = None
    parameter: str | None = None
    values: list[ChangeValue] | None = None

    @model_validator(mode="after")
    def _one_form(self) -> GridAxis:
        if (self.options is None) == (self.parameter is None):
            raise ValueError(f"grid axis '{self.axis}': give either 'options' or 'parameter' + 'values'")
        if self.parameter is not None and not self.values:
            raise ValueError(f"grid axis '{self.axis}': 'values' must list at least one value")
        if self.options is not None and not self.options:
            raise ValueError(f"grid axis '{self.axis}': 'options' must list at least one option")
        return self

    def choices(self) -> list[GridOption]:
        """The axis as named options (a parameter axis names each option by its value)."""
        if self.options is not None:
            return self.options
        assert self.parameter is not None and self.values is not None
        return [GridOption(name=_value_label(v), changes={self.parameter: v}) for v in self.values]


class RunSettings(_Strict):
    """The simulation settings every job of the study shares (speed comes from ``speeds_kmh``)."""

    end_time_s: float = Field(default=9.0, gt=0, le=600)
    window_s: tuple[float, float] = (6.0, 9.0)
    solver: dict[str, Any] | None = None
    priority: int = Field(default=0, ge=-100, le=100, description="as a job's priority: higher runs first")

    @field_validator("solver")
    @classmethod
    def _finite_solver_values(cls, solver: dict[str, Any] | None) -> dict[str, Any] | None:
        return require_finite_values(solver, "solver")

    @model_validator(mode="after")
    def _window_inside(self) -> RunSettings:
        start, end = self.window_s
        if not 0 <= start < end <= self.end_time_s:
            raise ValueError(f"window_s {list(self.window_s)} must satisfy 0 <= start < end <= end_time_s")
        return self


class CalibrationPoint(_Strict):
    """A measured point: the mean sprocket torque (N m) of the baseline sled at a track speed (km/h)."""

    speed_kmh: FiniteFloat = Field(gt=0, le=150)
    torque_nm: FiniteFloat = Field(gt=0, le=10000)


class WarmStartRun(_Strict):
    """Sample runs continue from the steady state of their variant's nominal run at the same speed (issue 17.7):
    ``settle_s`` of settling, then ``average_s`` of averaging, instead of the ramp from rest."""

    settle_s: FiniteFloat = Field(default=1.0, gt=0, le=30)
    average_s: FiniteFloat = Field(default=1.5, gt=0, le=30)


class UncertaintySpec(_Strict):
    """Run every variant on the same N samples of the ranged estimates (common random numbers, issue 17.3).

    With ``calibrate_to`` each baseline sample's static track tension is fitted to the measured point and every
    variant's sample reuses it: the calibration constrains the sled's unknowns, not the design."""

    samples: int = Field(ge=2, le=200, description="Latin hypercube samples per variant x speed")
    seed: int = Field(default=0, ge=0, le=MAX_DB_INT)
    calibrate_to: CalibrationPoint | None = Field(
        default=None, description="fit each baseline sample's track tension to this point; variants reuse it"
    )
    warm_start: WarmStartRun | None = Field(
        default=None, description="start sample runs from the variant's nominal steady state (docs/uncertainty.md)"
    )


class StudySpec(_Strict):
    name: str = Field(pattern=NAME_PATTERN)
    description: str = ""
    base: BaseRef
    speeds_kmh: list[float] = Field(min_length=1)
    variants: list[VariantSpec] = Field(default_factory=list)
    grid: list[GridAxis] = Field(default_factory=list)
    settings: RunSettings = Field(default_factory=RunSettings)
    max_jobs: int = Field(default=DEFAULT_MAX_JOBS, ge=1, le=MAX_DB_INT)
    confirm: bool = False
    uncertainty: UncertaintySpec | None = Field(default=None, description="robust comparison (docs/uncertainty.md)")
    library: list[dict[str, Any]] = Field(
        default_factory=list,
        max_length=50,
        description="specs the study brings (e.g. another rail material): stored when absent, refused when different",
    )

    @field_validator("speeds_kmh")
    @classmethod
    def _speeds_valid(cls, speeds: list[float]) -> list[float]:
        for speed in speeds:
            if not 0 < speed <= 200:
                raise ValueError(f"speed {speed} km/h is outside (0, 200]")
        if len(set(speeds)) != len(speeds):
            raise ValueError("speeds_kmh lists a speed twice")
        return speeds


class VariantsExtension(_Strict):
    """Body of ``POST /api/studies/{id}/variants``: more variants (and/or speeds) for an existing study."""

    variants: list[VariantSpec] = Field(default_factory=list)
    grid: list[GridAxis] = Field(default_factory=list)
    speeds_kmh: list[float] = Field(default_factory=list)
    confirm: bool = False


def _value_label(value: ChangeValue) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    if isinstance(value, list):
        return "_".join(_value_label(v) for v in value)
    return str(value)
