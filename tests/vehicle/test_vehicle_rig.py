"""The full-vehicle rig: resolution from the seed library, placement on the ground, bad input before the run."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from telasto.library.to_vehicle import road_from_file, seed_vehicle_rig
from telasto.sim.vehicle.ground import NoBearingError
from telasto.sim.vehicle.placement import (
    VehicleStartError,
    contact_offset_m,
    ground_height_m,
    place_on_ground,
)
from telasto.sim.vehicle.run import simulate_vehicle
from telasto.sim.wrapper import wrap_track
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import VehicleRig

EXAMPLES = Path(__file__).parents[2] / "backend" / "telasto" / "terra" / "examples"
SETTINGS = SimSettings(speed_kmh=10.0, end_time_s=0.2, window_s=(0.1, 0.2))


def test_thesis_sled_resolves_to_a_type2_vehicle_with_the_linkage() -> None:
    rig = seed_vehicle_rig("thesis-sled")
    assert rig.kind == "type2" and rig.front.kind == "wheels" and rig.terrain.kind == "hard_road"
    assert {b.name for b in rig.linkage} == {"f_arm", "r_arm", "f_swing", "r_swing", "pulltruss", "rails"}
    assert len(rig.joints) == 8  # two arm pivots, four swing joints, the pull truss's two ends
    assert {f.kind for f in rig.forces} == {"spring_damper", "strap"}
    snow = seed_vehicle_rig("thesis-sled-snow")
    assert snow.kind == "type3" and snow.front.kind == "skis" and snow.terrain.kind == "soft_soil"


def test_chassis_lumps_body_and_driver_about_their_common_cm() -> None:
    """Parallel-axis theorem: I = sum(I_i) + sum(m_i d_i^2) about the combined cm (template values)."""
    chassis = seed_vehicle_rig().chassis
    masses, cms = np.array([200.0, 80.0]), np.array([[-0.3, 0.15], [0.45, 0.5]])
    cm = masses @ cms / masses.sum()
    assert chassis.mass_kg == pytest.approx(280.0)
    assert chassis.cm == pytest.approx(tuple(cm))
    assert chassis.inertia_kgm2 == pytest.approx(60.0 + 8.0 + masses @ np.sum((cms - cm) ** 2, axis=1))


def test_the_vehicle_starts_resting_on_the_ground() -> None:
    rig = seed_vehicle_rig()
    wrap = wrap_track(rig.track_system)
    place = place_on_ground(rig, wrap)
    joints = place.points(wrap.joints)
    track_gap = np.min(joints[:, 1] - contact_offset_m(rig) - ground_height_m(rig, joints[:, 0]))
    front = place.point(rig.front.center)
    assert track_gap == pytest.approx(0.0, abs=1e-9)
    assert front[1] - rig.front.radius_m == pytest.approx(rig.terrain.surface_z_m, abs=1e-6)


def test_a_lifted_vehicle_is_refused_before_the_run() -> None:
    rig = seed_vehicle_rig().model_copy(update={"start_height_m": 0.05})
    with pytest.raises(VehicleStartError, match="start_height_m.*does not rest on the ground"):
        simulate_vehicle(rig, SETTINGS)


def _with_soil(rig: VehicleRig, **soil: float) -> VehicleRig:
    terrain = rig.terrain.model_copy(update={"soil": rig.terrain.soil.model_copy(update=soil)})  # type: ignore[union-attr]
    return rig.model_copy(update={"terrain": terrain})


def test_a_snow_without_bearing_capacity_is_refused_before_the_run() -> None:
    rig = seed_vehicle_rig("thesis-sled-snow")
    with pytest.raises(NoBearingError, match="carries no load"):
        simulate_vehicle(_with_soil(rig, kc=-1e6, kphi=0.0), SETTINGS)
    # a snow 1000 times softer: the static sinkage would bury the suspension
    with pytest.raises(NoBearingError, match="cannot carry the vehicle"):
        simulate_vehicle(_with_soil(rig, kc=10.55, kphi=66.08), SETTINGS)


def test_the_adams_flat_road_gives_the_road_height_of_figure_32() -> None:
    rig = road_from_file(seed_vehicle_rig(), str(EXAMPLES / "flat_road.rdf"))
    assert rig.terrain.kind == "hard_road"
    assert [z for _, z in rig.terrain.profile] == pytest.approx([-0.81, -0.81])  # OFFSET Z = -0.81 m


def test_a_road_file_that_does_not_parse_is_refused(tmp_path: Path) -> None:
    bad = tmp_path / "bad.rdf"
    bad.write_text("[NODES\n", encoding="utf-8")
    with pytest.raises(ValueError, match="line 1"):
        road_from_file(seed_vehicle_rig(), str(bad))


def test_the_job_runner_rebuilds_a_vehicle_rig_from_its_json() -> None:
    from telasto_jobs.runner import build_rig

    rig = seed_vehicle_rig()
    assert build_rig(rig.model_dump(mode="json")) == rig
