"""The job queue as the rest of telasto sees it: submit, cancel, look up, list, stream, download; run workers.

This is the layer's one face: telasto imports nothing else of ``telasto_jobs`` (tests/test_layers.py), so the
schemas, errors, queue, database helpers and worker entry points it needs are re-exported here. Nothing outside
``telasto_jobs`` touches huey or the job tables; the API router and the CLI call these. What the queue cannot
know is injected by telasto: the ``Resolver`` of ``submit`` and the ``Runner`` of the workers
(``telasto.jobs_glue``).
Access follows the session's ``telasto.auth.access.Scope``: a job of a project the principal cannot read does
not exist (404); submitting and cancelling need the ``run`` action of the project.
"""

from __future__ import annotations

import hashlib
import json
import logging
from typing import Any, Literal

from pydantic import ValidationError
from sqlalchemy import func, select, update
from sqlalchemy.orm import Session, defer
from telasto.auth.access import READ, RUN, scope_of
from telasto.config import Settings, get_settings
from telasto.db.models_jobs import FINAL_STATES, JOB_STATES, Job, JobEvent

from telasto_jobs import repository
from telasto_jobs.consumer import WorkerOptions, lower_priority, run_worker
from telasto_jobs.db import as_utc, make_jobs_engine, make_session_factory, utcnow
from telasto_jobs.embedded import EmbeddedHandle, worker_environment
from telasto_jobs.embedded import start as start_embedded
from telasto_jobs.errors import JobConflictError, JobError, JobInputError, JobNotFoundError
from telasto_jobs.queue import JobQueue, make_queue
from telasto_jobs.resolve import ResolvedRun, Resolver
from telasto_jobs.runner import ProgressCallback, Runner, SettingsBuilder, build_rig, build_sim_settings, load_callable
from telasto_jobs.schemas import JobCreate, JobEventPublic, JobList, JobPublic, JobState
from telasto_jobs.storage import LocalResultStore, ResultKind, ResultStore, load_result, parquet_to_csv
from telasto_jobs.versions import exudyn_version, telasto_version
from telasto_jobs.worker import WorkerConfig, execute_job

__all__ = [
    # the queue's operations (below)
    "cancel",
    "check_end_time",
    "default_store",
    "events_after",
    "get",
    "list_jobs",
    "result_bytes",
    "runnable_project",
    "stream_batch",
    "submit",
    "to_public",
    "validate_sim_settings",
    # errors, schemas and the queue handle
    "JobConflictError",
    "JobError",
    "JobForbiddenError",
    "JobInputError",
    "JobNotFoundError",
    "JobCreate",
    "JobEventPublic",
    "JobList",
    "JobPublic",
    "JobState",
    "JobQueue",
    "make_queue",
    "as_utc",
    "utcnow",
    "make_jobs_engine",
    "make_session_factory",
    # what telasto injects, and the rigs and settings a job stores
    "ProgressCallback",
    "ResolvedRun",
    "Resolver",
    "Runner",
    "build_rig",
    "build_sim_settings",
    "load_callable",
    # the workers: one step, the consumer process, the embedded server's worker
    "WorkerConfig",
    "execute_job",
    "WorkerOptions",
    "lower_priority",
    "run_worker",
    "EmbeddedHandle",
    "start_embedded",
    "worker_environment",
]


class JobForbiddenError(JobError):
    """The job (or project) is readable but the principal may not run or cancel jobs in it."""

    status_code = 403


LOG = logging.getLogger("telasto.jobs")
DEFAULT_MAX_ATTEMPTS = 3
RESULT_STATES = ("succeeded", "diverged")


