"""Static equilibrium of the full vehicle resting on the hard road and on snow (sprocket held, speed 0)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle.run import simulate_vehicle
from telasto.sim_contract.settings import SimSettings
from telasto.terra import relations

STATIC = SimSettings(speed_kmh=0.0, end_time_s=1.5, window_s=(1.0, 1.5))


@pytest.fixture(scope="module")
def road_result():  # type: ignore[no-untyped-def]
    return simulate_vehicle(seed_vehicle_rig("thesis-sled"), STATIC)


def test_the_road_carries_the_weight(road_result) -> None:  # type: ignore[no-untyped-def]
    """Vertical balance: track + front ground forces = total weight, within 2 % (window mean at rest)."""
    s = road_result.summary
    assert s["status"] == "succeeded"
    assert s["ground_normal_n"] + s["front_normal_n"] == pytest.approx(s["weight_n"], rel=0.02)
    assert abs(s["mean_speed_kmh"]) < 0.1  # the held sprocket and road friction keep it standing


def test_the_front_suspension_spring_balances_its_wheel_load(road_result) -> None:  # type: ignore[no-untyped-def]
    """Front wheel: road force = wheel rate x travel + preload + unsprung weight (1 %, the pitch is ~2 deg)."""
    rig = seed_vehicle_rig("thesis-sled")
    s, f = road_result.summary, rig.front
    spring = f.wheel_rate_n_per_m * s["front_travel_mm"] / 1000.0 + f.preload_n
    assert s["front_normal_n"] == pytest.approx(spring + f.mass_kg * rig.track_system.gravity_m_s2, rel=0.01)


def test_the_rear_linkage_moves_under_load_within_its_travel(road_result) -> None:  # type: ignore[no-untyped-def]
    """The rear springs change length when the vehicle settles (the stiff-bushing linkage is not locked) and
    stay far from the ends of any plausible travel (60 mm)."""
    s = road_result.summary
    changes = [abs(s[k]) for k in ("f_spring_compression_mm", "r_spring_compression_mm")]
    assert max(changes) > 1.0 and max(changes) < 60.0
    assert math.isfinite(s["pitch_deg"])


def test_static_sinkage_on_snow_lies_between_the_bekker_limits() -> None:
    """Snow at rest: p = k z^n on the contact. A uniformly loaded flat track sinks z0 = (W / (b l k))^(1/n);
    a contact whose sinkage grows linearly from zero (pitched) sinks at most (n+1)^(1/n) z0 at its deepest.
    The deepest sinkage of the model must lie in [0.9 z0, 1.1 (n+1)^(1/n) z0] (10 % for the discrete
    segments), with W and l the model's track load and contact length."""
    rig = seed_vehicle_rig("thesis-sled-snow")
    res = simulate_vehicle(rig, STATIC)
    s, soil, b = res.summary, rig.terrain.soil, rig.track_system.track.width_m  # type: ignore[union-attr]
    assert s["status"] == "succeeded"
    assert s["ground_normal_n"] + s["front_normal_n"] == pytest.approx(s["weight_n"], rel=0.03)
    pressure = s["ground_normal_n"] / (b * s["contact_length_mm"] / 1000.0)
    z0 = float(relations.bekker_sinkage_m(pressure, b, soil.n, soil.kc, soil.kphi))
    deepest = s["max_sinkage_mm"] / 1000.0
    assert 0.9 * z0 <= deepest <= 1.1 * (soil.n + 1) ** (1 / soil.n) * z0
    assert np.isfinite(res.series["pitch_deg"]).all()
