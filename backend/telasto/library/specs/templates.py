"""Template specs: one model per template kind, dispatched on the ``template`` field.

A template declares hardpoints (mm, template frame), parts, joints, force elements, contact pairs, typed
parameters and mounts. Each kind names the hardpoints and parameters a simulation needs from it, so a template
lacking them is rejected when it is stored, not when a simulation starts.
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

from pydantic import Field, FiniteFloat, model_validator

from telasto.library.specs.common import (
    ContactPair,
    ForceElement,
    Hardpoint,
    Joint,
    Mount,
    Name,
    ParameterDef,
    Part,
    Provenance,
    SpecModel,
)

TemplateKind = Literal[
    "rear_suspension",
    "drive_sprocket",
    "track",
    "front_suspension",
    "motor",
    "chassis",
    "terrain",
    "test_rig",
]
OTHER_SUBSYSTEM_PARTS = frozenset({"track", "terrain", "ground"})


class TemplateBase(SpecModel):
    name: Name
    type: Literal["template"] = "template"
    description: str = ""
    hardpoints: dict[Name, Hardpoint] = Field(default_factory=dict)
    parts: dict[Name, Part] = Field(default_factory=dict)
    joints: dict[Name, Joint] = Field(default_factory=dict)
    force_elements: dict[Name, ForceElement] = Field(default_factory=dict)
    contacts: dict[Name, ContactPair] = Field(default_factory=dict)
    parameters: dict[Name, ParameterDef] = Field(default_factory=dict)
    mounts: dict[Name, Mount] = Field(default_factory=dict)

    REQUIRED_HARDPOINTS: ClassVar[tuple[str, ...]] = ()
    # parameters a template of this kind must NOT declare, because they follow from others: name -> why
    DERIVED_PARAMETERS: ClassVar[dict[str, str]] = {}
    REQUIRED_PARAMETERS: ClassVar[tuple[str, ...]] = ()
    REQUIRED_PARTS: ClassVar[tuple[str, ...]] = ()

    @model_validator(mode="after")
    def _consistent(self) -> TemplateBase:
        self._check_hardpoint_names()
        self._check_required()
        self._check_references()
        self._check_not_derived()
        return self

    def _check_hardpoint_names(self) -> None:
        for name, point in self.hardpoints.items():
            if not name.startswith(("hpl_", "hps_")):
                raise ValueError(f"hardpoints.{name}: a hardpoint name starts with hpl_ (left) or hps_ (single)")
            if name.startswith("hpl_") and point.y_mm > 0:
                raise ValueError(f"hardpoints.{name}.y_mm: a left (hpl_) point has y <= 0, got {point.y_mm}")

    def _check_required(self) -> None:
        for group, required in (
            ("hardpoints", self.REQUIRED_HARDPOINTS),
            ("parameters", self.REQUIRED_PARAMETERS),
            ("parts", self.REQUIRED_PARTS),
        ):
            present = getattr(self, group)
            for name in required:
                if name not in present:
                    raise ValueError(f"{group}.{name}: required by a {self.kind()} template")

    def _check_references(self) -> None:
        parts = set(self.parts) | set(self.mounts) | OTHER_SUBSYSTEM_PARTS
        for name, part in self.parts.items():
            _need(part.cm_at, self.hardpoints, f"parts.{name}.cm_at", "hardpoint")
        for name, joint in self.joints.items():
            _need(joint.part_i, parts, f"joints.{name}.part_i", "part or mount")
            _need(joint.part_j, parts, f"joints.{name}.part_j", "part or mount")
            _need(joint.at, self.hardpoints, f"joints.{name}.at", "hardpoint")
        for name, element in self.force_elements.items():
            where = f"force_elements.{name}"
            _need(element.part_i, parts, f"{where}.part_i", "part or mount")
            _need(element.part_j, parts, f"{where}.part_j", "part or mount")
            for field in ("i_at", "j_at"):
                point = getattr(element, field)
                if point is not None:
                    _need(point, self.hardpoints, f"{where}.{field}", "hardpoint")
            for field in ("stiffness", "damping", "free_length"):
                parameter = getattr(element, field)
                if parameter is not None:
                    _need(parameter, self.parameters, f"{where}.{field}", "parameter")
        for name, contact in self.contacts.items():
            _need(contact.part_i, parts, f"contacts.{name}.part_i", "part")
            _need(contact.part_j, parts, f"contacts.{name}.part_j", "part")
            if contact.radius is not None:
                _need(contact.radius, self.parameters, f"contacts.{name}.radius", "parameter")
        for name, mount in self.mounts.items():
            if mount.part is not None:
                _need(mount.part, self.parts, f"mounts.{name}.part", "part")

    def _check_not_derived(self) -> None:
        for name, why in self.DERIVED_PARAMETERS.items():
            if name in self.parameters:
                raise ValueError(f"parameters.{name}: not a parameter of a {self.kind()} template: {why}")

    def kind(self) -> str:
        return str(getattr(self, "template"))  # noqa: B009 - every concrete kind declares it


def _need(name: str, available: object, path: str, what: str) -> None:
    if name not in available:  # type: ignore[operator]
        raise ValueError(f"{path}: unknown {what} '{name}'")


WHEEL_RADII = ("f_wheel_radius_mm", "supportwheel_radius_mm", "armwheel_radius_mm", "r_wheel_radius_mm")


class SupportWheels(SpecModel):
    """The rail's support (bogie) wheels: copies of one wheel part at the hardpoints of the layout whose size the
    ``count`` parameter gives; ``mirrored``: a left/right pair at each (``hpl_`` points), else one (``hps_``)."""

    part: Name = Field(description="the wheel part (mass, inertia of one wheel) every position copies")
    contact: Name = Field(description="the contact pair of that part and the track")
    count: Name = Field(description="the integer parameter choosing how many wheels (per side when mirrored)")
    mirrored: bool = True
    layouts: tuple[tuple[Name, ...], ...] = Field(min_length=1, description="hardpoints per layout, front first")

    def layout(self, count: int) -> tuple[str, ...]:
        """The hardpoints of the ``count``-wheel layout; ValueError naming the sizes that exist."""
        for points in self.layouts:
            if len(points) == count:
                return points
        sizes = ", ".join(str(len(p)) for p in self.layouts)
        raise ValueError(f"no layout of {count} support wheels (the template has layouts of {sizes})")


class RearSuspensionTemplate(TemplateBase):
    template: Literal["rear_suspension"]
    support_wheels: SupportWheels | None = Field(default=None, description="None: no support wheels")
    REQUIRED_HARDPOINTS = (
        "hpl_f_wheel",
        "hpl_r_armwheel",
        "hpl_r_wheel",
        "hpl_tensioner",
        "hps_rails",
        "hps_rail_front",
        "hps_rail_rear",
    )
    REQUIRED_PARAMETERS = (
        *WHEEL_RADII,
        "rail_front_tip_radius_mm",
        "wheel_bearing_torque_nm",
        "tensioner_stiffness_n_per_m",
        "tensioner_damping_ns_per_m",
        "tensioner_travel_mm",
        "track_tension_n",
    )
    REQUIRED_PARTS = ("f_wheel", "r_armwheel", "r_wheel")

    @model_validator(mode="after")
    def _support_wheels_consistent(self) -> RearSuspensionTemplate:
        wheels = self.support_wheels
        if wheels is None:
            return self
        _need(wheels.part, self.parts, "support_wheels.part", "part")
        _need(wheels.contact, self.contacts, "support_wheels.contact", "contact")
        _need(wheels.count, self.parameters, "support_wheels.count", "parameter")
        prefix = "hpl_" if wheels.mirrored else "hps_"
        for i, points in enumerate(wheels.layouts):
            for point in points:
                _need(point, self.hardpoints, f"support_wheels.layouts[{i}]", "hardpoint")
                if not point.startswith(prefix):
                    raise ValueError(
                        f"support_wheels.layouts[{i}]: '{point}' is not a {prefix} point (mirrored: {wheels.mirrored})"
                    )
        sizes = [len(points) for points in wheels.layouts]
        if len(set(sizes)) != len(sizes):
            raise ValueError("support_wheels.layouts: two layouts have the same number of wheels")
        count = self.parameters[wheels.count]
        if not count.integer or count.min is None or count.max is None:
            raise ValueError(f"parameters.{wheels.count}: the support wheel count is an integer with min and max")
        for n in range(int(count.min), int(count.max) + 1):
            if n not in sizes:
                raise ValueError(f"parameters.{wheels.count}: allows {n} wheels, but support_wheels has no such layout")
        return self


class DriveSprocketTemplate(TemplateBase):
    template: Literal["drive_sprocket"]
    REQUIRED_HARDPOINTS = ("hps_sprocket_loc_single",)
    REQUIRED_PARAMETERS = ("teeth", "tooth_thickness_mm", "tooth_height_mm", "flank_angle_deg")
    REQUIRED_PARTS = ("sprocket",)
    DERIVED_PARAMETERS = {
        "pitch_radius_mm": "the pitch radius follows from the teeth and the track's pitch_mm, p / (2 sin(pi/N)) "
        "(docs/physics.md, drive); change the teeth instead",
        "knob_radius_mm": "the teeth have a flank profile (tooth_thickness_mm, tooth_height_mm, flank_angle_deg)",
    }


class ConnectionRow(SpecModel):
    """One row of thesis Table 1: polynomial p0..p5 of the force-deformation fit and the damping term c1."""

    direction: Literal["X", "YY", "YZ"]
    frequency: str = Field(description="test frequency in Hz as printed ('5', '0-10', 'average')")
    p: tuple[FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat]
    c1: FiniteFloat


class ConnectionUnits(Provenance):
    """How the table's unit-less numbers are read; the conversion to SI is done in code, in one place."""

    force: Literal["kN", "N"]
    deformation: Literal["mm", "m"]
    moment: Literal["kN*mm", "N*m"]
    angle: Literal["rad", "deg"]
    half_belt_factor: float = Field(gt=0, allow_inf_nan=False, description="measured piece -> one connection")
    valid_stretch_mm: float = Field(gt=0, allow_inf_nan=False, description="deformation range of the test")


