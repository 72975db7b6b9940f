"""The reaper: no job stays ``running`` after its worker died, and no queued job waits for a lost message.

It runs in every worker and in the server. Each decision is a conditional UPDATE, so several reapers can
run at once: exactly one wins each job and only the winner enqueues it again.
"""

from __future__ import annotations

import logging
import threading
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from typing import Any

from sqlalchemy import select, update
from sqlalchemy.orm import Session
from telasto.db.models_jobs import Job

from telasto_jobs import repository
from telasto_jobs.db import SessionFactory, utcnow
from telasto_jobs.queue import JobQueue

LOG = logging.getLogger("telasto.jobs.reaper")


@dataclass
class ReapReport:
    requeued: list[int] = field(default_factory=list)
    failed: list[int] = field(default_factory=list)
    cancelled: list[int] = field(default_factory=list)
    reenqueued: list[int] = field(default_factory=list)


def _expired_jobs(session: Session, now: datetime) -> list[Job]:
    return list(session.execute(select(Job).where(repository.lease_expired_before(now))).scalars())


def _settle_expired(job: Job) -> tuple[str, dict[str, Any]]:
    if job.cancel_requested:
        return "cancelled", {"state": "cancelled", "error": "cancelled on request (its worker was lost)"}
    if job.attempts >= job.max_attempts:
        error = f"worker lost {job.attempts} times (lease expired); giving up"
        return "failed", {"state": "failed", "error": error}
    return "queued", {"state": "queued", "requeued": True, "after_attempt": job.attempts}


def reap_expired(session: Session, queue: JobQueue, now: datetime | None = None) -> ReapReport:
    """Requeue (or fail, after ``max_attempts``) every running job whose lease ran out. Commits."""
    now = now or utcnow()
    report = ReapReport()
    for job in _expired_jobs(session, now):
        state, event = _settle_expired(job)
        values: dict[str, Any] = {"state": state, "lease_owner": None, "lease_expires_at": None}
        if state == "queued":
            values["enqueued_at"] = now
        else:
            values.update(finished_at=now, error=event["error"])
        result = session.execute(
            update(Job)
            .execution_options(synchronize_session=False)
            .where(Job.id == job.id, repository.lease_expired_before(now))
            .values(**values)
        )
        if repository.rowcount(result) != 1:  # another reaper (or a late renewal) got there first
            session.rollback()
            continue
        repository.append_events(session, job.id, [("state", event)])
        session.commit()
        {"queued": report.requeued, "failed": report.failed, "cancelled": report.cancelled}[state].append(job.id)
        if state == "queued":
            queue.enqueue(job.id, job.priority)
    return report


def reenqueue_orphans(session: Session, queue: JobQueue, grace_s: float, now: datetime | None = None) -> list[int]:
    """Queued jobs older than ``grace_s`` while the queue is empty lost their message (e.g. a worker died
    between taking the message and claiming the job): enqueue them again. Commits."""
    if queue.pending_count() > 0:
        return []
    now = now or utcnow()
    cutoff = now - timedelta(seconds=grace_s)
    rows = session.execute(
        select(Job.id, Job.priority, Job.enqueued_at).where(Job.state == "queued", Job.enqueued_at < cutoff)
    ).all()
    reenqueued = []
    for job_id, priority, enqueued_at in rows:
        result = session.execute(
            update(Job)
            .execution_options(synchronize_session=False)
            .where(Job.id == job_id, Job.state == "queued", Job.enqueued_at == enqueued_at)
            .values(enqueued_at=now)
        )
        session.commit()
        if repository.rowcount(result) == 1:
            queue.enqueue(job_id, priority)
            reenqueued.append(job_id)
    return reenqueued


def reap_once(sessions: SessionFactory, queue: JobQueue, orphan_grace_s: float) -> ReapReport:
    with sessions() as session:
        report = reap_expired(session, queue)
        report.reenqueued = reenqueue_orphans(session, queue, orphan_grace_s)
    if report.requeued or report.failed or report.cancelled or report.reenqueued:
        LOG.warning("reaper: %s", report)
    return report


class ReaperThread(threading.Thread):
    """Calls ``reap_once`` every ``interval_s`` until stopped."""

    def __init__(
        self,
        sessions: SessionFactory,
        queue: JobQueue,
        interval_s: float = 2.0,
        orphan_grace_s: float = 30.0,
    ) -> None:
        super().__init__(name="telasto-reaper", daemon=True)
        self.sessions = sessions
        self.queue = queue
        self.interval_s = interval_s
        self.orphan_grace_s = orphan_grace_s
        self._stop_event = threading.Event()

    def run(self) -> None:
        while not self._stop_event.wait(self.interval_s):
            try:
                reap_once(self.sessions, self.queue, self.orphan_grace_s)
            except Exception:  # the next round retries; a reaper must never die of one bad round
                LOG.exception("reaper round failed")

    def stop(self) -> None:
        self._stop_event.set()
        self.join()
