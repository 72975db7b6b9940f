"""The worker step driven directly: claim, run, stream, finish; leases, reaping, cancellation, reuse."""

from __future__ import annotations

import threading
import time
from datetime import timedelta
from typing import Any

import pytest
from sqlalchemy import select, update
from sqlalchemy.orm import Session, sessionmaker
from telasto.db.models_jobs import Job, JobEvent, JobResult
from telasto_jobs import interface, repository
from telasto_jobs.db import utcnow
from telasto_jobs.errors import JobConflictError, JobInputError, JobNotFoundError
from telasto_jobs.queue import JobQueue
from telasto_jobs.reaper import reap_expired, reenqueue_orphans
from telasto_jobs.schemas import JobCreate
from telasto_jobs.storage import read_table
from telasto_jobs.worker import WorkerConfig, execute_job

from .fake_runner import run as fake_run
from .rigs import fake_resolver

FAST = WorkerConfig(lease_s=5.0, heartbeat_s=0.1, publish_interval_s=0.0)


def submit(sessions: sessionmaker[Session], queue: JobQueue, **fields: Any) -> int:
    request = JobCreate(**{"assembly": "sled", "speed_kmh": 20.0, "end_time_s": 0.3, **fields})
    with sessions() as session:
        return interface.submit(session, request, "tester", queue=queue, resolver=fake_resolver).id


def job_row(sessions: sessionmaker[Session], job_id: int) -> Job:
    with sessions() as session:
        return interface.get(session, job_id)


def events(sessions: sessionmaker[Session], job_id: int) -> list[JobEvent]:
    with sessions() as session:
        return interface.events_after(session, job_id, 0, limit=10_000)


