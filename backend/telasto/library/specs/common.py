"""Building blocks shared by every spec: provenance, numbers with provenance, hardpoints, parts, parameters.

Every number in a spec carries its provenance: a ``source`` (thesis section, table, attachment, datasheet)
or an ``estimate`` (the reasoning behind a guess), never both and never neither. A number may also carry a
``range`` (``ValueRange``): where the true value plausibly lies, with a named distribution and the reason —
beside an estimate its plausible span, beside a source the measurement's uncertainty (docs/uncertainty.md).
Lengths are in mm in the
template frame (``telasto.frames``: x rearward, y right, z up; ``hpl_`` points are left, y <= 0,
mirrored by y -> -y).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, FiniteFloat, ValidationInfo, field_validator, model_validator

PositiveFinite = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFinite = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Name = Annotated[str, Field(min_length=1, max_length=120, pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")]
# Revisions and ids are INTEGER columns (32 bits on PostgreSQL): a larger number could never match a row and
# must be refused as input, not reach the database driver (which raises on the overflow: a 500).
MAX_DB_INT = 2**31 - 1
RevisionNumber = Annotated[int, Field(ge=1, le=MAX_DB_INT)]


def require_finite_values(values: dict[str, Any] | None, prefix: str) -> dict[str, Any] | None:
    """``values`` unchanged, or ValueError naming the key of a NaN / infinity (free-form settings dicts)."""
    for key, value in (values or {}).items():
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f"{prefix}.{key}: must be a finite number, got {value}")
    return values


class SpecModel(BaseModel):
    """Base of all spec models: unknown fields are errors (a typo must not silently vanish)."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class Provenance(SpecModel):
    """Where the numbers of this object come from: exactly one of ``source`` and ``estimate``."""

    source: str | None = Field(default=None, min_length=1, description="thesis section/table/attachment")
    estimate: str | None = Field(default=None, min_length=1, description="reasoning behind a guessed value")

    @model_validator(mode="after")
    def _exactly_one_provenance(self) -> Provenance:
        if (self.source is None) == (self.estimate is None):
            raise ValueError("give exactly one of 'source' (where it was measured) or 'estimate' (why guessed)")
        return self


Distribution = Literal["uniform", "loguniform", "triangular"]


class ValueRange(SpecModel):
    """The plausible span of a number, in the unit of the number it belongs to.

    ``uniform``: every value in [low, high] equally likely; ``loguniform``: uniform in log (for values known
    only to an order of magnitude; needs low > 0); ``triangular``: most likely at the number's own value.
    """

    low: FiniteFloat
    high: FiniteFloat
    distribution: Distribution = "uniform"
    reason: str = Field(min_length=1, description="why the true value lies in this span (source or argument)")
    ensemble: bool = Field(
        default=True,
        description="sampled by ensembles; false for a design or numerical choice, or geometry that must "
        "stay consistent (pitch x segment count is the belt length)",
    )

    @model_validator(mode="after")
    def _ordered(self) -> ValueRange:
        if not self.low < self.high:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        if self.distribution == "loguniform" and self.low <= 0:
            raise ValueError(f"low: a loguniform range needs low > 0, got {self.low}")
        return self


def check_range_holds(
    span: ValueRange | None, value: float, minimum: float | None = None, positive: bool = False
) -> None:
    """Raise ``ValueError`` (naming ``range``) when the span excludes ``value`` or leaves the physical side:
    below ``minimum``, or (``positive``) not above zero."""
    if span is None:
        return
    if not span.low <= value <= span.high:
        raise ValueError(f"range [{span.low}, {span.high}] excludes the value {value}")
    if minimum is not None and span.low < minimum:
        raise ValueError(f"range.low {span.low} is below the smallest physical value {minimum}")
    if positive and span.low <= 0:
        raise ValueError(f"range.low {span.low} must be > 0 (a physical value here is positive)")


def _range_of(value_field: str, positive: bool = False) -> Any:
    """A field validator of ``range`` checking it against the (already validated) ``value_field``."""

    def check(cls: type, span: ValueRange | None, info: ValidationInfo) -> ValueRange | None:
        value = info.data.get(value_field)
        if value is not None:
            check_range_holds(span, value, positive=positive)
        return span

    return field_validator("range")(classmethod(check))


