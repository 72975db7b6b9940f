"""The packaged soil (snow) library: one YAML file per soil in ``telasto/terra/soils/``, values in SI."""

from __future__ import annotations

from importlib import resources

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from telasto.terra.soil import SoilParameters, TerraInputError


class LibrarySoilParameters(BaseModel):
    """Soil parameters as stored: a value may be null when the source does not give it."""

    model_config = ConfigDict(extra="forbid")

    n: float | None = None
    kc: float | None = None
    kphi: float | None = None
    cohesion_pa: float | None = None
    friction_angle_deg: float | None = None
    shear_modulus_k_m: float | None = None
    damping_pa_s_m: float | None = None
    shear_curve: str | None = None
    residual_ratio_kr: float | None = None
    peak_displacement_kw_m: float | None = None


class SoilEntry(BaseModel):
    """One library soil with its source; ``usable`` when every value needed by a calculation is given."""

    model_config = ConfigDict(extra="forbid")

    name: str
    title: str
    source: str
    verified: bool
    notes: str = ""
    parameters: LibrarySoilParameters

    @property
    def missing(self) -> list[str]:
        required = ("n", "kc", "kphi", "cohesion_pa", "friction_angle_deg", "shear_modulus_k_m")
        return [key for key in required if getattr(self.parameters, key) is None]

    @property
    def usable(self) -> bool:
        return not self.missing

    def public(self) -> dict[str, object]:
        """The JSON form served by the API and the CLI."""
        return {**self.model_dump(), "usable": self.usable, "missing": self.missing}


def load_library() -> dict[str, SoilEntry]:
    """All packaged soils by name, read fresh from the package data (no module state)."""
    entries: dict[str, SoilEntry] = {}
    folder = resources.files("telasto.terra").joinpath("soils")
    for item in sorted(folder.iterdir(), key=lambda path: path.name):
        if not item.name.endswith(".yaml"):
            continue
        try:
            entry = SoilEntry.model_validate(yaml.safe_load(item.read_text(encoding="utf-8")))
        except (yaml.YAMLError, ValidationError) as exc:  # a broken package file is a bug, say which
            raise RuntimeError(f"soil library file {item.name} is invalid: {exc}") from exc
        entries[entry.name] = entry
    return entries


def get_soil(name: str) -> SoilEntry:
    """One library soil; TerraInputError naming ``soil`` when there is no such soil."""
    library = load_library()
    if name not in library:
        raise TerraInputError("soil", f"no library soil named {name!r}; known: {', '.join(sorted(library))}")
    return library[name]


def resolve_soil(soil: str) -> SoilParameters:
    """The parameters of a library soil by name; TerraInputError naming ``soil`` if unknown or incomplete."""
    entry = get_soil(soil)
    if not entry.usable:
        raise TerraInputError(
            "soil",
            f"library soil {soil!r} lacks {', '.join(entry.missing)} in its source; "
            "give the soil as an object with those values",
        )
    values = {key: value for key, value in entry.parameters.model_dump().items() if value is not None}
    return SoilParameters.model_validate(values)
