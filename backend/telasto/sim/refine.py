"""A finer belt: each pitch of the track cut into n rigid bodies (issue 16 item 5, docs/physics.md 3b).

One rigid body per pitch makes the belt a polygon that kinks 68 deg round a 60 mm wheel. With n bodies per
pitch the same belt (mass, length, stiffness per unit length) kinks n times less per joint: N n bodies of pitch
p / n and mass m / n; every connection law scaled as n springs in series per pitch (the longitudinal
polynomial F(u) = sum k_i u^i becomes sum k_i n^i u^i in the sub-joint's stretch, shear and bending stiffness
and every damping times n, the valid stretch / n); the inertia is the slab's, (m / n) ((p / n)^2 + t^2) / 12,
scaled from the rig's. Only every n-th joint, the belt's pitch joint, meets the sprocket teeth
(``Track.drive_every``); the others meet the wheels, the sprocket rim and the rail.
"""

from __future__ import annotations

from telasto.sim_contract.rig import Type1Rig


def refined_rig(rig: Type1Rig, bodies_per_pitch: int) -> Type1Rig:
    """The rig with ``bodies_per_pitch`` rigid bodies per pitch of its track (the rig itself for 1)."""
    n = bodies_per_pitch
    if n == 1:
        return rig
    if rig.sprocket.tooth is not None:  # the tooth hole sits mid-pitch, where a finer belt has a joint
        raise ValueError(
            "bodies_per_pitch > 1 needs knob teeth: the sprocket's tooth profile meets a segment's tooth hole, "
            "which a finer belt cuts in two"
        )
    tr, c = rig.track, rig.track.connection
    p, t = tr.pitch_m, tr.thickness_m
    connection = c.model_copy(
        update={
            "longitudinal_poly_n": tuple(k * n ** (i + 1) for i, k in enumerate(c.longitudinal_poly_n)),
            "longitudinal_damping_ns_per_m": c.longitudinal_damping_ns_per_m * n,
            "shear_stiffness_n_per_m": c.shear_stiffness_n_per_m * n,
            "shear_damping_ns_per_m": c.shear_damping_ns_per_m * n,
            "bending_poly_nm": tuple(b * n ** (i + 1) for i, b in enumerate(c.bending_poly_nm)),
            "bending_damping_nms_per_rad": c.bending_damping_nms_per_rad * n,
            "longitudinal_valid_stretch_m": (
                None if c.longitudinal_valid_stretch_m is None else c.longitudinal_valid_stretch_m / n
            ),
        }
    )
    inertia = tr.segment_inertia_kgm2 / n * ((p / n) ** 2 + t**2) / (p**2 + t**2)
    track = tr.model_copy(
        update={
            "n_segments": tr.n_segments * n,
            "pitch_m": p / n,
            "segment_mass_kg": tr.segment_mass_kg / n,
            "segment_inertia_kgm2": inertia,
            "connection": connection,
            "drive_every": tr.drive_every * n,
        }
    )
    return rig.model_copy(update={"track": track})
