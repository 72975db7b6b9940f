"""One worker step: claim a job, run it under a lease, stream its progress, store the outcome atomically.

``execute_job`` is what the huey task calls; tests call it directly with a stand-in runner.
"""

from __future__ import annotations

import logging
import math
import os
import socket
import threading
import time
import traceback
import uuid
from dataclasses import dataclass, replace
from typing import Any

from sqlalchemy.exc import DBAPIError, DisconnectionError
from telasto.db.models_jobs import Job
from telasto.db.session import database_unavailable, write_refused

from telasto_jobs import repository
from telasto_jobs.db import SessionFactory
from telasto_jobs.repository import Outcome
from telasto_jobs.runner import RigBuilder, Runner, SettingsBuilder, build_rig, build_sim_settings
from telasto_jobs.storage import encode_poses, encode_series
from telasto_jobs.streaming import ProgressPublisher
from telasto_jobs.versions import exudyn_version

LOG = logging.getLogger("telasto.jobs.worker")


def default_owner() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


@dataclass(frozen=True)
class WorkerConfig:
    """Leases and heartbeats: a dead worker's job is requeued about ``lease_s`` after its last beat."""

    owner: str = ""  # empty: host:pid of the process that runs the job (huey may fork worker processes)
    lease_s: float = 10.0
    heartbeat_s: float = 0.5  # also how often the cancel flag is read: a cancel takes effect within ~0.5 s
    publish_interval_s: float = 0.2
    max_wall_s: float | None = None  # Settings.max_wall_time_s: a longer run is stopped and failed
    # How long the final write is retried while the database is away; after that the worker gives the job up
    # and the reaper requeues it once the database is back (its lease is then expired).
    deliver_timeout_s: float = 120.0


class WallClock:
    """The progress callback under a wall-time limit: returns False (stop) once the run took too long."""

    def __init__(self, on_progress: Any, limit_s: float | None) -> None:
        self.on_progress = on_progress
        self.limit_s = limit_s
        self.started = time.monotonic()
        self.exceeded_after_s: float | None = None

    def __call__(self, event: Any) -> bool | None:
        elapsed = time.monotonic() - self.started
        if self.limit_s is not None and elapsed > self.limit_s:
            self.exceeded_after_s = elapsed
            return False
        result: bool | None = self.on_progress(event)
        return result


class LeaseKeeper(threading.Thread):
    """Renews the job's lease every ``heartbeat_s`` and notices a cancel request or a lost lease."""

    def __init__(self, sessions: SessionFactory, job_id: int, config: WorkerConfig) -> None:
        super().__init__(name=f"lease-{job_id}", daemon=True)
        self.sessions = sessions
        self.job_id = job_id
        self.config = config
        self.lost = threading.Event()
        self.cancelled = threading.Event()
        self._stop_event = threading.Event()

    def run(self) -> None:
        last_ok = time.monotonic()
        while not self._stop_event.wait(self.config.heartbeat_s):
            try:
                with self.sessions() as session:
                    status = repository.renew_lease(session, self.job_id, self.config.owner, self.config.lease_s)
            except Exception:  # a database hiccup: keep trying until the lease would have run out
                LOG.exception("job %s: lease renewal failed", self.job_id)
                if time.monotonic() - last_ok > self.config.lease_s:
                    self.lost.set()
                continue
            last_ok = time.monotonic()
            if not status.owned:
                self.lost.set()
            if status.cancel_requested:
                self.cancelled.set()

    def should_stop(self) -> bool:
        return self.lost.is_set() or self.cancelled.is_set()

    def stop(self) -> None:
        self._stop_event.set()
        self.join()


def execute_job(
    job_id: int,
    sessions: SessionFactory,
    runner: Runner,
    config: WorkerConfig | None = None,
    settings_builder: SettingsBuilder = build_sim_settings,
    rig_builder: RigBuilder = build_rig,
) -> str | None:
    """Run job ``job_id`` with ``runner`` if it can be claimed; returns its final state, ``"lost"`` or None.

    None: not claimed. The runner is injected (``telasto.jobs_glue.simulate_runner``, or a stand-in)."""
    base = config or WorkerConfig()
    # A fresh owner per execution: two threads of one process must never share a lease.
    config = replace(base, owner=f"{base.owner or default_owner()}:{uuid.uuid4().hex[:6]}")
    with sessions() as session:
        job = repository.claim(session, job_id, config.owner, config.lease_s)
    if job is None:
        LOG.info("job %s: not claimable (already taken, finished or cancelled)", job_id)
        return None
    keeper = LeaseKeeper(sessions, job_id, config)
    publisher = ProgressPublisher(sessions, job_id, config.owner, config.publish_interval_s, keeper)
    clock = WallClock(publisher.on_progress, config.max_wall_s)
    keeper.start()
    try:  # the lease is kept during the final write too: it may wait for the database to come back
        outcome = _run(job, runner, clock, settings_builder, rig_builder)
        publisher.flush()
        if keeper.lost.is_set() or publisher.lost:
            LOG.warning("job %s: lease lost; another worker takes over", job_id)
            return "lost"
        outcome = _explain_stop(outcome, clock, keeper.cancelled.is_set())
        finished = deliver(sessions, job_id, config, publisher, outcome)
    finally:
        keeper.stop()
    return finished.state if finished else "lost"