class ConnectionChoice(Provenance):
    """Which rows of the table the simulation uses."""

    longitudinal: str = Field(description="frequency of the X row giving K1..K5 and the longitudinal damping")
    bending: str = Field(description="frequency of the YY row giving the bending stiffness and damping")
    loss_model: Literal["hysteretic", "viscous"] = Field(
        default="viscous",
        description="the belt's loss: 'hysteretic' (rubber: a loss factor nearly independent of the rate; needs "
        "the track parameters loss_factor, loss_band_low_hz, loss_band_high_hz) or 'viscous' (the c1 dampers)",
    )


class ConnectionTable(Provenance):
    rows: tuple[ConnectionRow, ...] = Field(min_length=1)
    units: ConnectionUnits
    use: ConnectionChoice

    def row(self, direction: str, frequency: str) -> ConnectionRow:
        for candidate in self.rows:
            if candidate.direction == direction and candidate.frequency == frequency:
                return candidate
        raise ValueError(f"segment_connection: no {direction} row at frequency '{frequency}'")

    @model_validator(mode="after")
    def _choice_exists(self) -> ConnectionTable:
        self.row("X", self.use.longitudinal)
        self.row("YY", self.use.bending)
        return self


HYSTERETIC_PARAMETERS = ("loss_factor", "loss_band_low_hz", "loss_band_high_hz")


