"""The one rig factory of the tests: a type-1 rig built from the thesis numbers (hardpoints, Table 1).

The library's ``thesis_type1_rig()`` is the product's source of the seeded sled; this rig keeps the sim and
queue tests independent of the library and the database. Side view (x rearward, z up), SI.
``named`` gives it another assembly name and hash (the queue tests steer the fake runner by name)."""

from __future__ import annotations

import hashlib

from telasto.sim_contract.rig import (
    ContactParams,
    Rail,
    SegmentConnection,
    Sprocket,
    Tensioner,
    Track,
    Type1Rig,
    VelocityController,
    Wheel,
)

MM = 1e-3


def contact(k_lin: float = 2e5, damping: float = 150.0, mu: float = 0.3) -> ContactParams:
    """IMPACT params whose force at the 1 mm damping depth equals a linear k_lin (exponent 1.5)."""
    depth = 1e-3
    return ContactParams(
        stiffness_n_per_m=k_lin / depth**0.5,
        exponent=1.5,
        max_damping_ns_per_m=damping,
        penetration_depth_m=depth,
        mu_static=mu * 1.2,
        mu_dynamic=mu,
        stiction_velocity_m_s=0.05,
        friction_velocity_m_s=0.1,
    )


def _wheel(
    name: str,
    role: str,
    x_mm: float,
    z_mm: float,
    r_mm: float,
    mu: float = 0.3,
    bearing: float = 0.15,
    on_tensioner: bool = False,
) -> Wheel:
    r = r_mm * MM
    mass = 2 * 0.5 * (r / 0.09) ** 2 + 0.2
    return Wheel(
        name=name,
        role=role,
        center=(x_mm * MM, z_mm * MM),
        radius_m=r,
        count=2,
        mass_kg=mass,
        inertia_kgm2=0.5 * mass * r * r,
        bearing_torque_nm=bearing,
        on_tensioner=on_tensioner,
        contact=contact(mu=mu),
    )  # type: ignore[arg-type]


def thesis_like_rig(
    rail_mu: float = 0.15,
    wheel_mu: float = 0.3,
    bearing_nm: float = 0.15,
    idler_radius_mm: float = 90.0,
    damping_scale: float = 1.0,
) -> Type1Rig:
    """The thesis sled (48 segments, 72.64 mm pitch, 8-tooth 92 mm sprocket) with plausible unknowns."""
    d = damping_scale
    connection = SegmentConnection(
        # Table 1, X direction at 5 Hz, p1..p5 read as kN/mm^i and doubled (half-belt measured), in N/m^i.
        longitudinal_poly_n=tuple(
            2 * p * 1e3 * 1e3**i
            for i, p in enumerate((1.6774625, 1.7044875, 0.275428, -0.4029175, 0.10668063), start=1)
        ),
        longitudinal_damping_ns_per_m=300.0 * d,
        shear_stiffness_n_per_m=5.0e5,
        shear_damping_ns_per_m=200.0 * d,
        bending_poly_nm=(20.0, 0.0, 10.0),
        bending_damping_nms_per_rad=0.02 * d,
    )
    wheels = (
        _wheel("front_wheel", "front_wheel", 122.652, -185.133, 60.0, wheel_mu, bearing_nm),
        _wheel("support_front", "support_wheel", 433.185, -253.514, 45.0, wheel_mu, bearing_nm),
        _wheel("support_middle", "support_wheel", 600.642, -259.579, 45.0, wheel_mu, bearing_nm),
        _wheel("support_rear", "support_wheel", 1264.119, -264.839, 45.0, wheel_mu, bearing_nm),
        _wheel("arm_wheel", "arm_wheel", 1020.123, -31.001, 70.0, wheel_mu, bearing_nm),
        _wheel(
            "rear_idler",
            "rear_idler",
            1431.048,
            -211.31,
            idler_radius_mm,
            wheel_mu,
            bearing_nm,
            on_tensioner=True,
        ),
    )
    return Type1Rig(
        assembly_name="test-thesis-type1",
        sprocket=Sprocket(
            center=(19.305 * MM, -8.658 * MM),
            pitch_radius_m=0.092,
            teeth=8,
            mass_kg=3.0,
            inertia_kgm2=0.02,
            knob_radius_m=0.012,
            contact=contact(mu=0.3),
        ),
        wheels=wheels,
        # Sliding surface 1 mm under the middle and rear support wheels, upturned front tip.
        rail=Rail(
            front=(0.20, -0.3025),
            rear=(1.30, -0.3111),
            front_tip_radius_m=0.10,
            material="uhmw",
            contact=contact(mu=rail_mu),
        ),
        tensioner=Tensioner(stiffness_n_per_m=3e4, damping_ns_per_m=300.0, travel_m=0.05, target_tension_n=400.0),
        track=Track(
            n_segments=48,
            pitch_m=0.07264,
            width_m=0.38,
            thickness_m=0.016,
            segment_mass_kg=0.35,
            segment_inertia_kgm2=0.35 * (0.07264**2 + 0.016**2) / 12,
            lug_height_m=0.025,
            connection=connection,
        ),
        controller=VelocityController(
            p_gain_nm_per_rad_s=3.0,
            i_gain_nm_per_rad=30.0,
            cutoff_frequency_hz=10.0,
            max_power_w=40e3,
            max_engine_torque_nm=300.0,
            max_brake_torque_nm=300.0,
            effective_radius_m=0.092,
            rev_limiter_rad_s=None,
            initial_step=True,
            step_start_s=0.0,
            step_end_s=1.0,
        ),
    )


def named(name: str, rig: Type1Rig | None = None) -> Type1Rig:
    """``rig`` (default ``thesis_like_rig()``) as assembly ``name``, its hash the sha256 of the name."""
    digest = hashlib.sha256(name.encode()).hexdigest()
    return (rig or thesis_like_rig()).model_copy(update={"assembly_name": name, "assembly_hash": digest})
