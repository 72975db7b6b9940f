"""The loss budget (``sim/losses.py``): where the motor's power goes, checked as physics.

- Closure: on the product's thesis sled in steady running the named mechanisms, the kinetic energy's change
  and the remainder add up to the motor power, and the remainder is under 1 % of it (measured -0.16 %,
  25 km/h, window 3.5-5 s), at 80 km/h too (measured 0.04 %; 5.2 % when each law's power is taken at the
  integrator's half-step velocity instead of its work over the step, ``sim/audit_kernel.py``).
- Limit case: with frictionless, undamped contacts and no bearing friction the belt's dampers are the only
  real loss: they take nearly all the motor's power, and halving them lowers it by what the budget says they
  lost. (Not in proportion: a less damped belt vibrates more. A fully undamped belt is chaotic and leaves its
  path within 2 s, docs/physics.md, so its zero torque cannot be run.)
- The kernel's slots agree with an independent per-step audit of the same dampers (``test_power_balance``).
"""

from __future__ import annotations

import pytest
from telasto.library.to_rig import thesis_type1_rig
from telasto.sim.run import simulate
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings
from telasto.studies.compare import budget_difference
from testkit.rigs import contact, thesis_like_rig


def test_budget_of_the_thesis_sled_closes_within_one_percent() -> None:
    summary = simulate(thesis_type1_rig(), SimSettings(speed_kmh=25, end_time_s=5.0, window_s=(3.5, 5.0))).summary
    budget = summary["loss_budget"]
    assert summary["status"] == "succeeded"
    motor = budget["motor_w"]
    assert motor == pytest.approx(summary["power_w"], rel=0.01)  # exact work vs the 200 Hz sampled T * omega
    parts = sum(budget["mechanisms_w"].values()) + budget["stored_change_w"] + budget["remainder_w"]
    assert parts == pytest.approx(motor, rel=1e-12)  # the remainder is what is left, reported
    assert abs(budget["remainder_pct"]) < 1.0, budget
    assert all(w > -0.005 * motor for w in budget["mechanisms_w"].values()), budget  # losses, not sources
    for name in ("belt_bending", "rail:friction", "sprocket:impact", "r_armwheel:bearing_friction"):
        assert budget["mechanisms_w"][name] > 0.001 * motor, name


def test_budget_closes_within_one_percent_at_80_kmh() -> None:
    summary = simulate(thesis_type1_rig(), SimSettings(speed_kmh=80, end_time_s=5.0, window_s=(3.5, 5.0))).summary
    budget = summary["loss_budget"]
    assert summary["status"] == "succeeded"
    assert budget["motor_w"] == pytest.approx(summary["power_w"], rel=0.01)
    assert abs(budget["remainder_pct"]) < 1.0, budget


def _lossless_holders(rig: Type1Rig, belt_damping_factor: float) -> Type1Rig:
    """Frictionless, undamped contacts, no bearing friction, no tensioner damper; belt dampers scaled."""
    elastic = contact(damping=0.0, mu=0.0)
    c = rig.track.connection
    connection = c.model_copy(
        update={
            key: belt_damping_factor * getattr(c, key)
            for key in ("longitudinal_damping_ns_per_m", "shear_damping_ns_per_m", "bending_damping_nms_per_rad")
        }
    )
    return rig.model_copy(
        update={
            "wheels": tuple(w.model_copy(update={"contact": elastic, "bearing_torque_nm": 0.0}) for w in rig.wheels),
            "rail": rig.rail.model_copy(update={"contact": elastic}),
            "sprocket": rig.sprocket.model_copy(update={"contact": elastic}),
            "track": rig.track.model_copy(update={"connection": connection}),
            "tensioner": rig.tensioner.model_copy(update={"damping_ns_per_m": 0.0}),
        }
    )


def test_torque_vanishes_with_the_belt_damping_when_contacts_are_lossless() -> None:
    settings = SimSettings(speed_kmh=10.0, end_time_s=2.4, window_s=(1.6, 2.4))
    runs = {f: simulate(_lossless_holders(thesis_like_rig(), f), settings).summary for f in (1.0, 0.5)}
    assert all(s["status"] == "succeeded" for s in runs.values())
    assert runs[0.5]["mean_torque_nm"] < runs[1.0]["mean_torque_nm"]
    for summary in runs.values():
        budget = summary["loss_budget"]
        belt = sum(w for n, w in budget["mechanisms_w"].items() if n.startswith("belt_"))
        assert belt > 0.9 * budget["motor_w"], budget  # the belt takes it, the elastic contacts almost nothing
    diff = budget_difference(runs[0.5]["loss_budget"], runs[1.0]["loss_budget"])
    assert diff is not None
    belt_change = sum(w for n, w in diff.items() if n.startswith("belt_"))
    assert belt_change == pytest.approx(diff["motor"], rel=0.1)  # the comparison names what changed
