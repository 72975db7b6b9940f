"""Bump stops and travel stops of the full vehicle (compiled one-sided springs, ``sim/vehicle/limits.py``).

Rear: the thesis' r_bump_stop between the rear arm and the rear swing (Attachment 2: coincident points), a
compression stop along the swing's turn about the arm, closing in the sense that shortens the rear spring.
Front: full-bump and full-rebound stops of the ski/wheel slide along the chassis z axis. Static runs on the
hard road (sprocket held: speed 0).
"""

from __future__ import annotations

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import VehicleRig

from .capture import simulate_keeping_model

ROAD = seed_vehicle_rig("thesis-sled")
STATIC = SimSettings(speed_kmh=0.0, end_time_s=1.0, window_s=(0.8, 1.0))


def _run(rig: VehicleRig):  # type: ignore[no-untyped-def]
    result, model = simulate_keeping_model(rig, STATIC)
    assert result.status == "succeeded"
    return result, model


def test_the_rear_stop_closes_forward_along_the_swing_turn_with_its_clearance() -> None:
    """Rear swing 49 mm below its joint with the arm (hpl_r_swing_u): the stop line is the tangent of that
    turn (nearly along x); in bump the swing's point moves forward (-x) relative to the arm, so the arm's end
    of the line sits ahead of it; free length = lever (0.1 m) - clearance (20 mm, the seeded estimate)."""
    (stop,) = ROAD.stops
    assert (stop.name, stop.sense, stop.body_i, stop.body_j) == ("r_bump_stop", "compression", "r_arm", "r_swing")
    line = np.subtract(stop.i_at, stop.j_at)
    radius = np.subtract(stop.j_at, (1.263117, -0.175645))
    assert np.linalg.norm(line) == pytest.approx(0.1) and abs(line @ radius) < 1e-12
    assert line[0] < -0.099
    assert stop.free_length_m == pytest.approx(0.1 - 0.020)


def test_at_the_static_ride_height_no_stop_pushes() -> None:
    result, _ = _run(ROAD)
    assert result.series["rear_bump_stop_n"][-1] == 0.0 and result.series["front_stop_n"][-1] == 0.0
    assert 0.0 < result.summary["front_travel_mm"] < 1e3 * ROAD.front.bump_travel_m  # type: ignore[operator]


def test_a_loaded_rear_compresses_into_the_bump_stop() -> None:
    """150 kg more at the rear of the tunnel, clearance 2 mm: the rear spring compresses, the stop closes past
    its clearance and pushes with k (closure - clearance) (no damping at rest)."""
    c = ROAD.chassis
    mass = c.mass_kg + 150.0
    cm = ((c.mass_kg * c.cm[0] + 150.0 * 1.2) / mass, (c.mass_kg * c.cm[1] + 150.0 * 0.1) / mass)
    (stop,) = ROAD.stops
    rig = ROAD.model_copy(
        update={
            "chassis": c.model_copy(update={"mass_kg": mass, "cm": cm}),
            "stops": (stop.model_copy(update={"free_length_m": 0.1 - 0.002}),),
        }
    )
    result, model = _run(rig)
    from telasto.sim.engine import exu

    length = model.mbs.GetObjectOutput(model.stops["r_bump_stop"], exu.OutputVariableType.Distance)
    closure = 0.1 - length
    assert result.summary["r_spring_compression_mm"] > 0.0
    assert closure > 0.002
    assert result.series["rear_bump_stop_n"][-1] == pytest.approx(stop.stiffness_n_per_m * (closure - 0.002), rel=0.01)


def test_the_front_bump_stop_takes_the_load_beyond_its_travel() -> None:
    """Bump travel cut to 50 mm: the front sags past it (about 110 mm without the stop), and the stop
    pushes with k (travel - 50 mm)."""
    rig = ROAD.model_copy(update={"front": ROAD.front.model_copy(update={"bump_travel_m": 0.05})})
    result, _ = _run(rig)
    travel = result.series["front_travel_mm"][-1] / 1e3
    assert travel > 0.05
    expected = rig.front.stop_stiffness_n_per_m * (travel - 0.05)
    assert result.series["front_stop_n"][-1] == pytest.approx(expected, rel=0.03)


def test_the_front_rebound_stop_holds_a_ski_pushed_below_its_design_position() -> None:
    """A 3 kN spring preload pushes the ski down harder than the front weighs: it extends to the rebound stop
    (at the design position), which pulls with k x (extension) (negative: rebound)."""
    front = ROAD.front.model_copy(update={"preload_n": 3000.0})
    result, _ = _run(ROAD.model_copy(update={"front": front}))
    travel = result.series["front_travel_mm"][-1] / 1e3
    assert front.rebound_travel_m == 0.0 and travel < 0.0
    assert result.series["front_stop_n"][-1] == pytest.approx(front.stop_stiffness_n_per_m * travel, rel=0.03)
