"""Server limits: job submissions per user per minute (429 + Retry-After), simulated time per job, study size,
wall time per job (enforced by the worker), and the audit of who submitted and cancelled a job."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from sqlalchemy import Engine
from telasto.api.deps import SubmissionLimiter
from telasto.db.models_jobs import Job
from telasto.db.session import session_factory
from telasto.errors import describe
from telasto_jobs.db import utcnow
from telasto_jobs.worker import WorkerConfig, execute_job

from .rules import STUDY
from .world import RUN, World, build_world


def test_submissions_over_the_rate_get_429_with_retry_after(seeded_sqlite_engine: Engine, tmp_path: Path) -> None:
    world = build_world(seeded_sqlite_engine, tmp_path, max_submissions_per_minute=3)
    member, owner = world.client("member"), world.client("owner")
    body = {**RUN, "assembly": world.name("assemblies")}
    statuses = [member.post("/api/jobs", params={"project": "p1"}, json=body).status_code for _ in range(4)]
    assert statuses == [202, 202, 202, 429]
    refused = member.post("/api/jobs", params={"project": "p1"}, json=body)
    assert refused.status_code == 429 and 1 <= int(refused.headers["retry-after"]) <= 60
    assert "per minute" in describe(refused.json()["detail"])
    assert member.post("/api/studies", params={"project": "p1"}, json=STUDY).status_code == 429  # a study counts
    # olga made a job and a study while the world was built: one more, then she is refused too
    assert [owner.post("/api/jobs", params={"project": "p1"}, json=body).status_code for _ in range(2)] == [202, 429]
    assert world.client("viewer").get("/api/jobs", params={"project": "p1"}).status_code == 200  # reads unlimited


def test_the_rate_window_slides() -> None:
    limiter = SubmissionLimiter(per_minute=2)
    assert [limiter.retry_after("a", now=t) for t in (0.0, 1.0)] == [0.0, 0.0]
    assert limiter.retry_after("a", now=30.0) == 30.0  # the first one leaves the window at t = 60
    assert limiter.retry_after("b", now=30.0) == 0.0  # per user
    assert limiter.retry_after("a", now=60.5) == 0.0


def test_simulated_time_and_study_size_limits(seeded_sqlite_engine: Engine, tmp_path: Path) -> None:
    world = build_world(seeded_sqlite_engine, tmp_path, max_end_time_s=5.0, max_study_jobs=2)
    member = world.client("member")
    long_run = {**RUN, "assembly": world.name("assemblies"), "end_time_s": 6.0}
    refused = member.post("/api/jobs", params={"project": "p1"}, json=long_run)
    assert refused.status_code == 422 and describe(refused.json()["detail"]).startswith("end_time_s:")
    big = {**STUDY, "speeds_kmh": [10, 20, 30], "confirm": True}
    too_big = member.post("/api/studies", params={"project": "p1"}, json=big)
    assert too_big.status_code == 422 and "n_jobs: 3 jobs is more than the 2" in str(too_big.json()["detail"])
    long_study = {**STUDY, "settings": {"end_time_s": 6.0, "window_s": [1.0, 6.0]}}
    assert member.post("/api/studies", params={"project": "p1"}, json=long_study).status_code == 422
    assert member.get("/api/studies", params={"project": "p1"}).json()["total"] == 1  # nothing half-written


def test_who_submitted_and_who_cancelled_is_recorded(world: World) -> None:
    job_id = world.new_job()
    cancelled = world.client("member").post(f"/api/jobs/{job_id}/cancel").json()
    assert (cancelled["submitted_by"], cancelled["cancelled_by"], cancelled["state"]) == ("olga", "mia", "cancelled")
    assert cancelled["cancelled_at"] >= cancelled["created_at"]
    revisions = (
        world.client("viewer")
        .get(f"/api/materials/{world.name('materials')}/revisions", params={"project": "p1"})
        .json()["items"]
    )
    assert [(r["revision"], r["created_by"]) for r in revisions] == [(1, "olga")]


def _slow_runner(rig: Any, settings: Any, on_progress: Any) -> Any:
    """Reports progress every 10 ms of wall time for up to 5 s, stopping when the callback says so."""
    for step in range(500):
        if on_progress(_Event(step * 0.1)) is False:
            return _Result("cancelled")
        time.sleep(0.01)
    return _Result("succeeded")


class _Event:
    def __init__(self, t: float) -> None:
        self.sim_time_s, self.fraction, self.wall_time_s = t, t / 50.0, 0.0
        self.samples: dict[str, list[float]] = {}
        self.poses: dict[str, Any] = {}


class _Result:
    def __init__(self, status: str) -> None:
        self.status, self.summary = status, {}
        self.series: dict[str, Any] = {"time_s": [0.0]}
        self.pose_times_s: list[float] = []
        self.poses: list[Any] = []


def test_the_worker_stops_a_run_at_the_wall_time_limit(sqlite_engine: Engine) -> None:
    sessions = session_factory(sqlite_engine)
    now = utcnow()
    with sessions() as session:
        job = Job(
            state="queued",
            assembly="a",
            revision=1,
            assembly_hash="h",
            settings={},
            settings_hash="s",
            rig={},
            submitted_by="mia",
            created_at=now,
            enqueued_at=now,
            telasto_version="t",
            exudyn_version="e",
        )
        session.add(job)
        session.commit()
        job_id = job.id
    config = WorkerConfig(max_wall_s=0.2, heartbeat_s=0.05, publish_interval_s=0.05)
    started = time.monotonic()
    state = execute_job(
        job_id, sessions, runner=_slow_runner, config=config, settings_builder=lambda s: s, rig_builder=lambda r: r
    )
    assert state == "failed" and time.monotonic() - started < 3.0
    with sessions() as session:
        stored = session.get(Job, job_id)
        assert stored is not None and stored.error is not None
        assert stored.state == "failed" and stored.error.startswith("wall time limit: stopped after")
