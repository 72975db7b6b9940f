"""A small, valid ``Type1Rig`` and a resolver handing it out, for queue tests without the design library."""

from __future__ import annotations

import hashlib
from typing import Any

from telasto.sim_contract.rig import Type1Rig
from telasto_jobs.errors import JobNotFoundError
from telasto_jobs.resolve import ResolvedRun

CONTACT = dict(
    stiffness_n_per_m=1e6,
    exponent=1.5,
    max_damping_ns_per_m=1e3,
    penetration_depth_m=1e-3,
    mu_static=0.3,
    mu_dynamic=0.2,
    stiction_velocity_m_s=0.01,
    friction_velocity_m_s=0.02,
)
KNOWN_ASSEMBLIES = ("sled", "other", "diverges", "explodes", "slow")


def fake_rig(name: str = "sled") -> Type1Rig:
    wheel = dict(
        role="support_wheel",
        radius_m=0.1,
        count=2,
        mass_kg=1.0,
        inertia_kgm2=0.01,
        bearing_torque_nm=0.1,
        contact=CONTACT,
    )
    return Type1Rig.model_validate(
        dict(
            assembly_name=name,
            assembly_hash=hashlib.sha256(name.encode()).hexdigest(),
            sprocket=dict(
                center=(0.0, 0.0),
                pitch_radius_m=0.1,
                teeth=8,
                mass_kg=3.0,
                inertia_kgm2=0.02,
                knob_radius_m=0.01,
                contact=CONTACT,
            ),
            wheels=[dict(wheel, name="w1", center=(0.5, -0.2)), dict(wheel, name="w2", center=(1.0, -0.2))],
            rail=dict(front=(0.3, -0.3), rear=(1.2, -0.3), front_tip_radius_m=0.1, material="uhmw", contact=CONTACT),
            tensioner=dict(stiffness_n_per_m=1e4, damping_ns_per_m=10.0, travel_m=0.02, target_tension_n=500.0),
            track=dict(
                n_segments=40,
                pitch_m=0.0635,
                width_m=0.38,
                thickness_m=0.01,
                segment_mass_kg=0.1,
                segment_inertia_kgm2=1e-4,
                lug_height_m=0.02,
                connection=dict(
                    longitudinal_poly_n=(1e5,),
                    longitudinal_damping_ns_per_m=10.0,
                    shear_stiffness_n_per_m=1e4,
                    shear_damping_ns_per_m=1.0,
                    bending_poly_nm=(10.0,),
                    bending_damping_nms_per_rad=0.1,
                ),
            ),
            controller=dict(
                p_gain_nm_per_rad_s=10.0,
                i_gain_nm_per_rad=1.0,
                cutoff_frequency_hz=10.0,
                max_power_w=1e5,
                max_engine_torque_nm=500.0,
                max_brake_torque_nm=500.0,
                effective_radius_m=0.1,
            ),
        )
    )


def fake_resolver(_session: Any, assembly: str, revision: int | None) -> ResolvedRun:
    """Every known assembly has revisions 1 and 2 (latest); the hash depends on name and revision."""
    if assembly not in KNOWN_ASSEMBLIES or (revision is not None and revision not in (1, 2)):
        raise JobNotFoundError(f"assembly {assembly!r} revision {revision} does not exist")
    number = revision or 2
    rig = fake_rig(assembly)
    digest = hashlib.sha256(f"{assembly}:{number}".encode()).hexdigest()
    return ResolvedRun(rig=rig.model_dump(mode="json"), revision=number, assembly_hash=digest)