def deliver(
    sessions: SessionFactory, job_id: int, config: WorkerConfig, publisher: ProgressPublisher, outcome: Outcome
) -> Outcome | None:
    """Write the last progress and the final state (with the result) in one transaction; returns what was
    stored, or None when the lease was lost. Retried while the database is unreachable; a result the database
    refuses for good (disk full, too large) fails the job with that reason instead, without the result."""
    extra = {"exudyn_version": exudyn_version()}
    deadline, delay = time.monotonic() + config.deliver_timeout_s, 0.2
    while True:
        try:
            publisher.flush(strict=True)
            with sessions() as session:
                return outcome if repository.finish(session, job_id, config.owner, outcome, extra) else None
        except (DBAPIError, DisconnectionError) as exc:
            if write_refused(exc) and outcome.series_parquet is not None:
                LOG.error("job %s: the result could not be stored: %s", job_id, exc)
                outcome = unstored(outcome, exc)
                continue
            if not database_unavailable(exc) or time.monotonic() > deadline:
                raise
            LOG.warning("job %s: database unavailable, final write again in %.1f s", job_id, delay)
        time.sleep(delay)
        delay = min(2 * delay, 2.0)


def unstored(outcome: Outcome, exc: BaseException) -> Outcome:
    """The job failed because its result could not be written: the reason, the summary, no result bytes."""
    reason = str(getattr(exc, "orig", None) or exc).strip().splitlines()[0][:300]
    return Outcome("failed", outcome.summary, f"result could not be stored ({outcome.state} run): {reason}")


def _explain_stop(outcome: Outcome, clock: WallClock, cancel_requested: bool) -> Outcome:
    """A run that stopped without a cancel request failed: over the wall-time limit, or by itself."""
    if outcome.state != "cancelled" or (cancel_requested and clock.exceeded_after_s is None):
        return outcome
    if clock.exceeded_after_s is not None:
        reason = f"wall time limit: stopped after {clock.exceeded_after_s:.1f} s (limit {clock.limit_s:g} s)"
        return Outcome("failed", outcome.summary, reason)
    return Outcome("failed", outcome.summary, "the simulation stopped itself without a cancel request")


def _run(
    job: Job,
    runner: Runner,
    on_progress: WallClock,
    settings_builder: SettingsBuilder,
    rig_builder: RigBuilder,
) -> Outcome:
    try:
        rig = rig_builder(job.rig)
        settings = settings_builder(job.settings)
        result = runner(rig, settings, on_progress)
    except Exception as exc:  # any failure of the run itself is the job's error, not the worker's
        LOG.info("job %s failed: %s", job.id, traceback.format_exc())
        return Outcome("failed", None, f"{type(exc).__name__}: {exc}")
    return outcome_of(result)


def outcome_of(result: Any) -> Outcome:
    """Translate a SimResult into the job's final state and result bytes."""
    summary = _plain(dict(result.summary or {}))
    if result.status == "cancelled":
        return Outcome("cancelled", summary, "cancelled on request")
    series = encode_series(result.series)
    bodies = (getattr(result, "body_names", None), getattr(result, "body_poses", None))  # full vehicle only
    poses = encode_poses(result.pose_times_s, result.poses, *bodies)
    if result.status == "diverged":
        cause = summary.get("cause") or "unknown cause"
        error = f"diverged at {summary.get('diverged_at_s')} s: {cause}"
        return Outcome("diverged", summary, error, series, poses)
    if result.status != "succeeded":
        return Outcome("failed", summary, f"simulation ended with unknown status {result.status!r}")
    return Outcome("succeeded", summary, None, series, poses)


def _plain(value: Any) -> Any:
    """numpy scalars -> Python numbers and NaN/inf -> None, so the summary is strict JSON."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(key): _plain(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(item) for item in value]
    if hasattr(value, "item") and callable(value.item):
        return _plain(value.item())
    return value
