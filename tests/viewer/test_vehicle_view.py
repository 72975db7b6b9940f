"""The full-vehicle 3D view: poses recorded by a short vehicle run, their streaming and storage, the scene.

One short run of the seeded thesis sled on the road (0.4 s simulated, ~1.5 CPU s) is shared by the tests.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
import viser
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle.run import simulate_vehicle
from telasto.sim.wrapper import wrap_track
from telasto.sim_contract.results import SimResult
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import VehicleRig
from telasto.viewer.runs import RunRecord
from telasto.viewer.vehicle import geometry as vg
from telasto.viewer.vehicle import ground as vehicle_ground
from telasto.viewer.vehicle.scene import VehicleScene
from testkit.browser_tools import free_port

END_S = 0.4


@dataclass
class Run:
    rig: VehicleRig
    result: SimResult
    events: list[Any]


@pytest.fixture(scope="module")
def run() -> Run:
    rig = seed_vehicle_rig("thesis-sled")
    events: list[Any] = []
    settings = SimSettings(speed_kmh=10.0, end_time_s=END_S, window_s=(0.3, END_S))
    result = simulate_vehicle(rig, settings, events.append)
    assert result.status == "succeeded"
    return Run(rig, result, events)


@pytest.fixture(scope="module")
def server() -> Iterator[viser.ViserServer]:
    handle = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    yield handle
    handle.stop()


def _body(result: SimResult, frame: int) -> dict[str, np.ndarray]:
    return {name: result.body_poses[frame, k] for k, name in enumerate(result.body_names)}


def test_a_vehicle_run_records_segment_and_body_poses(run: Run) -> None:
    r, n = run.result, run.rig.track_system.track.n_segments
    m = len(r.pose_times_s)
    assert abs(m - END_S * 30) <= 1 and np.all(np.diff(r.pose_times_s) > 0)
    assert r.poses.shape == (m, n, 3) and r.body_poses.shape == (m, len(r.body_names), 3)
    assert r.body_names == vg.body_names(run.rig)  # the order the viewer assumes before any frame came
    # the chassis angle is the recorded pitch (both sampled at the same steps)
    t, pitch = r.series["time_s"], r.series["pitch_deg"]
    chassis = np.degrees(r.body_poses[:, r.body_names.index("chassis"), 2])
    assert np.allclose(chassis, np.interp(r.pose_times_s, t, pitch), atol=1e-9)
    assert np.ptp(chassis) > 0.1  # the sled settles and pitches: not a frozen copy of the start pose


def test_body_poses_are_the_placed_start_and_keep_the_joints_together(run: Run) -> None:
    r, rig = run.result, run.rig
    wrap = wrap_track(rig.track_system)
    segments, start = vehicle_ground.start_poses(rig, wrap)
    first = _body(r, 0)  # the first step: still the start pose
    for name, pose in start.items():
        assert np.allclose(first[name], pose, atol=1e-4), name
    assert np.allclose(r.poses[0], segments, atol=1e-4)
    refs = vg.references(rig, wrap)
    last = _body(r, -1)
    for joint in rig.joints:  # each joint's point seen from both of its bodies: the bushings are stiff
        ends = [vg.world_points(last[b], np.subtract(joint.at, refs[b]))[0] for b in (joint.body_i, joint.body_j)]
        assert np.linalg.norm(ends[0] - ends[1]) < 2e-3, joint.name


def test_progress_events_carry_the_poses_with_their_bodies(run: Run) -> None:
    r = run.result
    poses = [e.poses for e in run.events]
    assert all(p["body_names"] == r.body_names for p in poses)
    times = [t for p in poses for t in p["times_s"]]
    bodies = np.array([b for p in poses for b in p["bodies"]])
    frames = np.array([f for p in poses for f in p["frames"]])
    count = len(times)
    assert count >= len(r.pose_times_s) - 2  # the last frames may come after the last event
    assert np.allclose(times, r.pose_times_s[:count]) and np.allclose(bodies, r.body_poses[:count])
    assert np.allclose(frames, r.poses[:count])


def test_the_worker_streams_and_stores_the_body_poses(run: Run) -> None:
    from telasto_jobs.storage import encode_poses, read_table
    from telasto_jobs.streaming import ProgressPublisher

    class Never:
        def should_stop(self) -> bool:
            return False

    publisher = ProgressPublisher(None, 1, "test", 1e9, Never())  # type: ignore[arg-type]  # never flushes
    for event in run.events:
        publisher.on_progress(event)
    data = dict(publisher.pending_events())["poses"]
    assert data["body_names"] == run.result.body_names
    assert len(data["bodies"]) == len(data["times_s"]) == len(data["frames"])
    r = run.result
    table = read_table(encode_poses(r.pose_times_s, r.poses, r.body_names, r.body_poses))
    segment = np.asarray(table.column("segment").to_numpy())
    assert (segment >= 0).sum() == r.poses.shape[0] * r.poses.shape[1]
    bodies = table.filter(table.column("segment").to_numpy() < 0)
    assert bodies.column("body").to_pylist()[: len(r.body_names)] == r.body_names
    assert np.allclose(bodies.column("angle_rad").to_numpy().reshape(r.body_poses.shape[:2]), r.body_poses[:, :, 2])


def test_the_run_record_keeps_the_bodies_of_each_frame(run: Run) -> None:
    record = RunRecord(job_id="9")
    for seq, event in enumerate(run.events, start=1):
        record.apply_event({"seq": seq, "kind": "poses", "data": event.poses})
    assert record.body_names == run.result.body_names and len(record.body_frames) == len(record.frames)
    bodies = record.bodies_at(len(record.frames) - 1)
    assert set(bodies) == set(run.result.body_names) and bodies["chassis"].shape == (3,)
    assert RunRecord(job_id="1").bodies_at(0) == {}


def test_the_road_scene_has_the_assembly_nodes_and_follows_the_chassis(run: Run, server: viser.ViserServer) -> None:
    scene = VehicleScene(server.scene)
    scene.show(run.rig, wrap_track(run.rig.track_system), travel_m=5.0)
    names = set(scene.node_names)
    expected = {
        "/chassis",
        "/rear_suspension/f_arm",
        "/rear_suspension/rails/slide_rails",
        "/drive_sprocket",
        "/rear_suspension/r_wheel",
        "/rear_suspension/springs",
        "/front_suspension/uprights",
        "/front_suspension/wheels",
        "/track/segments",
        "/ground/road",
        "/ground/markings",
    }
    assert expected <= names and "/ground/rut" not in names
    r = run.result
    bodies = _body(r, -1)
    moved = {**bodies, "chassis": bodies["chassis"] + np.array([-0.5, 0.0, 0.0])}  # 0.5 m further forward
    scene.move(r.poses[-1], moved)
    handles = server.scene._handle_from_node_name  # noqa: SLF001 - the scene's own node table
    chassis, road = handles["/chassis"], handles["/ground"]
    x0 = vehicle_ground.start_poses(run.rig, wrap_track(run.rig.track_system))[1]["chassis"][0]
    assert np.allclose(chassis.position, [x0, 0.0, bodies["chassis"][1]], atol=1e-6)  # followed: stays put
    assert np.allclose(road.position, [x0 - moved["chassis"][0], 0.0, 0.0], atol=1e-6)  # the road moves past
    angle = bodies["chassis"][2]
    assert np.allclose(chassis.wxyz, [np.cos(angle / 2), 0.0, -np.sin(angle / 2), 0.0], atol=1e-6)
    scene.follow = False
    scene.move(r.poses[-1], moved)
    assert np.isclose(chassis.position[0], moved["chassis"][0]) and np.allclose(road.position, 0.0)
    scene.clear()
    assert scene.node_names == []


def test_the_snow_scene_draws_skis_and_presses_the_rut(server: viser.ViserServer) -> None:
    rig = seed_vehicle_rig("thesis-sled-snow")
    wrap = wrap_track(rig.track_system)
    scene = VehicleScene(server.scene)
    scene.show(rig, wrap, travel_m=5.0)
    assert {"/ground/snow", "/ground/rut", "/front_suspension/uprights/skis"} <= set(scene.node_names)
    assert "/front_suspension/wheels" not in scene.node_names
    segments, _ = vehicle_ground.start_poses(rig, wrap)
    sunk = segments - np.array([0.0, 0.08, 0.0])  # the whole belt 80 mm into the snow
    assert scene.update_rut([segments, sunk], 1, force=True)
    tracker = vehicle_ground.RutTracker.for_rig(rig, -10.0, 3.0)
    tracker.advance([sunk], 0)
    xs, top = tracker.profile()
    deepest = float(top.min())
    assert rig.terrain.surface_z_m - 0.09 < deepest < rig.terrain.surface_z_m - 0.07
    assert top[0] == top[-1] == rig.terrain.surface_z_m  # untouched snow ahead of and behind the sled
    tracker.advance([sunk], -1)  # back before the first frame: the rut starts over
    assert tracker.profile()[1].min() == rig.terrain.surface_z_m
    scene.clear()


def test_travel_from_job_settings() -> None:
    assert vehicle_ground.travel_m({"speed_kmh": 36.0, "end_time_s": 2.0}) == pytest.approx(25.0)
    assert vehicle_ground.travel_m({"speed_schedule": [[0, 0], [1, 72.0]], "end_time_s": 1.0}) == pytest.approx(25.0)