class TrackTemplate(TemplateBase):
    template: Literal["track"]
    REQUIRED_PARAMETERS = ("n_segments", "pitch_mm", "width_mm", "thickness_mm", "lug_height_mm")
    REQUIRED_PARTS = ("segment",)
    segment_connection: ConnectionTable

    @model_validator(mode="after")
    def _loss_model_has_its_parameters(self) -> TrackTemplate:
        if self.segment_connection.use.loss_model == "hysteretic":
            missing = [p for p in HYSTERETIC_PARAMETERS if p not in self.parameters]
            if missing:
                raise ValueError(f"segment_connection.use.loss_model 'hysteretic' needs the parameters {missing}")
        return self


class FrontSuspensionTemplate(TemplateBase):
    template: Literal["front_suspension"]


class MotorTemplate(TemplateBase):
    template: Literal["motor"]
    REQUIRED_PARAMETERS = (
        "p_gain_nm_per_rad_s",
        "i_gain_nm_per_rad",
        "cutoff_frequency_hz",
        "max_power_w",
        "max_engine_torque_nm",
        "max_brake_torque_nm",
        "rev_limiter_rad_s",
        "step_start_s",
        "step_end_s",
    )


class ChassisTemplate(TemplateBase):
    template: Literal["chassis"]


class TerrainTemplate(TemplateBase):
    template: Literal["terrain"]
    surface: Literal["hard_road", "soft_soil"]
    soil: Name | None = Field(default=None, description="soft-soil name (terramechanics library)")


class RigTemplate(TemplateBase):
    """type1: rear-suspension entity fixed in space, track in the air; type2: hard road; type3: soft snow."""

    template: Literal["test_rig"]
    rig: Literal["type1", "type2", "type3"]


AnyTemplate = Annotated[
    RearSuspensionTemplate
    | DriveSprocketTemplate
    | TrackTemplate
    | FrontSuspensionTemplate
    | MotorTemplate
    | ChassisTemplate
    | TerrainTemplate
    | RigTemplate,
    Field(discriminator="template"),
]
