"""The vehicle's loss budget (issue 16 item 1, types 2 and 3): the parts add up to the motor's power.

Balance: over the window, motor work = the work every force element absorbs + the change of the energy the
system stores (kinetic, gravity, suspension springs; the budget's ``stored_change_w``). The runs use the
automatic step: every force source is accounted at the end of each step with Velocity Verlet's discrete work
h/4 (F(n) + F(n+1)) . (v(n) + v(n+1)) (``sim/vehicle/losses.py``), so the remainder is the belt's and the
contacts' elastic energy change and the conservative forces' trapezoid error: ~0.01 % (docs/vehicle.md, "Loss
budget"; the per-call accounting it replaced left -0.44 % on the road and +1.3 % at 80 km/h on snow). The
third run launches towards 80 km/h: its window (4.5-5.5 s) is inside the launch, where about half the motor's
power goes into stored energy and the high torque makes the friction stick and slip (the steady 80 km/h run
takes ~23 s of simulated time; its figure is in docs/vehicle.md).
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle.run import simulate_vehicle
from telasto.sim_contract.results import SimResult
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import VehicleRig

WINDOW_S = (4.5, 5.5)
STEADY = [("thesis-sled", 10.0), ("thesis-sled-snow", 10.0)]
LAUNCH = [("thesis-sled-snow", 80.0)]


@cache
def _run(assembly: str, speed_kmh: float) -> tuple[VehicleRig, SimResult]:
    """One 5.5 s run at the automatic step (each run once per session: the tests share them)."""
    rig = seed_vehicle_rig(assembly)
    return rig, simulate_vehicle(rig, SimSettings(speed_kmh=speed_kmh, end_time_s=5.5, window_s=WINDOW_S))


@pytest.mark.slow
@pytest.mark.parametrize(("assembly", "speed_kmh"), STEADY + LAUNCH)
def test_the_parts_add_up_to_the_motor_power_within_1_percent(assembly: str, speed_kmh: float) -> None:
    rig, result = _run(assembly, speed_kmh)
    budget: dict[str, Any] = result.summary["loss_budget"]
    assert result.status == "succeeded" and budget is not None
    assert result.summary["step_s"] > 8e-5  # the automatic step, not a refined one
    assert budget["motor_w"] == pytest.approx(result.summary["power_w"], rel=0.02)  # torque x omega, sampled
    assert abs(budget["remainder_pct"]) < 1.0, budget
    parts = sum(budget["mechanisms_w"].values()) + budget["stored_change_w"]
    assert budget["remainder_w"] == pytest.approx(budget["motor_w"] - parts)
    names = set(budget["mechanisms_w"])
    assert {"belt_bending", "rail:friction", "sprocket:friction", "aero", "linkage_bushings", "front_damper"} <= names
    ground = {"snow:compaction", "snow:shear", "skis:compaction", "skis:friction", "belly"}
    assert ground <= names if rig.kind == "type3" else {"road:impact", "road:friction"} <= names


@pytest.mark.slow
@pytest.mark.parametrize(("assembly", "speed_kmh"), STEADY)
def test_the_budget_s_resistances_are_their_forces_times_the_speed(assembly: str, speed_kmh: float) -> None:
    """Aero: 1/2 rho Cd A v^3 (v the window's mean speed, 2 %); skis: the ski friction force x the speed."""
    rig, result = _run(assembly, speed_kmh)
    s, series = result.summary, result.series
    mech = s["loss_budget"]["mechanisms_w"]
    inside = (series["time_s"] >= WINDOW_S[0]) & (series["time_s"] <= WINDOW_S[1])
    v = float(np.mean(series["vehicle_speed_kmh"][inside])) / 3.6
    aero = rig.aero
    assert aero is not None
    expected = 0.5 * aero.air_density_kg_m3 * aero.drag_coefficient * aero.frontal_area_m2 * v**3
    assert mech["aero"] == pytest.approx(expected, rel=0.02)
    if rig.kind == "type3":
        assert mech["skis:friction"] == pytest.approx(s["ski_friction_n"] * v, rel=0.02)
        assert mech["snow:compaction"] > 0 and mech["skis:compaction"] > 0
