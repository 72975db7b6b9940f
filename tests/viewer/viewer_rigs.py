"""Test data for the viewer tests: a type-1 rig after the thesis hardpoints and a synthetic wrapped belt."""

from __future__ import annotations

import numpy as np
from telasto.sim_contract.rig import Type1Rig

CONTACT = {
    "stiffness_n_per_m": 1e6,
    "exponent": 1.5,
    "max_damping_ns_per_m": 1e3,
    "penetration_depth_m": 1e-3,
    "mu_static": 0.3,
    "mu_dynamic": 0.2,
    "stiction_velocity_m_s": 0.01,
    "friction_velocity_m_s": 0.05,
}


def _wheel(name: str, role: str, center: tuple[float, float], radius: float, count: int = 2) -> dict:
    return {
        "name": name,
        "role": role,
        "center": center,
        "radius_m": radius,
        "count": count,
        "mass_kg": 1.0,
        "inertia_kgm2": 0.01,
        "bearing_torque_nm": 0.1,
        "on_tensioner": role == "rear_idler",
        "contact": CONTACT,
    }


def make_rig(**overrides: object) -> Type1Rig:
    """A rig close to the thesis sled (Attachment 2 hardpoints, mm -> m)."""
    data: dict = {
        "assembly_name": "test_sled",
        "sprocket": {
            "center": (0.0193, -0.0087),
            "pitch_radius_m": 0.1,
            "teeth": 8,
            "mass_kg": 5.0,
            "inertia_kgm2": 0.05,
            "knob_radius_m": 0.012,
            "contact": CONTACT,
        },
        "wheels": [
            _wheel("front_wheel", "front_wheel", (0.1227, -0.1851), 0.07),
            _wheel("f_supportwheel", "support_wheel", (0.4332, -0.1935), 0.07),
            _wheel("r_supportwheel", "support_wheel", (1.2641, -0.1948), 0.07),
            _wheel("rear_idler", "rear_idler", (1.431, -0.2113), 0.09, count=3),
        ],
        "rail": {
            "front": (0.25, -0.2666),
            "rear": (1.43, -0.2666),
            "front_tip_radius_m": 0.12,
            "material": "uhmw",
            "contact": CONTACT,
        },
        "tensioner": {
            "stiffness_n_per_m": 1e5,
            "damping_ns_per_m": 100.0,
            "travel_m": 0.03,
            "target_tension_n": 500,
        },
        "track": {
            "n_segments": 48,
            "pitch_m": 0.0726,
            "width_m": 0.38,
            "thickness_m": 0.012,
            "segment_mass_kg": 0.3,
            "segment_inertia_kgm2": 1e-4,
            "lug_height_m": 0.025,
            "connection": {
                "longitudinal_poly_n": (1e6,),
                "longitudinal_damping_ns_per_m": 100.0,
                "shear_stiffness_n_per_m": 1e5,
                "shear_damping_ns_per_m": 10.0,
                "bending_poly_nm": (10.0,),
                "bending_damping_nms_per_rad": 0.1,
            },
        },
        "controller": {
            "p_gain_nm_per_rad_s": 10.0,
            "i_gain_nm_per_rad": 1.0,
            "cutoff_frequency_hz": 10.0,
            "max_power_w": 2e4,
            "max_engine_torque_nm": 300.0,
            "max_brake_torque_nm": 300.0,
            "effective_radius_m": 0.1,
        },
    }
    data.update(overrides)
    return Type1Rig.model_validate(data)


def stadium_poses(n: int = 48, length: float = 1.2, radius: float = 0.12) -> np.ndarray:
    """N segment poses (x, z, angle) evenly around a stadium loop, travelling clockwise seen from +y."""
    straight = length
    perimeter = 2 * straight + 2 * np.pi * radius
    poses = []
    for s in np.linspace(0.0, perimeter, n, endpoint=False):
        if s < straight:  # lower run, moving rearward (+x)
            poses.append((s, -radius, 0.0))
        elif s < straight + np.pi * radius:
            a = (s - straight) / radius
            poses.append((straight + radius * np.sin(a), -radius * np.cos(a), a))
        elif s < 2 * straight + np.pi * radius:
            poses.append((straight - (s - straight - np.pi * radius), radius, np.pi))
        else:
            a = (s - 2 * straight - np.pi * radius) / radius
            poses.append((-radius * np.sin(a), radius * np.cos(a), np.pi + a))
    return np.array(poses)
