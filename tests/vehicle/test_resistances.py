"""The resistances a sled meets at speed (aerodynamic drag, ski friction, wet rails) and the launch that lets a
default run settle (docs/vehicle.md, "Launch and steady state" and "Resistances at speed")."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.controller import SpeedController
from telasto.sim.vehicle import snow_kernel as sk
from telasto.sim.vehicle.drive import (
    VehicleDrive,
    default_settings,
    launch_duration_s,
    launch_inertia_kgm2,
    steady_state_check,
)
from telasto.sim.vehicle.ground import snow_params
from telasto.sim.vehicle.recorder import SETTLE_S
from telasto.sim.vehicle.run import simulate_vehicle, total_mass_kg
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import SoftSoil


def test_the_seeded_sled_has_aero_ski_friction_and_wet_rails_on_snow_only() -> None:
    snow, road = seed_vehicle_rig("thesis-sled-snow"), seed_vehicle_rig("thesis-sled")
    assert snow.aero is not None and road.aero is not None
    assert snow.aero.drag_coefficient * snow.aero.frontal_area_m2 == pytest.approx(0.72)
    assert snow.aero.air_density_kg_m3 == pytest.approx(101325 / (287.05 * 263.15), rel=1e-3)  # -10 C
    assert road.aero.air_density_kg_m3 == pytest.approx(1.225)  # ISA sea level
    assert isinstance(snow.terrain, SoftSoil) and snow.terrain.ski_friction_coefficient == pytest.approx(0.05)
    assert snow.track_system.rail.material == "steel-clip-on-uhmwpe-wet"
    assert road.track_system.rail.material == "steel-clip-on-uhmwpe"
    assert snow.track_system.rail.contact.mu_dynamic < road.track_system.rail.contact.mu_dynamic
    on_snow = seed_vehicle_rig("thesis-sled", terrain="fresh-snow")  # --terrain: the snow's rails and air
    assert on_snow.track_system.rail.material == "steel-clip-on-uhmwpe-wet"
    assert on_snow.aero is not None and on_snow.aero.air_density_kg_m3 == pytest.approx(1.341)


def test_ski_friction_is_mu_times_the_ski_load_against_the_motion() -> None:
    rig = seed_vehicle_rig("thesis-sled-snow")
    snow = rig.terrain
    assert isinstance(snow, SoftSoil)
    par, f = snow_params(rig, -100.0), rig.front
    z = snow.surface_z_m - 0.04  # 40 mm deep
    fx, lift, friction = sk.ski_forces(par, f.count, f.ski_width_m, f.ski_length_m, z, -5.0)  # forward
    assert lift > 0
    assert friction == pytest.approx(snow.ski_friction_coefficient * lift, rel=1e-12)  # +x: against -x motion
    no_friction = par.copy()
    no_friction[sk.P_SKI_MU] = 0.0
    compaction, _, zero = sk.ski_forces(no_friction, f.count, f.ski_width_m, f.ski_length_m, z, -5.0)
    assert zero == 0.0 and fx == pytest.approx(compaction + friction, rel=1e-12)
    backwards = sk.ski_forces(par, f.count, f.ski_width_m, f.ski_length_m, z, 5.0)
    assert backwards[2] == pytest.approx(-friction)
    assert sk.ski_forces(par, f.count, f.ski_width_m, f.ski_length_m, z, 0.0)[2] == 0.0  # standing: none


def test_the_launch_feed_forward_is_the_derivative_of_the_target_speed() -> None:
    rig = seed_vehicle_rig("thesis-sled-snow")
    drive = VehicleDrive.for_run(rig, SimSettings(speed_kmh=25.0, end_time_s=12.0, window_s=(9.0, 12.0)))
    c: SpeedController = drive.controller
    assert c.params.step_end_s == pytest.approx(launch_duration_s(rig, 25.0))
    times = np.linspace(0.05, c.params.step_end_s + 0.5, 40)
    numeric = [(c.target_omega_rad_s(t + 1e-5) - c.target_omega_rad_s(t - 1e-5)) / 2e-5 for t in times]
    analytic = [drive.target_accel_rad_s2(t) for t in times]
    assert analytic == pytest.approx(numeric, rel=1e-4, abs=1e-6)
    peak = max(analytic) * rig.track_system.controller.effective_radius_m
    assert peak == pytest.approx(rig.launch.peak_acceleration_m_s2, rel=1e-3)  # the rig's launch limit
    # the inertia the drive accelerates: the whole vehicle at the sprocket radius, plus the belt and the spin
    r = rig.track_system.controller.effective_radius_m
    assert launch_inertia_kgm2(rig) > total_mass_kg(rig) * r * r


def test_a_drifting_window_is_flagged_with_its_figures() -> None:
    steady = steady_state_check([50.0, 50.5, 50.2], [25.0, 25.02, 25.01], 25.0)
    assert steady["window_steady"] is True and steady["steady_reason"] is None
    drifting = steady_state_check([80.0, 60.0, 40.0], [25.0, 25.5, 26.0], 25.0)
    assert drifting["window_steady"] is False
    assert drifting["torque_drift_nm"] == pytest.approx(-40.0)
    assert "torque drift" in drifting["steady_reason"] and "speed drift" in drifting["steady_reason"]
    assert drifting["steady_torque_limit_nm"] == pytest.approx(0.05 * 60.0)
    assert steady_state_check(None, None, 25.0)["window_steady"] is False


@pytest.fixture(scope="module")
def default_snow_run():  # type: ignore[no-untyped-def]
    rig = seed_vehicle_rig("thesis-sled-snow")
    return rig, simulate_vehicle(rig, default_settings(rig, 25.0, SETTLE_S))


@pytest.mark.slow
def test_a_default_25_kmh_snow_run_ends_steady(default_snow_run) -> None:  # type: ignore[no-untyped-def]
    """Issue 16 item 6: the default run settles (was 0-330 Nm over a 6 s run) and says so."""
    _, result = default_snow_run
    s = result.summary
    assert result.status == "succeeded"
    assert s["window_steady"] is True, s["steady_reason"]
    assert abs(s["torque_drift_nm"]) <= s["steady_torque_limit_nm"]
    assert s["mean_speed_kmh"] == pytest.approx(25.0, rel=0.06)  # track speed 25: the snow's negative slip


@pytest.mark.slow
def test_aero_drag_power_is_half_rho_cd_a_v_cubed_and_the_ground_pays_it(default_snow_run) -> None:  # type: ignore[no-untyped-def]
    """At steady speed: the drag power on the chassis is 1/2 rho Cd A v^3 (within 2 %, v the window's speed),
    and Newton horizontally: the ground's net forward force (drawbar pull) carries the drag."""
    rig, result = default_snow_run
    s, series = result.summary, result.series
    window = default_settings(rig, 25.0, SETTLE_S).window_s
    t = series["time_s"]
    inside = (t >= window[0]) & (t <= window[1])
    v = series["vehicle_speed_kmh"][inside] / 3.6
    power = float(np.mean(series["aero_drag_n"][inside] * v))
    aero = rig.aero
    assert aero is not None
    expected = 0.5 * aero.air_density_kg_m3 * aero.drag_coefficient * aero.frontal_area_m2 * float(np.mean(v)) ** 3
    assert power == pytest.approx(expected, rel=0.02)
    v0, v1 = np.interp(window, t, series["vehicle_speed_kmh"]) / 3.6
    inertia_n = total_mass_kg(rig) * (v1 - v0) / (window[1] - window[0])
    assert s["drawbar_pull_n"] - s["aero_drag_n"] == pytest.approx(inertia_n, abs=0.3 * s["aero_drag_n"])


@pytest.mark.slow
def test_the_run_s_ski_friction_is_mu_times_the_ski_load(default_snow_run) -> None:  # type: ignore[no-untyped-def]
    rig, result = default_snow_run
    s = result.summary
    mu = rig.terrain.ski_friction_coefficient  # type: ignore[union-attr]
    assert s["ski_friction_n"] == pytest.approx(mu * s["front_normal_n"], rel=1e-6)
    assert s["front_resistance_n"] > s["ski_friction_n"] > 0  # compaction plus friction
    assert math.isfinite(s["mean_torque_nm"])


def test_the_cli_gives_a_vehicle_its_steady_timing_unless_told_otherwise() -> None:
    import argparse

    from telasto.cli.sim_cmds import make_settings
    from telasto.sim.vehicle.drive import default_timing

    rig = seed_vehicle_rig("thesis-sled-snow")
    base = {"step": None, "integrator": "VelocityVerlet", "connection_law": "isotropic"}
    plain = argparse.Namespace(end_time=None, window=None, **base)
    end, window = default_timing(rig, 25.0, SETTLE_S)
    assert (end, window) == (11.708, (8.708, 11.708))  # 0.5 settle + 5.208 launch + 3 hold + 3 window
    settings = make_settings(plain, 25.0, rig)
    assert (settings.end_time_s, settings.window_s) == (end, window)
    told = make_settings(argparse.Namespace(end_time=6.0, window=None, **base), 25.0, rig)
    assert (told.end_time_s, told.window_s) == (6.0, (4.0, 6.0))
    assert make_settings(plain, 25.0).end_time_s == 9.0  # type 1 (no rig): unchanged
