"""The resolved, planar input of a simulation: what the design library hands to the simulation core.

This is the contract between ``telasto.library`` (which resolves an assembly revision into a rig) and
``telasto.sim`` (which builds and runs an Exudyn model from it). Everything is SI, in the side-view x-z plane of
the telasto frame (``telasto.frames``: x rearward, z up, origin at the template's ``hps_global_0``).
Left/right pairs are not duplicated: a wheel that exists on both sides says so in ``count``.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

Point2 = tuple[float, float]  # (x_m, z_m) in the telasto side-view plane


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class ContactParams(_Frozen):
    """Adams IMPACT (thesis eq. 20) plus Coulomb friction of the CONTACT function (thesis 5.8)."""

    stiffness_n_per_m: float = Field(gt=0)
    exponent: float = Field(gt=0, default=1.5)
    max_damping_ns_per_m: float = Field(ge=0)
    penetration_depth_m: float = Field(gt=0, description="penetration at which max damping is reached")
    mu_static: float = Field(ge=0)
    mu_dynamic: float = Field(ge=0)
    stiction_velocity_m_s: float = Field(gt=0)
    friction_velocity_m_s: float = Field(gt=0)


class ToothProfile(_Frozen):
    """A trapezoidal sprocket tooth centred in a segment's tooth hole (``telasto.sim.sprocket``)."""

    thickness_m: float = Field(gt=0, description="width along the belt at the belt's pitch line (the chord)")
    height_m: float = Field(gt=0, description="tip above the belt's pitch line")
    flank_angle_rad: float = Field(ge=0, lt=0.8, description="flank inclination from the tooth's radial line")

    @model_validator(mode="after")
    def _has_a_tip(self) -> ToothProfile:
        if self.height_m * math.tan(self.flank_angle_rad) >= 0.5 * self.thickness_m:
            raise ValueError(
                "sprocket.tooth: the flanks meet below the tip (height x tan(flank angle) >= half the thickness)"
            )
        return self


class Sprocket(_Frozen):
    center: Point2
    pitch_radius_m: float = Field(gt=0, description="circle of the wrapped joints (library: p / (2 sin(pi/N)))")
    teeth: int = Field(ge=3)
    mass_kg: float = Field(gt=0)
    inertia_kgm2: float = Field(gt=0, description="about the axle, both sprocket discs together")
    knob_radius_m: float | None = Field(
        default=None, gt=0, description="teeth as knob circles on the pitch circle (the older model), or None"
    )
    tooth: ToothProfile | None = Field(default=None, description="teeth with flanks in the segments' tooth holes")
    contact: ContactParams

    @model_validator(mode="after")
    def _one_tooth_model(self) -> Sprocket:
        if (self.knob_radius_m is None) == (self.tooth is None):
            raise ValueError("sprocket: give exactly one of knob_radius_m (knobs) and tooth (a flank profile)")
        return self

    @property
    def drawn_tooth_m(self) -> float:
        """A size for drawing the teeth as lobes: the knob radius or half the tooth thickness (m)."""
        if self.tooth is not None:
            return 0.5 * self.tooth.thickness_m
        return float(self.knob_radius_m or 0.0)


class Wheel(_Frozen):
    name: str
    role: Literal["front_wheel", "support_wheel", "arm_wheel", "rear_idler"]
    center: Point2
    radius_m: float = Field(gt=0)
    count: int = Field(ge=1, description="wheels on this axle (left + right)")
    mass_kg: float = Field(gt=0, description="all wheels of this axle together")
    inertia_kgm2: float = Field(gt=0, description="all wheels of this axle together, about the axle")
    bearing_torque_nm: float = Field(ge=0, description="rolling-resistance torque of the bearings of this axle")
    on_tensioner: bool = False
    contact: ContactParams


class Rail(_Frozen):
    """The slide rails (both sides as one) as a straight sliding surface with curved tips, under the wheels."""

    front: Point2 = Field(description="front end of the straight sliding surface (x_m, z_m)")
    rear: Point2 = Field(description="rear end of the straight sliding surface")
    front_tip_radius_m: float = Field(gt=0, description="radius of the upturned front tip")
    material: str
    contact: ContactParams
    guide_clearance_m: float = Field(
        default=0.01, gt=0, description="play of the track clips under the rail before the guide catches them"
    )


class Tensioner(_Frozen):
    """The rear-axle tensioner: the rear idler slides along the rail direction on a preloaded spring."""

    stiffness_n_per_m: float = Field(gt=0)
    damping_ns_per_m: float = Field(ge=0)
    travel_m: float = Field(gt=0, description="adjustment range each way around the nominal position")
    target_tension_n: float = Field(ge=0, description="static track tension the wrapper brings the track to")