def test_a_job_runs_streams_and_stores_its_results(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    job_id = submit(sessions, queue, priority=3)
    assert queue.pending_count() == 1
    queued = job_row(sessions, job_id)
    assert (queued.state, queued.submitted_by, queued.revision, queued.settings["window_s"]) == (
        "queued",
        "tester",
        2,
        [0.15, 0.3],
    )
    assert queued.telasto_version and queued.exudyn_version and len(queued.assembly_hash) == 64

    assert execute_job(job_id, sessions, runner=fake_run, config=FAST) == "succeeded"

    done = job_row(sessions, job_id)
    assert (done.state, done.progress, done.attempts, done.lease_owner) == ("succeeded", 1.0, 1, None)
    assert done.summary is not None and done.summary["sim_time_s"] == pytest.approx(0.3)
    stream = events(sessions, job_id)
    assert [e.seq for e in stream] == list(range(1, len(stream) + 1))
    assert {e.kind for e in stream} == {"state", "progress", "samples", "poses"}
    assert [e.data["state"] for e in stream if e.kind == "state"] == ["queued", "running", "succeeded"]
    streamed_times = [t for e in stream if e.kind == "samples" for t in e.data["time_s"]]
    assert len(streamed_times) == 30 and streamed_times == sorted(streamed_times)
    pose_times = [t for e in stream if e.kind == "poses" for t in e.data["times_s"]]
    assert len(pose_times) == 9 and len(stream[-2].data.get("frames", [[0] * 8])[0]) == 8
    with sessions() as session:
        series = read_table(interface.result_bytes(session, job_id, store=interface.default_store()))
        csv = interface.result_bytes(session, job_id, fmt="csv")
    assert series.column_names[0] == "time_s" and series.num_rows == 30
    assert csv.splitlines()[0].startswith(b'"time_s"')


def test_identical_resubmission_reuses_the_result(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    first = submit(sessions, queue)
    execute_job(first, sessions, runner=fake_run, config=FAST)
    queue.flush()
    again = submit(sessions, queue)
    reused = job_row(sessions, again)
    assert (reused.state, reused.reused_from, queue.pending_count()) == ("succeeded", first, 0)
    with sessions() as session:
        assert interface.result_bytes(session, again) == interface.result_bytes(session, first)
    fresh = submit(sessions, queue, reuse=False)
    other_speed = submit(sessions, queue, speed_kmh=21.0)
    assert job_row(sessions, fresh).state == job_row(sessions, other_speed).state == "queued"
    assert queue.pending_count() == 2


def test_a_job_is_claimed_once(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    job_id = submit(sessions, queue)
    with sessions() as session:
        assert repository.claim(session, job_id, "worker-a", 5.0) is not None
        assert repository.claim(session, job_id, "worker-b", 5.0) is None
    assert execute_job(job_id, sessions, runner=fake_run, config=FAST) is None


def test_an_expired_lease_is_requeued_and_the_old_worker_stops(
    sessions: sessionmaker[Session], queue: JobQueue, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("TELASTO_FAKE_WALL_PER_STEP", "0.2")
    job_id = submit(sessions, queue, end_time_s=2.0)
    queue.flush()
    result: dict[str, Any] = {}
    worker = threading.Thread(
        target=lambda: result.setdefault("state", execute_job(job_id, sessions, runner=fake_run, config=FAST))
    )
    worker.start()
    _wait_for(lambda: job_row(sessions, job_id).state == "running")
    with sessions() as session:  # the reaper sees the lease from the future: as if the worker had gone silent
        report = reap_expired(session, queue, now=utcnow() + timedelta(seconds=60))
    worker.join(5)
    assert report.requeued == [job_id] and result["state"] == "lost"
    assert job_row(sessions, job_id).state == "queued" and queue.pending_count() == 1
    monkeypatch.setenv("TELASTO_FAKE_WALL_PER_STEP", "0.0")
    assert execute_job(job_id, sessions, runner=fake_run, config=FAST) == "succeeded"
    assert job_row(sessions, job_id).attempts == 2


def test_reaper_gives_up_after_max_attempts(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    job_id = submit(sessions, queue)
    with sessions() as session:
        session.execute(update(Job).where(Job.id == job_id).values(attempts=2))
        session.commit()
        assert repository.claim(session, job_id, "doomed", 0.01) is not None
        report = reap_expired(session, queue, now=utcnow() + timedelta(seconds=1))
    failed = job_row(sessions, job_id)
    assert report.failed == [job_id] and failed.state == "failed" and "lost 3 times" in (failed.error or "")


def test_orphaned_queued_jobs_are_enqueued_again(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    job_id = submit(sessions, queue)
    queue.flush()  # the message is gone, as if a worker died between taking it and claiming the job
    with sessions() as session:
        assert reenqueue_orphans(session, queue, grace_s=30.0) == []  # too young to be an orphan
        assert reenqueue_orphans(session, queue, 30.0, now=utcnow() + timedelta(seconds=31)) == [job_id]
    assert queue.pending_count() == 1


def test_cancel_a_running_job_stops_it_within_two_seconds(
    sessions: sessionmaker[Session], queue: JobQueue, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("TELASTO_FAKE_WALL_PER_STEP", "0.1")
    job_id = submit(sessions, queue, end_time_s=30.0)
    config = WorkerConfig(lease_s=5.0, heartbeat_s=0.5)
    worker = threading.Thread(target=execute_job, args=(job_id, sessions, fake_run, config))
    worker.start()
    _wait_for(lambda: job_row(sessions, job_id).progress > 0)
    asked = time.monotonic()
    with sessions() as session:
        assert interface.cancel(session, job_id, "tester").cancel_requested
    _wait_for(lambda: job_row(sessions, job_id).state == "cancelled", timeout_s=2.0)
    assert time.monotonic() - asked < 2.0
    worker.join(2)
    assert events(sessions, job_id)[-1].data["state"] == "cancelled"


def test_cancel_queued_and_finished_jobs(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    job_id = submit(sessions, queue)
    with sessions() as session:
        assert interface.cancel(session, job_id, "tester").state == "cancelled"
        with pytest.raises(JobConflictError, match="already cancelled"):
            interface.cancel(session, job_id, "tester")
        with pytest.raises(JobConflictError, match="results exist once"):
            interface.result_bytes(session, job_id)
        with pytest.raises(JobNotFoundError):
            interface.cancel(session, 9999, "tester")
    assert execute_job(job_id, sessions, runner=fake_run, config=FAST) is None


def test_failures_and_divergence_are_recorded(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    exploding = submit(sessions, queue, assembly="explodes")
    diverging = submit(sessions, queue, assembly="diverges", end_time_s=1.0)
    assert execute_job(exploding, sessions, runner=fake_run, config=FAST) == "failed"
    assert execute_job(diverging, sessions, runner=fake_run, config=FAST) == "diverged"
    failed, diverged = job_row(sessions, exploding), job_row(sessions, diverging)
    assert failed.error == "RuntimeError: the fake solver exploded"
    assert diverged.error == "diverged at 0.6 s: joint left its path"
    with sessions() as session:
        assert session.get(JobResult, diverging) is not None and session.get(JobResult, exploding) is None


def test_bad_input_queues_nothing(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    with pytest.raises(JobNotFoundError, match="'nope'"):
        submit(sessions, queue, assembly="nope")
    with pytest.raises(JobNotFoundError):
        submit(sessions, queue, revision=7)
    with pytest.raises(JobInputError, match="solver.step_s"):
        submit(sessions, queue, solver={"step_s": 1.0})
    with pytest.raises(JobInputError, match="solver.warp_drive"):
        submit(sessions, queue, solver={"warp_drive": True})
    with pytest.raises(ValueError, match="window_s"):
        JobCreate(assembly="sled", speed_kmh=20, end_time_s=0.3, window_s=(0.2, 0.5))
    with sessions() as session:
        assert session.execute(select(Job)).first() is None
    assert queue.pending_count() == 0


def _wait_for(condition: Any, timeout_s: float = 10.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError("condition not met in time")
        time.sleep(0.02)


def test_non_finite_samples_travel_as_null(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    from .fake_runner import FakeProgress

    def nan_runner(rig: Any, settings: Any, on_progress: Any) -> Any:
        samples = {"time_s": [0.1], "sprocket_torque_nm": [float("nan")]}
        poses = {"times_s": [0.1], "frames": [[[float("inf"), 0.0, 0.0]]]}
        on_progress(FakeProgress(0.1, 0.5, 0.01, samples, poses))
        raise RuntimeError("stop here")

    job_id = submit(sessions, queue)
    assert execute_job(job_id, sessions, runner=nan_runner, config=FAST) == "failed"
    by_kind = {event.kind: event.data for event in events(sessions, job_id)}
    assert by_kind["samples"]["sprocket_torque_nm"] == [None]
    assert by_kind["poses"]["frames"] == [[[None, 0.0, 0.0]]]
