"""The resolved, planar input of a full-vehicle simulation (type 2 hard road, type 3 soft snow; thesis 5.10-5.13).

Contract between ``telasto.library.to_vehicle`` and ``telasto.sim.vehicle``. Everything is SI, in the side-view
x-z plane of the telasto frame (x rearward, z up, template origin ``hps_global_0``), in the vehicle's *nominal*
(design) geometry; the model places the vehicle on the ground at the start. Left/right pairs are lumped into
one planar body (masses and stiffnesses of both sides together).
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from telasto.sim_contract.rig import ContactParams, Point2, Type1Rig
from telasto.terra.soil import SoilParameters

CHASSIS = "chassis"  # the body name the linkage, the sprocket and the front suspension hang from


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class PlanarBody(_Frozen):
    """A rigid body of the side view: centre of mass, mass and inertia about the lateral (y) axis."""

    name: str
    cm: Point2
    mass_kg: float = Field(gt=0)
    inertia_kgm2: float = Field(gt=0, description="about the body's own y axis through its cm")


class RevoluteJoint(_Frozen):
    """A revolute joint between two bodies at a hardpoint (modelled as a stiff bushing, exudyn-notes #2)."""

    name: str
    body_i: str
    body_j: str
    at: Point2


class _LineElement(_Frozen):
    """A spring element along the line between two attachment points (nominal geometry)."""

    name: str
    body_i: str
    body_j: str
    i_at: Point2
    j_at: Point2
    stiffness_n_per_m: float = Field(ge=0)
    damping_ns_per_m: float = Field(ge=0, default=0.0)


class LinkForce(_LineElement):
    """``spring_damper``: F = k (L0 - L) + c (-dL/dt), pushing apart when compressed below the free length.
    ``strap``: a limiter strap/rope: tension k (L - L0) only while longer than its free length L0.
    """

    kind: Literal["spring_damper", "strap"]
    free_length_m: float = Field(gt=0)


class OneSidedStop(_LineElement):
    """A one-sided spring (Adams bump stop / rebound stop), built by ``limits.py`` as a compiled connector.

    ``compression``: pushes apart with k (L0 - L) + damping while shorter than ``free_length_m``;
    ``tension``: pulls together while longer.
    """

    sense: Literal["compression", "tension"]
    free_length_m: float = Field(ge=0)


class Belly(_Frozen):
    """The chassis skid plate ("belly", Adams "hull") as a polyline in the chassis frame, front to rear.

    Type 3: where it is below the snow it carries Bekker pressure and the belly shear stress (thesis eq. 12).
    """

    points: tuple[Point2, ...] = Field(min_length=2, description="nominal geometry, front (-x) first")
    width_m: float = Field(gt=0, description="contact width b_b of the skid plate")


class FrontSuspension(_Frozen):
    """Front suspension reduced to the side view: the ski (or validation wheel) on a vertical wheel rate.

    The double wishbones of both sides become one slider in the chassis frame along z with the wheel rate and
    wheel damping of both sides together; ``preload_n`` is the spring force at the nominal position.
    """

    kind: Literal["wheels", "skis"]
    center: Point2 = Field(description="wheel axle / ski centre at the nominal geometry")
    radius_m: float = Field(gt=0, description="wheel radius (for skis: the radius of the ski's contact curve)")
    mass_kg: float = Field(gt=0, description="unsprung mass of both sides")
    inertia_kgm2: float = Field(gt=0)
    wheel_rate_n_per_m: float = Field(gt=0)
    damping_ns_per_m: float = Field(ge=0)
    preload_n: float = Field(ge=0)
    ski_length_m: float = Field(gt=0, default=1.0, description="ground contact length of a ski (type 3)")
    ski_width_m: float = Field(gt=0, default=0.15, description="width of ONE ski (type 3)")
    count: int = Field(ge=1, default=2)
    contact: ContactParams
    bump_travel_m: float | None = Field(
        default=None, gt=0, description="ski/wheel travel up from the nominal position to the bump stop (None: none)"
    )
    rebound_travel_m: float | None = Field(
        default=None, ge=0, description="travel down from the nominal position to the rebound stop (None: none)"
    )
    stop_stiffness_n_per_m: float = Field(default=0.0, ge=0, description="travel stops, both sides together")
    stop_damping_ns_per_m: float = Field(default=0.0, ge=0)


class HardRoad(_Frozen):
    """A hard road: a profile z(x) (flat if one point) and the road contact (Adams .spf values)."""

    kind: Literal["hard_road"] = "hard_road"
    surface_z_m: float
    profile: tuple[Point2, ...] = Field(default=(), description="(x_m, dz_m) bumps on the flat surface")
    contact: ContactParams


class SoftSoil(_Frozen):
    """A deformable snow from the soil library (Bekker-Wong values, SI), flat at ``surface_z_m``."""

    kind: Literal["soft_soil"] = "soft_soil"
    surface_z_m: float
    soil_name: str
    soil: SoilParameters
    unit_weight_n_m3: float = Field(ge=0, default=0.0, description="snow unit weight for Terzaghi's term")
    rebound_m: float = Field(gt=0, description="elastic rebound depth of compacted snow (terrain memory)")
    ski_friction_coefficient: float = Field(
        default=0.0, ge=0, le=1, description="kinetic friction of the ski running surface on this snow"
    )


class Aero(_Frozen):
    """Aerodynamic drag of the sled and driver: F = 1/2 rho Cd A v^2 against the chassis' motion, at its cm."""

    drag_coefficient: float = Field(ge=0)
    frontal_area_m2: float = Field(ge=0)
    air_density_kg_m3: float = Field(gt=0)

    def drag_n(self, speed_m_s: float) -> float:
        """Drag (N) against a speed ``speed_m_s`` through still air, with the speed's sign reversed."""
        drag_area_m2 = self.drag_coefficient * self.frontal_area_m2
        return -0.5 * self.air_density_kg_m3 * drag_area_m2 * speed_m_s * abs(speed_m_s)


class Launch(_Frozen):
    """How a vehicle run at a constant target speed starts and where its window lies (docs/vehicle.md).

    The launch is the motor's initial step lengthened so that its peak acceleration is
    ``peak_acceleration_m_s2``; the window of ``window_length_s`` starts ``hold_s`` after the launch ends.
    ``drive_damping_ratio``: the speed loop's damping with the vehicle's inertia on the drive (sets the P gain
    from the motor's I gain; the motor's P gain stays the lower bound)."""

    peak_acceleration_m_s2: float = Field(default=2.0, gt=0)
    drive_damping_ratio: float = Field(default=0.7, gt=0, le=5)
    hold_s: float = Field(default=3.0, ge=0)
    window_length_s: float = Field(default=3.0, gt=0)


class VehicleRig(_Frozen):
    """The full vehicle: the type-1 track system on a moving chassis and rear linkage, on a terrain."""

    kind: Literal["type2", "type3"]
    assembly_name: str
    assembly_hash: str = ""
    track_system: Type1Rig = Field(description="sprocket, wheels, rail, tensioner, track, controller")
    chassis: PlanarBody = Field(description="tunnel, engine, driver... lumped; carries the sprocket axle")
    linkage: tuple[PlanarBody, ...] = Field(description="rear arms, swings, rails, ... (not the wheels)")
    joints: tuple[RevoluteJoint, ...]
    forces: tuple[LinkForce, ...]
    stops: tuple[OneSidedStop, ...] = Field(default=(), description="linkage bump stops (compiled one-sided)")
    wheel_bodies: tuple[tuple[str, str], ...] = Field(description="(wheel name, body carrying its axle)")
    rail_body: str = Field(description="the body carrying the slide rail surface and the tensioner")
    front: FrontSuspension
    belly: Belly | None = Field(default=None, description="skid plate; None: no belly contact")
    terrain: HardRoad | SoftSoil = Field(discriminator="kind")
    aero: Aero | None = Field(default=None, description="aerodynamic drag of the chassis; None: none")
    launch: Launch = Field(default_factory=Launch, description="launch and window of a constant-speed run")
    towing_force_n: float = Field(default=0.0, ge=0, description="horizontal pull backwards on the chassis")
    start_height_m: float = Field(
        default=0.0, ge=0, description="gap between the lowest point and the ground at t = 0 (0: resting)"
    )

    @model_validator(mode="after")
    def _bodies_known(self) -> VehicleRig:
        names = {CHASSIS} | {b.name for b in self.linkage}
        items: list[RevoluteJoint | LinkForce | OneSidedStop] = [*self.joints, *self.forces, *self.stops]
        for item in items:
            for field in ("body_i", "body_j"):
                if getattr(item, field) not in names:
                    raise ValueError(f"{item.name}.{field}: unknown body '{getattr(item, field)}'")
        for wheel, body in self.wheel_bodies:
            if body not in names:
                raise ValueError(f"wheel_bodies.{wheel}: unknown body '{body}'")
        if self.rail_body not in names:
            raise ValueError(f"rail_body: unknown body '{self.rail_body}'")
        missing = {w.name for w in self.track_system.wheels} - {w for w, _ in self.wheel_bodies}
        if missing:
            raise ValueError(f"wheel_bodies: no body for the wheels {sorted(missing)}")
        return self

    def body(self, name: str) -> PlanarBody:
        return self.chassis if name == CHASSIS else next(b for b in self.linkage if b.name == name)