class SegmentConnection(_Frozen):
    """Connection between neighbouring segments (thesis 4.1, Table 1), for ONE full connection (doubled half belt).

    Longitudinal force F(u) = sum(k_i * u**i) for i = 1..len(longitudinal_poly), u the stretch in m, F in N.
    """

    longitudinal_poly_n: tuple[float, ...] = Field(min_length=1, description="k1..kn in N/m^i")
    longitudinal_damping_ns_per_m: float = Field(ge=0)
    shear_stiffness_n_per_m: float = Field(gt=0, description="across the track, normal to its surface")
    shear_damping_ns_per_m: float = Field(ge=0)
    bending_poly_nm: tuple[float, ...] = Field(
        min_length=1, description="bending moment M(phi) = sum k_i phi^i, Nm/rad^i"
    )
    bending_damping_nms_per_rad: float = Field(ge=0)
    longitudinal_valid_stretch_m: float | None = Field(
        default=None, gt=0, description="stretch range of the measured fit; beyond it the fit extrapolates"
    )
    frequency_scaling: tuple[tuple[float, float], ...] = Field(
        default=(), description="(frequency_hz, factor) points; stiffness and damping scaled by the factor"
    )
    loss_model: Literal["viscous", "hysteretic"] = Field(
        default="viscous",
        description="viscous: the damping fields act as dampers; hysteretic: a loss factor (sim/rubber.py), "
        "the damping fields unused",
    )
    loss_factor: float = Field(default=0.0, ge=0, le=2, description="tan delta of the belt's rubber")
    loss_band_hz: tuple[float, float] | None = Field(
        default=None, description="(low, high) frequencies over which tan delta = loss_factor (hysteretic)"
    )
    reference_frequency_hz: float | None = Field(
        default=None, gt=0, description="frequency of the measurement giving the stiffnesses (hysteretic)"
    )


class Track(_Frozen):
    n_segments: int = Field(ge=8)
    pitch_m: float = Field(gt=0)
    width_m: float = Field(gt=0)
    thickness_m: float = Field(gt=0)
    segment_mass_kg: float = Field(gt=0)
    segment_inertia_kgm2: float = Field(gt=0, description="about the segment's own y axis")
    lug_height_m: float = Field(ge=0, description="grouser height outside the belt")
    tooth_hole_m: float | None = Field(
        default=None, gt=0, description="length along the belt of the hole a sprocket tooth enters, centred"
    )
    connection: SegmentConnection
    drive_every: int = Field(
        default=1, ge=1, description="every n-th joint (a pitch joint) meets the sprocket teeth (sim/refine.py)"
    )


class VelocityController(_Frozen):
    """The Adams tracked-vehicle velocity controller (thesis 5.9, figure 28)."""

    p_gain_nm_per_rad_s: float = Field(ge=0)
    i_gain_nm_per_rad: float = Field(ge=0)
    cutoff_frequency_hz: float = Field(gt=0)
    max_power_w: float = Field(gt=0)
    max_engine_torque_nm: float = Field(gt=0)
    max_brake_torque_nm: float = Field(ge=0)
    effective_radius_m: float = Field(gt=0, description="converts track speed to sprocket angular speed")
    rev_limiter_rad_s: float | None = Field(default=None, gt=0)
    initial_step: bool = True
    step_start_s: float = Field(default=0.0, ge=0)
    step_end_s: float = Field(default=2.0, ge=0)


class Type1Rig(_Frozen):
    """Rear suspension, sprocket, motor and track fixed in space, the track running in the air (thesis ch. 6)."""

    assembly_name: str
    assembly_hash: str = ""
    gravity_m_s2: float = 9.81
    sprocket: Sprocket
    wheels: tuple[Wheel, ...]
    rail: Rail
    tensioner: Tensioner
    track: Track
    controller: VelocityController

    @model_validator(mode="after")
    def _teeth_fit_the_holes(self) -> Type1Rig:
        tooth, hole = self.sprocket.tooth, self.track.tooth_hole_m
        if tooth is not None and (hole is None or tooth.thickness_m >= hole):
            raise ValueError(
                f"sprocket.tooth.thickness_m: a {tooth.thickness_m * 1e3:.1f} mm tooth needs a wider tooth hole "
                f"in the track (track.tooth_hole_m = {'none' if hole is None else f'{hole * 1e3:.1f} mm'})"
            )
        return self