def settings_hash(settings: dict[str, Any]) -> str:
    canonical = json.dumps(settings, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(canonical.encode()).hexdigest()


def validate_sim_settings(
    settings: dict[str, Any], builder: SettingsBuilder = build_sim_settings, solver_keys: Any = ()
) -> None:
    """Let the simulation's own settings model judge the ranges; its complaint names the field.

    The model is the contract (``telasto.sim_contract.settings``): a server without the solver judges them too."""
    try:
        builder(settings)
    except ValidationError as exc:
        first = exc.errors()[0]
        field = ".".join(str(part) for part in first["loc"]) or "settings"
        if first["loc"] and first["loc"][0] in solver_keys:
            field = f"solver.{field}"
        raise JobInputError(field, first["msg"]) from exc


def _find_reusable(session: Session, assembly_hash: str, settings_digest: str, project_id: int) -> Job | None:
    """An identical succeeded run of the same project (a result never crosses projects)."""
    query = (
        select(Job)
        .where(
            Job.assembly_hash == assembly_hash,
            Job.settings_hash == settings_digest,
            Job.state == "succeeded",
            Job.project_id == project_id,
        )
        .order_by(Job.id.desc())
        .limit(1)
    )
    return session.execute(query).scalars().first()


def submit(
    session: Session,
    request: JobCreate,
    user: str,
    *,
    queue: JobQueue | None = None,
    resolver: Resolver,
    settings_builder: SettingsBuilder = build_sim_settings,
    max_end_time_s: float | None = None,
) -> Job:
    """Store the job (with everything that makes it reproducible) and enqueue it; commits.

    ``resolver`` turns the request's assembly into the rig the job stores (telasto's is
    ``telasto.jobs_glue.library_resolver``).

    With ``request.reuse`` an identical earlier run (same assembly hash and settings) is reused: the new
    job is born ``succeeded`` and points at the original through ``reused_from``.
    """
    project_id = runnable_project(session)
    check_end_time(request.end_time_s, max_end_time_s)
    settings = request.sim_settings()
    validate_sim_settings(settings, settings_builder, tuple(request.solver or ()))
    resolved = resolver(session, request.assembly, request.revision)
    digest = settings_hash(settings)
    source = _find_reusable(session, resolved.assembly_hash, digest, project_id) if request.reuse else None
    now = utcnow()
    job = Job(
        state="queued",
        priority=request.priority,
        assembly=request.assembly,
        revision=resolved.revision,
        assembly_hash=resolved.assembly_hash,
        settings=settings,
        settings_hash=digest,
        rig=resolved.rig,
        progress=0.0,
        sim_time_s=0.0,
        submitted_by=user,
        created_at=now,
        enqueued_at=now,
        telasto_version=telasto_version(),
        exudyn_version=exudyn_version(),
        attempts=0,
        max_attempts=DEFAULT_MAX_ATTEMPTS,
        cancel_requested=False,
        event_seq=0,
        project_id=project_id,
    )
    if source is not None:
        _copy_outcome(job, source, now)
    session.add(job)
    session.flush()
    event = {"state": job.state, "reused_from": job.reused_from, "summary": job.summary, "error": None}
    repository.append_events(session, job.id, [("state", event)])
    session.commit()
    if source is None:
        _enqueue(queue or make_queue(get_settings()), job)
    return job


def runnable_project(session: Session) -> int:
    """The project a new job goes to: the request's, if the principal may run jobs there."""
    scope = scope_of(session)
    if scope.project_id is None:
        raise JobNotFoundError(f"project: no project named '{scope.project_name}'")
    if not scope.can(RUN, scope.project_id):
        raise JobForbiddenError(f"project: {scope.user} cannot run jobs in '{scope.project_name}'")
    return scope.project_id


def check_end_time(end_time_s: float, limit_s: float | None) -> None:
    """The server's limit of simulated time per job (``Settings.max_end_time_s``)."""
    limit = get_settings().max_end_time_s if limit_s is None else limit_s
    if end_time_s > limit:
        raise JobInputError("end_time_s", f"{end_time_s:g} s is more than the {limit:g} s this server allows")


def _enqueue(queue: JobQueue, job: Job) -> None:
    try:
        queue.enqueue(job.id, job.priority)
    except Exception:  # broker down: the job row is stored; a reaper re-sends orphaned queued jobs later
        LOG.exception("job %s stored but not enqueued; the reaper will enqueue it once the broker is back", job.id)


def _copy_outcome(job: Job, source: Job, now: Any) -> None:
    job.state = "succeeded"
    job.summary = source.summary
    job.reused_from = source.reused_from or source.id
    job.exudyn_version = source.exudyn_version
    job.progress, job.sim_time_s, job.eta_s = 1.0, source.sim_time_s, 0.0
    job.started_at = job.finished_at = now


def get(session: Session, job_id: int) -> Job:
    """The job, if it exists and the session's principal may read its project (404 otherwise)."""
    # The rig (the resolved assembly, the largest column) is loaded only by whoever reads it.
    job = session.get(Job, job_id, populate_existing=True, options=[defer(Job.rig)])
    if job is None or not scope_of(session).can(READ, job.project_id):
        raise JobNotFoundError(f"job {job_id} does not exist")
    return job


def cancel(session: Session, job_id: int, user: str) -> Job:
    """Cancel a queued job at once; ask a running one to stop (its worker notices within ~0.5 s). Commits."""
    job = get(session, job_id)
    if not scope_of(session).can(RUN, job.project_id):
        raise JobForbiddenError(f"job {job_id}: {user} cannot cancel jobs of this project")
    if job.state in FINAL_STATES:
        raise JobConflictError(f"job {job_id} is already {job.state}; only queued or running jobs can be cancelled")
    error = f"cancelled by {user} before it started"
    now = utcnow()
    queued = session.execute(
        update(Job)
        .execution_options(synchronize_session=False)
        .where(Job.id == job_id, Job.state == "queued")
        .values(state="cancelled", finished_at=now, error=error, cancelled_by=user, cancelled_at=now)
    )
    if repository.rowcount(queued) == 1:
        repository.append_events(session, job_id, [("state", {"state": "cancelled", "error": error})])
    else:
        session.execute(
            update(Job)
            .execution_options(synchronize_session=False)
            .where(Job.id == job_id, Job.state == "running")
            .values(cancel_requested=True, cancelled_by=user, cancelled_at=now)
        )
    session.commit()
    job = get(session, job_id)
    if job.state in FINAL_STATES and job.state != "cancelled":
        raise JobConflictError(f"job {job_id} finished ({job.state}) before the cancel arrived")
    return job


def list_jobs(
    session: Session,
    state: str | None = None,
    assembly: str | None = None,
    user: str | None = None,
    limit: int = 50,
    offset: int = 0,
) -> tuple[list[Job], int]:
    """Jobs, newest first, filtered; returns (page, total matching)."""
    if state is not None and state not in JOB_STATES:
        raise JobInputError("state", f"must be one of {', '.join(JOB_STATES)}")
    conditions = [
        column == value
        for column, value in ((Job.state, state), (Job.assembly, assembly), (Job.submitted_by, user))
        if value is not None
    ]
    conditions.append(_project_condition(session))
    total = session.execute(select(func.count()).select_from(Job).where(*conditions)).scalar_one()
    page = session.execute(
        select(Job).options(defer(Job.rig)).where(*conditions).order_by(Job.id.desc()).limit(limit).offset(offset)
    ).scalars()
    return list(page), int(total)


def _project_condition(session: Session) -> Any:
    """Jobs of the named project (when the request named one), else of every project the principal reads."""
    scope = scope_of(session)
    if scope.explicit:
        if scope.project_id is None:
            raise JobNotFoundError(f"project: no project named '{scope.project_name}'")
        return Job.project_id == scope.project_id
    readable = scope.readable()
    return Job.project_id.in_(readable) if readable is not None else Job.id.is_not(None)


def stream_batch(
    session: Session, job_id: int, seq: int, limit: int = 500, latest_poses: bool = False
) -> tuple[str, int, int, int, list[tuple[int, str, str]]]:
    """One SSE poll: the job's state, its last seq and project, how many events the batch after ``seq``
    holds, and those events as (seq, kind, JSON text of the data); ``latest_poses``: only the batch's last
    ``poses`` event of its kind (``repository.event_texts_latest_poses``). Two or three small queries: the
    job row (with its rig) is not loaded. 404 as ``get``."""
    row = session.execute(select(Job.state, Job.event_seq, Job.project_id).where(Job.id == job_id)).first()
    if row is None or not scope_of(session).can(READ, row.project_id):
        raise JobNotFoundError(f"job {job_id} does not exist")
    if latest_poses:
        size, events = repository.event_texts_latest_poses(session, job_id, seq, limit)
    else:
        events = repository.event_texts_after(session, job_id, seq, limit)
        size = len(events)
    return str(row.state), int(row.event_seq), int(row.project_id), size, events


def events_after(session: Session, job_id: int, seq: int, limit: int = 500) -> list[JobEvent]:
    """The job's events with seq > ``seq`` in order (seq 0 = from the start)."""
    get(session, job_id)
    return repository.events_after(session, job_id, seq, limit)


def default_store(settings: Settings | None = None) -> ResultStore:
    return LocalResultStore((settings or get_settings()).storage_dir / "results")


def result_bytes(
    session: Session,
    job_id: int,
    fmt: Literal["parquet", "csv"] = "parquet",
    kind: ResultKind = "series",
    store: ResultStore | None = None,
) -> bytes:
    """The finished job's time series (or poses) as Parquet or CSV (JobConflictError before)."""
    job = get(session, job_id)
    if job.state not in RESULT_STATES:
        raise JobConflictError(f"job {job_id} is {job.state}; results exist once it has succeeded or diverged")
    data = load_result(session, store or default_store(), job.reused_from or job.id, kind)
    if data is None:
        raise JobNotFoundError(f"job {job_id}: no stored result")
    return parquet_to_csv(data) if fmt == "csv" else data


def to_public(job: Job) -> JobPublic:
    public = JobPublic.model_validate(job, from_attributes=True)
    return public.model_copy(
        update={
            "created_at": as_utc(job.created_at),
            "started_at": as_utc(job.started_at),
            "finished_at": as_utc(job.finished_at),
            "cancelled_at": as_utc(job.cancelled_at),
        }
    )
