"""The parameters of one soil (snow) and the terramechanics input error: a leaf of ``telasto.terra``.

The soil library (``soils``), the performance models (``models``) and the full vehicle's soft ground
(``telasto.sim_contract.vehicle_rig``) share them. SI throughout.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

# Strict: a JSON string such as "0.4" or a boolean is a user error, not a number to be guessed at.
Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Positive = Annotated[float, Field(strict=True, gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(strict=True, ge=0.0, allow_inf_nan=False)]


class TerraInputError(ValueError):
    """Input that is well formed but physically unusable (e.g. a snow that cannot carry the load)."""

    def __init__(self, field: str, reason: str) -> None:
        super().__init__(f"{field}: {reason}")
        self.field = field
        self.reason = reason


class SoilParameters(BaseModel):
    """Bekker and Mohr-Coulomb parameters of one soil (snow), SI.

    ``kc`` in N/m^(n+1), ``kphi`` in N/m^(n+2) (Wong's tables give kN: multiply by 1000).
    """

    model_config = ConfigDict(extra="forbid")

    n: Positive = Field(description="pressure-sinkage exponent n (-)")
    kc: Number = Field(description="cohesive modulus kc, N/m^(n+1)")
    kphi: Number = Field(description="frictional modulus kphi, N/m^(n+2)")
    cohesion_pa: NonNegative = Field(description="cohesion c, Pa")
    friction_angle_deg: Annotated[float, Field(strict=True, ge=0.0, lt=90.0, allow_inf_nan=False)] = Field(
        description="angle of internal shearing resistance phi, deg, 0 <= phi < 90"
    )
    shear_modulus_k_m: Positive = Field(description="shear deformation modulus K, m")
    damping_pa_s_m: NonNegative = Field(default=0.0, description="soil damping c of eq. 5, Pa s/m")
    shear_curve: Literal["janosi_hanamoto", "hump"] = Field(
        default="janosi_hanamoto", description="eq. 10 (Adams shear type 1) or eq. 21 (type 3, frozen snow)"
    )
    residual_ratio_kr: Annotated[float, Field(strict=True, gt=0.0, le=1.0, allow_inf_nan=False)] | None = Field(
        default=None, description="K_r of eq. 21: residual shear / peak shear, 0 < K_r <= 1"
    )
    peak_displacement_kw_m: Positive | None = Field(default=None, description="K_w of eq. 21, m")

    @model_validator(mode="after")
    def _hump_needs_its_parameters(self) -> SoilParameters:
        if self.shear_curve == "hump":
            missing = [key for key in ("residual_ratio_kr", "peak_displacement_kw_m") if getattr(self, key) is None]
            if missing:
                raise ValueError(f"shear_curve 'hump' needs {', '.join(missing)}")
        return self