class Quantity(Provenance):
    """One finite number with its provenance; the unit is in the name of the field or parameter holding it."""

    value: FiniteFloat
    range: ValueRange | None = None

    _range_holds = _range_of("value")


class Hardpoint(Provenance):
    """A point in the template frame, in mm."""

    x_mm: FiniteFloat
    y_mm: FiniteFloat
    z_mm: FiniteFloat

    def xyz_mm(self) -> tuple[float, float, float]:
        return (self.x_mm, self.y_mm, self.z_mm)


class Inertia(SpecModel):
    """Principal moments about the part's centre of mass, axes parallel to the template frame, kg m^2."""

    ixx_kgm2: PositiveFinite
    iyy_kgm2: PositiveFinite
    izz_kgm2: PositiveFinite


class Part(Provenance):
    """A rigid part: mass, inertia, centre of mass at a hardpoint; a ``hpl_`` centre means one per side."""

    mass_kg: PositiveFinite
    inertia: Inertia
    cm_at: Name = Field(description="hardpoint holding the centre of mass")
    description: str = ""
    range: ValueRange | None = Field(default=None, description="span of mass_kg (inertia scales with it)")

    _range_holds = _range_of("mass_kg", positive=True)


class ParameterDef(Provenance):
    """A typed template parameter: unit, bounds and the default ``value`` (with its provenance)."""

    value: FiniteFloat
    unit: str = Field(min_length=1, description="SI or mm unit, also the suffix of the parameter name")
    min: FiniteFloat | None = None
    max: FiniteFloat | None = None
    integer: bool = False
    description: str = ""
    range: ValueRange | None = None

    @model_validator(mode="after")
    def _default_within_bounds(self) -> ParameterDef:
        check_parameter_value(self, self.value)  # first: a value out of bounds is the more basic error
        if self.range is not None:
            check_range_holds(self.range, self.value)
            for end in ("low", "high"):
                try:
                    check_parameter_value(self, getattr(self.range, end), integral=False)
                except ValueError as exc:
                    raise ValueError(f"range.{end}: {exc}") from exc
        return self


def check_parameter_value(definition: ParameterDef, value: float, integral: bool = True) -> None:
    """Raise ``ValueError`` naming the bound when ``value`` is out of bounds or (``integral``) not integral."""
    if definition.min is not None and value < definition.min:
        raise ValueError(f"value {value} is below the minimum {definition.min} {definition.unit}")
    if definition.max is not None and value > definition.max:
        raise ValueError(f"value {value} is above the maximum {definition.max} {definition.unit}")
    if integral and definition.integer and value != int(value):
        raise ValueError(f"value {value} must be a whole number")


class Joint(SpecModel):
    type: Literal["revolute", "fixed", "translational", "spherical", "cylindrical"]
    part_i: Name
    part_j: Name = Field(description="a part of this template or a mount name")
    at: Name = Field(description="hardpoint of the joint")
    axis: Literal["x", "y", "z"] = "y"


class ForceElement(SpecModel):
    """Spring-damper, bushing or bump stop between two parts; magnitudes are template parameter names."""

    type: Literal["spring_damper", "bushing", "bump_stop"]
    part_i: Name
    part_j: Name
    i_at: Name
    j_at: Name | None = None
    stiffness: Name = Field(description="parameter giving the stiffness")
    damping: Name | None = Field(default=None, description="parameter giving the damping")
    free_length: Name | None = Field(default=None, description="parameter giving the free length or clearance")


class ContactPair(SpecModel):
    """A contact (Adams IMPACT + CONTACT) of a part and the track/terrain; the numbers are a material's."""

    part_i: Name
    part_j: Name = Field(description="a part, or 'track' / 'terrain' for the other subsystem")
    material: Name = Field(description="material (friction pair) spec giving impact and friction values")
    radius: Name | None = Field(default=None, description="parameter giving the contact radius (wheels)")


class Mount(SpecModel):
    """An Adams communicator: an input is resolved by an equally named output of another subsystem."""

    direction: Literal["input", "output"]
    part: Name | None = Field(default=None, description="the part carrying an output mount")
    description: str = ""
