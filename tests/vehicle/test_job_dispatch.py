"""A type-2 rig through the job runner's hooks: JSON -> rig -> the vehicle simulation -> storable results."""

from __future__ import annotations

from typing import Any

from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim_contract.settings import SimSettings


def test_a_type2_job_runs_to_a_storable_result() -> None:
    from telasto.jobs_glue import simulate_runner
    from telasto_jobs.runner import build_rig, build_sim_settings
    from telasto_jobs.storage import encode_poses, encode_series

    rig = build_rig(seed_vehicle_rig().model_dump(mode="json"))
    settings = build_sim_settings(SimSettings(speed_kmh=10.0, end_time_s=0.3, window_s=(0.2, 0.3)).model_dump())
    events: list[Any] = []
    result = simulate_runner(rig, settings, events.append)
    assert result.status == "succeeded" and events
    assert set(events[-1].samples) >= {"time_s", "sprocket_torque_nm", "track_speed_kmh"}
    for key in ("mean_torque_nm", "mean_speed_kmh", "power_w", "sim_time_s", "wall_time_s", "steps"):
        assert key in result.summary
    assert encode_series(result.series) and encode_poses(result.pose_times_s, result.poses)
