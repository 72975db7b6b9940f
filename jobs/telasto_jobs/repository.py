"""Database operations on job rows: claims and leases by conditional UPDATE, and the per-job event stream.

Every state change is a single ``UPDATE ... WHERE <expected state/owner>``: whoever's UPDATE matches one row
wins, so two workers (or a worker and a reaper) can never both believe they own a job.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime, timedelta
from typing import Any

from sqlalchemy import CursorResult, Text, cast, select, update
from sqlalchemy.orm import Session
from telasto.db.models_jobs import Job, JobEvent, JobResult

from telasto_jobs.db import utcnow

EventSpec = tuple[str, dict[str, Any]]


def rowcount(result: Any) -> int:
    return int(result.rowcount) if isinstance(result, CursorResult) else 0


def append_events(session: Session, job_id: int, events: Sequence[EventSpec]) -> int:
    """Append events with consecutive seq numbers; returns the last seq. Caller commits.

    The counter lives in the job row: the UPDATE locks that row until commit, so concurrent writers of
    the same job's events are serialised and seq numbers never collide.
    """
    if not events:
        return 0
    session.execute(
        update(Job)
        .execution_options(synchronize_session=False)
        .where(Job.id == job_id)
        .values(event_seq=Job.event_seq + len(events))
    )
    last = session.execute(select(Job.event_seq).where(Job.id == job_id)).scalar_one()
    now = utcnow()
    first = last - len(events) + 1
    for offset, (kind, data) in enumerate(events):
        session.add(JobEvent(job_id=job_id, seq=first + offset, kind=kind, data=data, created_at=now))
    return int(last)


def events_after(session: Session, job_id: int, seq: int, limit: int = 500) -> list[JobEvent]:
    query = select(JobEvent).where(JobEvent.job_id == job_id, JobEvent.seq > seq).order_by(JobEvent.seq).limit(limit)
    return list(session.execute(query).scalars())


def event_texts_after(session: Session, job_id: int, seq: int, limit: int = 500) -> list[tuple[int, str, str]]:
    """(seq, kind, data as its stored JSON text) of the job's events after ``seq``, in order.

    For the event streams, which send the JSON as it is: no decode into Python objects and encode again (a
    pose event is thousands of floats), and no ORM objects."""
    query = (
        select(JobEvent.seq, JobEvent.kind, cast(JobEvent.data, Text))
        .where(JobEvent.job_id == job_id, JobEvent.seq > seq)
        .order_by(JobEvent.seq)
        .limit(limit)
    )
    return [(int(row[0]), str(row[1]), str(row[2])) for row in session.execute(query)]


def event_texts_latest_poses(
    session: Session, job_id: int, seq: int, limit: int = 500
) -> tuple[int, list[tuple[int, str, str]]]:
    """The same batch as ``event_texts_after`` (the ``limit`` events after ``seq``) without the data of its
    ``poses`` events but the last one: (how many events the batch holds, the kept events in order). The
    batch's last event is always kept, so a stream's seq still reaches the batch's end.

    For streams that only show the newest pose (``?poses=latest``): a catch-up of a run's history is mostly
    pose frames (thousands of floats an event), which the database would read and send for nothing. Two
    queries: the batch's (seq, kind) only, then the kept events' data."""
    batch = [
        (int(row[0]), str(row[1]))
        for row in session.execute(
            select(JobEvent.seq, JobEvent.kind)
            .where(JobEvent.job_id == job_id, JobEvent.seq > seq)
            .order_by(JobEvent.seq)
            .limit(limit)
        )
    ]
    if not batch:
        return 0, []
    last_pose = max((s for s, kind in batch if kind == "poses"), default=None)
    kept = [s for s, kind in batch if kind != "poses" or s == last_pose or s == batch[-1][0]]
    query = (
        select(JobEvent.seq, JobEvent.kind, cast(JobEvent.data, Text))
        .where(JobEvent.job_id == job_id, JobEvent.seq.in_(kept))
        .order_by(JobEvent.seq)
    )
    return len(batch), [(int(row[0]), str(row[1]), str(row[2])) for row in session.execute(query)]


def claim(session: Session, job_id: int, owner: str, lease_s: float) -> Job | None:
    """Take a queued job for ``owner``: the one atomic step that decides who runs it. Commits."""
    now = utcnow()
    result = session.execute(
        update(Job)
        .execution_options(synchronize_session=False)
        .where(Job.id == job_id, Job.state == "queued", Job.cancel_requested.is_(False))
        .values(
            state="running",
            lease_owner=owner,
            lease_expires_at=now + timedelta(seconds=lease_s),
            attempts=Job.attempts + 1,
            started_at=now,
            progress=0.0,
            sim_time_s=0.0,
            eta_s=None,
        )
    )
    if rowcount(result) != 1:
        session.rollback()
        return None
    job = session.get(Job, job_id, populate_existing=True)
    assert job is not None
    append_events(session, job_id, [("state", {"state": "running", "attempt": job.attempts, "worker": owner})])
    session.commit()
    return job


@dataclass(frozen=True)
class LeaseStatus:
    owned: bool
    cancel_requested: bool


def renew_lease(session: Session, job_id: int, owner: str, lease_s: float) -> LeaseStatus:
    """Extend the lease if ``owner`` still holds it and report whether a cancel was asked for. Commits."""
    result = session.execute(
        update(Job)
        .execution_options(synchronize_session=False)
        .where(Job.id == job_id, Job.lease_owner == owner, Job.state == "running")
        .values(lease_expires_at=utcnow() + timedelta(seconds=lease_s))
    )
    owned = rowcount(result) == 1
    cancel = bool(session.execute(select(Job.cancel_requested).where(Job.id == job_id)).scalar()) if owned else False
    session.commit()
    return LeaseStatus(owned=owned, cancel_requested=cancel)


@dataclass(frozen=True)
class Progress:
    fraction: float
    sim_time_s: float
    eta_s: float | None


def record_progress(session: Session, job_id: int, owner: str, progress: Progress, events: Sequence[EventSpec]) -> bool:
    """Store progress and its events if ``owner`` still holds the lease; False when it does not. Commits."""
    result = session.execute(
        update(Job)
        .execution_options(synchronize_session=False)
        .where(Job.id == job_id, Job.lease_owner == owner, Job.state == "running")
        .values(progress=progress.fraction, sim_time_s=progress.sim_time_s, eta_s=progress.eta_s)
    )
    if rowcount(result) != 1:
        session.rollback()
        return False
    append_events(session, job_id, events)
    session.commit()
    return True


@dataclass(frozen=True)
class Outcome:
    state: str
    summary: dict[str, Any] | None
    error: str | None
    series_parquet: bytes | None = None
    poses_parquet: bytes | None = None


def finish(session: Session, job_id: int, owner: str, outcome: Outcome, extra: dict[str, Any]) -> bool:
    """Mark the job final, store its result bytes and the final event, all in one transaction. Commits."""
    now = utcnow()
    values: dict[str, Any] = dict(
        state=outcome.state,
        summary=outcome.summary,
        error=outcome.error,
        finished_at=now,
        lease_owner=None,
        lease_expires_at=None,
        eta_s=0.0,
        **extra,
    )
    if outcome.state == "succeeded":
        values["progress"] = 1.0
    result = session.execute(
        update(Job)
        .execution_options(synchronize_session=False)
        .where(Job.id == job_id, Job.lease_owner == owner, Job.state == "running")
        .values(**values)
    )
    if rowcount(result) != 1:
        session.rollback()
        return False
    if outcome.series_parquet is not None and outcome.poses_parquet is not None:
        session.add(
            JobResult(
                job_id=job_id,
                series_parquet=outcome.series_parquet,
                poses_parquet=outcome.poses_parquet,
                created_at=now,
            )
        )
    append_events(session, job_id, [("state", final_state_event(outcome.state, outcome.summary, outcome.error))])
    session.commit()
    return True


def final_state_event(state: str, summary: dict[str, Any] | None, error: str | None) -> dict[str, Any]:
    return {"state": state, "summary": summary, "error": error}


def lease_expired_before(now: datetime) -> Any:
    """SQL condition: a running job whose lease ran out."""
    return (Job.state == "running") & (Job.lease_expires_at < now)
