"""Type 3 on uniform snow in steady state against the analytic track calculation (``telasto.terra``).

Reference: thesis eqs. 5-14 as implemented in ``telasto.terra.performance`` (Bekker sinkage, Bekker's
compaction resistance, Janosi-Hanamoto tractive effort). The model differs from the flat, uniformly loaded
track of the analytic calculation (docs/vehicle.md): its contact is pitched, loaded through wheels and the
rail, and remembers the rut, so the comparisons are brackets with the limit cases named in each test.
"""

from __future__ import annotations

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle.run import simulate_vehicle, total_mass_kg
from telasto.sim_contract.settings import SimSettings
from telasto.terra import relations
from telasto.terra.models import TrackCase
from telasto.terra.performance import track_performance

STEADY = SimSettings(speed_kmh=10.0, end_time_s=7.0, window_s=(5.0, 7.0))
TOW_N = 800.0


@pytest.fixture(scope="module")
def free_run():  # type: ignore[no-untyped-def]
    return simulate_vehicle(seed_vehicle_rig("thesis-sled-snow"), STEADY).summary


@pytest.fixture(scope="module")
def towed_result():  # type: ignore[no-untyped-def]
    return simulate_vehicle(seed_vehicle_rig("thesis-sled-snow", towing_force_n=TOW_N), STEADY)


@pytest.fixture(scope="module")
def towed_run(towed_result):  # type: ignore[no-untyped-def]
    return towed_result.summary


def _analytic(summary: dict, slip: float = 0.0):  # type: ignore[no-untyped-def, type-arg]
    rig = seed_vehicle_rig("thesis-sled-snow")
    case = TrackCase(
        width_m=rig.track_system.track.width_m,
        contact_length_m=summary["contact_length_mm"] / 1000.0,
        load_n=summary["ground_normal_n"],
        slip=min(max(slip, 0.0), 1.0),
        soil=rig.terrain.soil,  # type: ignore[union-attr]
    )
    return rig, track_performance(case)


def test_steady_sinkage_lies_between_the_uniform_and_the_wedge_limit(free_run) -> None:  # type: ignore[no-untyped-def]
    """Uniform pressure (analytic): z0. A rut deepening linearly from the front (terrain memory, pitched
    track): at most (n+1)^(1/n) z0 at the rear. Model's deepest sinkage in [0.9 z0, 1.1 (n+1)^(1/n) z0]."""
    assert free_run["status"] == "succeeded"
    rig, ref = _analytic(free_run)
    n = rig.terrain.soil.n  # type: ignore[union-attr]
    deepest = free_run["max_sinkage_mm"] / 1000.0
    assert 0.9 * ref.sinkage_m <= deepest <= 1.1 * (n + 1) ** (1 / n) * ref.sinkage_m


def test_steady_compaction_resistance_is_bekkers_for_the_rut_it_leaves(free_run) -> None:  # type: ignore[no-untyped-def]
    """Bekker's R_c = b k z^(n+1) / (n+1) is the work of making a rut of depth z: the model's resistance (the
    horizontal part of the pressure on its inclined segments) lies within 20 % of R_c between the analytic
    sinkage and its own deepest sinkage."""
    rig, ref = _analytic(free_run)
    s, b = rig.terrain.soil, rig.track_system.track.width_m  # type: ignore[union-attr]
    deepest = free_run["max_sinkage_mm"] / 1000.0
    upper = float(relations.compaction_resistance_n(deepest, b, s.n, s.kc, s.kphi))
    assert 0.8 * ref.compaction_resistance_n <= free_run["ground_resistance_n"] <= 1.2 * upper


def test_a_towed_sled_obeys_newton_horizontally(towed_result) -> None:  # type: ignore[no-untyped-def]
    """Window means: drawbar pull (ground thrust - track and ski resistance) - aerodynamic drag - towing force
    = M dv/dt, with dv/dt the mean acceleration over the window, within 5 % of the pull."""
    s, series = towed_result.summary, towed_result.series
    assert s["status"] == "succeeded"
    t0, t1 = STEADY.window_s
    v0, v1 = np.interp([t0, t1], series["time_s"], series["vehicle_speed_kmh"]) / 3.6
    inertia_n = total_mass_kg(seed_vehicle_rig("thesis-sled-snow")) * (v1 - v0) / (t1 - t0)
    assert s["drawbar_pull_n"] - s["aero_drag_n"] - TOW_N == pytest.approx(inertia_n, abs=0.05 * TOW_N)


def test_drawbar_pull_rises_with_slip_below_the_analytic_ceiling(free_run, towed_run) -> None:  # type: ignore[no-untyped-def]
    """Shape of the drawbar-pull/slip curve: more pull needs more slip, and the pull stays below the analytic
    ceiling A c + W tan(phi) - R_c (full shear strength over the contact, eq. 13 at slip 1)."""
    assert towed_run["slip"] > free_run["slip"]
    assert towed_run["drawbar_pull_n"] > free_run["drawbar_pull_n"]
    _, ref = _analytic(towed_run, slip=1.0)
    assert towed_run["drawbar_pull_n"] < ref.max_tractive_effort_n - ref.compaction_resistance_n
