"""The vehicle's loss budget (issue 16 item 1, types 2 and 3): the parts add up to the motor's power.

Balance: over the window, motor work = the work every force element absorbs + the change of the energy the
system stores (kinetic, gravity, suspension springs; the budget's ``stored_change_w``). The runs use half the
automatic step: the track element accounts its stiff, regularised friction and joint dampers per force call,
which over-counts them by ~2 % at the default step (measured on the 10 km/h snow run: remainder -2.4 % at
1.05e-4 s, +0.06 % at 5e-5 s, the same torque; docs/vehicle.md, "Loss budget").
"""

from __future__ import annotations

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle.run import simulate_vehicle
from telasto.sim_contract.settings import SimSettings

SETTINGS = SimSettings(speed_kmh=10.0, end_time_s=5.5, window_s=(4.5, 5.5), step_s=5e-5)


@pytest.fixture(scope="module", params=["thesis-sled", "thesis-sled-snow"])
def run(request):  # type: ignore[no-untyped-def]
    rig = seed_vehicle_rig(request.param)
    return rig, simulate_vehicle(rig, SETTINGS)


@pytest.mark.slow
def test_the_parts_add_up_to_the_motor_power_within_1_percent(run) -> None:  # type: ignore[no-untyped-def]
    rig, result = run
    budget = result.summary["loss_budget"]
    assert result.status == "succeeded" and budget is not None
    assert budget["motor_w"] == pytest.approx(result.summary["power_w"], rel=0.02)  # torque x omega, sampled
    assert abs(budget["remainder_pct"]) < 1.0, budget
    parts = sum(budget["mechanisms_w"].values()) + budget["stored_change_w"]
    assert budget["remainder_w"] == pytest.approx(budget["motor_w"] - parts)
    names = set(budget["mechanisms_w"])
    assert {"belt_bending", "rail:friction", "sprocket:friction", "aero", "linkage_bushings", "front_damper"} <= names
    ground = {"snow:compaction", "snow:shear", "skis:compaction", "skis:friction", "belly"}
    assert ground <= names if rig.kind == "type3" else {"road:impact", "road:friction"} <= names


@pytest.mark.slow
def test_the_budget_s_resistances_are_their_forces_times_the_speed(run) -> None:  # type: ignore[no-untyped-def]
    """Aero: 1/2 rho Cd A v^3 (v the window's mean speed, 2 %); skis: the ski friction force x the speed."""
    rig, result = run
    s, series, w = result.summary, result.series, SETTINGS.window_s
    mech = s["loss_budget"]["mechanisms_w"]
    inside = (series["time_s"] >= w[0]) & (series["time_s"] <= w[1])
    v = float(np.mean(series["vehicle_speed_kmh"][inside])) / 3.6
    aero = rig.aero
    assert aero is not None
    expected = 0.5 * aero.air_density_kg_m3 * aero.drag_coefficient * aero.frontal_area_m2 * v**3
    assert mech["aero"] == pytest.approx(expected, rel=0.02)
    if rig.kind == "type3":
        assert mech["skis:friction"] == pytest.approx(s["ski_friction_n"] * v, rel=0.02)
        assert mech["snow:compaction"] > 0 and mech["skis:compaction"] > 0
