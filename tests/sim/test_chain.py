"""The segment-connection formulations (sim/chain.py) and the step-independent damping cap (sim/model.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.library.to_rig import thesis_type1_rig
from telasto.sim.chain import isotropic_stiffness_n_per_m, operating_tension_n
from telasto.sim.engine import exu
from telasto.sim.model import automatic_step_s, build_model, effective_law
from telasto.sim.refine import refined_rig
from telasto.sim.run import simulate
from telasto.sim.wrapper import static_stretch_m, wrap_track
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings
from testkit.rigs import thesis_like_rig


def settings(**kwargs: object) -> SimSettings:
    base: dict[str, object] = {"speed_kmh": 10.0, "end_time_s": 2.2, "window_s": (1.4, 2.2)}
    return SimSettings(**(base | kwargs))


def test_isotropic_stiffness_is_the_polynomial_secant_at_the_operating_tension(rig: Type1Rig) -> None:
    law, _ = effective_law(rig, settings())
    tension = operating_tension_n(rig, settings())
    mass_per_m = rig.track.segment_mass_kg / rig.track.pitch_m
    assert tension == pytest.approx(rig.tensioner.target_tension_n + mass_per_m * (10.0 / 3.6) ** 2)
    k = isotropic_stiffness_n_per_m(law, tension)
    # the linear spring carries the same tension at the same stretch as the Table 1 polynomial
    assert k * static_stretch_m(law.longitudinal_poly_n, tension) == pytest.approx(tension, rel=1e-6)
    assert isotropic_stiffness_n_per_m(law, 0.0) == law.longitudinal_poly_n[0]


def test_bending_springs_carry_the_wrap_kink_and_nothing_on_straight_runs(rig: Type1Rig) -> None:
    """At t = 0 each bending spring's moment is k_bend x (angle between its two segments), sign included
    (the Exudyn-item joints; the compiled element's springs: the test below)."""
    built = build_model(rig, settings(track_element="exudyn"))
    mbs = built.mbs
    poses = built.wrap.segment_poses
    n = len(poses)
    kinks = [math.remainder(poses[(k + 1) % n][2] - poses[k][2], 2 * math.pi) for k in range(n)]
    moments = [
        float(mbs.GetObjectOutput(i, exu.OutputVariableType.Force))
        for i in range(mbs.systemData.NumberOfObjects())
        if mbs.GetObject(i)["objectType"] == "ConnectorCoordinateSpringDamper"
    ]
    k_bend = rig.track.connection.bending_poly_nm[0]
    assert len(moments) == n
    assert moments == pytest.approx([k_bend * a for a in kinks], abs=1e-9)
    assert any(abs(a) < 1e-9 for a in kinks) and any(abs(a) > 0.1 for a in kinks)  # both kinds are present


def test_compiled_bending_springs_see_the_wrap_kink(rig: Type1Rig) -> None:
    """The compiled element's bending spring acts on the relative angle plus its offset: at the wrapped start
    that is the kink between neighbours (zero on straight runs), with the loop's 2 pi removed."""
    built = build_model(rig, settings())
    element = built.general_contact
    angles = np.array(built.wrap.segment_poses)[:, 2]
    n = len(angles)
    kinks = [math.remainder(angles[(k + 1) % n] - angles[k], 2 * math.pi) for k in range(n)]
    seen = element.ref[element.seg[np.arange(1, n + 1) % n], 2] - element.ref[element.seg, 2] + element.bend_offsets
    assert seen == pytest.approx(kinks, abs=1e-12)
    assert any(abs(a) < 1e-9 for a in kinks) and any(abs(a) > 0.1 for a in kinks)


def test_the_damping_cap_does_not_follow_the_step(rig: Type1Rig) -> None:
    """Halving the step must not double the capped damping, or a convergence check measures the damping."""
    auto = automatic_step_s(rig, settings())
    law_auto, notes = effective_law(rig, settings())
    law_half, _ = effective_law(rig, settings(step_s=auto / 2))
    law_double, _ = effective_law(rig, settings(step_s=auto * 2))
    law_quadruple, _ = effective_law(rig, settings(step_s=auto * 4))
    capped = [note.split()[1] for note in notes]  # "connection <field> capped at ..."
    assert capped  # the thesis-like damping is capped at all
    assert law_half == law_auto == law_double  # twice the step still allows the same damper
    for name in capped:  # beyond that the explicit limit at the run's own step lowers the cap, in proportion
        assert getattr(law_quadruple, name) == pytest.approx(getattr(law_auto, name) / 2)


@pytest.mark.parametrize("formulation", ["linear", "polynomial"])
def test_the_fast_formulation_agrees_with_the_joint_frame_ones_at_low_speed(formulation: str) -> None:
    """At 10 km/h the stretch stays small (tens of micrometres): every formulation gives the same torque."""
    results = {
        law: simulate(thesis_like_rig(), settings(connection_law=law)).summary for law in ("isotropic", formulation)
    }
    assert all(r["status"] == "succeeded" for r in results.values())
    fast, reference = (results[k]["mean_torque_nm"] for k in ("isotropic", formulation))
    assert fast == pytest.approx(reference, rel=0.05)


def test_recorded_tension_uses_the_stiffness_the_model_uses(rig: Type1Rig) -> None:
    built = build_model(rig, settings())
    stretch = np.array([1e-4, 2e-4])
    k = isotropic_stiffness_n_per_m(built.law, operating_tension_n(rig, settings()))
    assert built.connection_force_n(stretch) == pytest.approx(k * stretch)
    poly = build_model(rig, settings(connection_law="polynomial"))
    assert poly.connection_force_n(stretch) == pytest.approx([poly.law.longitudinal_force_n(u) for u in stretch])


def _wrapped_bending_energy_j(rig: Type1Rig) -> float:
    """Elastic energy of the bending springs at the wrapped pose, sum k_b phi^2 / 2 over the joints (J)."""
    angles = np.array(wrap_track(rig).segment_poses)[:, 2]
    kinks = np.array([math.remainder(d, 2 * math.pi) for d in np.roll(angles, -1) - angles])
    return 0.5 * rig.track.connection.bending_poly_nm[0] * float(np.sum(kinks**2))


def knob_thesis_rig():  # type: ignore[no-untyped-def]
    """The seeded sled on the former 12 mm knob teeth: a finer belt needs them (``refine.refined_rig``)."""
    seeded = thesis_type1_rig()
    knobs = seeded.sprocket.model_copy(update={"tooth": None, "knob_radius_m": 0.012})
    return seeded.model_copy(update={"sprocket": knobs})


def test_a_finer_belt_is_the_same_belt_and_its_bending_converges() -> None:
    """n bodies per pitch keep the belt's mass, length and stretch under tension; the bending energy of the
    wrapped polygon rises towards the continuous belt's sum EI L_arc / (2 R^2) (EI = b1 p) with differences
    that shrink (1, 2, 4, 8 bodies per pitch)."""
    rig = knob_thesis_rig()
    energies = []
    for n in (1, 2, 4, 8):
        fine = refined_rig(rig, n)
        assert fine.track.n_segments * fine.track.segment_mass_kg == pytest.approx(48 * 0.32)
        assert fine.track.n_segments * fine.track.pitch_m == pytest.approx(rig.track.n_segments * rig.track.pitch_m)
        tension = rig.tensioner.target_tension_n
        belt_stretch = fine.track.n_segments * static_stretch_m(fine.track.connection.longitudinal_poly_n, tension)
        assert belt_stretch == pytest.approx(48 * static_stretch_m(rig.track.connection.longitudinal_poly_n, tension))
        energies.append(_wrapped_bending_energy_j(fine))
    path = wrap_track(rig).path
    ei = rig.track.connection.bending_poly_nm[0] * rig.track.pitch_m
    continuous = sum(ei * p.length_m / (2 * p.radius_m**2) for p in path.pieces if p.is_arc)
    steps = np.diff(energies)
    assert np.all(steps > 0) and np.all(steps[1:] < steps[:-1])
    assert energies[-1] < continuous


def test_only_the_pitch_joints_of_a_finer_belt_meet_the_teeth() -> None:
    """With 2 bodies per pitch every second joint sits where a tooth is: those joints skip the teeth (else the
    wrapped joints would overlap them and the build would be refused). The tooth profile needs whole pitches
    (its tooth sits in the segment's tooth hole), so a finer belt runs on knob teeth."""
    with pytest.raises(ValueError, match="bodies_per_pitch > 1 needs knob teeth"):
        build_model(thesis_type1_rig(), settings(bodies_per_pitch=2))
    built = build_model(knob_thesis_rig(), settings(bodies_per_pitch=2))
    element = built.general_contact
    assert built.rig.track.n_segments == 96 and built.rig.track.drive_every == 2
    assert element.sphere[2] == 2 and element.sphere[3] == len(built.rig.wheels) + 1  # wheels and rim only
