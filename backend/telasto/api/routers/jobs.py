"""``/api/jobs``: submit simulation runs, follow them live (SSE), cancel them, download their results.

Thin: parse, call ``telasto_jobs.interface``, shape the answer. Queue errors become 4xx with a clear detail.
"""

from __future__ import annotations

import asyncio
import math
import time
import weakref
from collections.abc import AsyncIterator, Iterator
from dataclasses import dataclass, replace
from typing import Annotated, Any, Literal

import anyio
import anyio.to_thread
import telasto_jobs.interface as interface
from fastapi import APIRouter, Depends, Header, Query, Request
from fastapi.responses import Response, StreamingResponse
from sqlalchemy.exc import DBAPIError, DisconnectionError
from sqlalchemy.orm import Session, sessionmaker
from telasto_jobs.interface import JobError, JobNotFoundError, JobQueue, Resolver, make_queue

from telasto.api.deps import (
    CurrentUser,
    PrincipalDep,
    ReadingEngineDep,
    SessionDep,
    SettingsDep,
    SubmissionRate,
    get_app_settings,
    principal_cache_of,
    request_token,
)
from telasto.api.live_events import LiveEvents
from telasto.api.one_hop import OneHopRoute
from telasto.api.schemas_common import MAX_DB_INT, IdPath, OffsetQuery
from telasto.api.schemas_errors import ITEM, SUBMIT, errors
from telasto.api.schemas_jobs import JobCreate, JobList, JobPublic, JobState
from telasto.auth import service as auth_service
from telasto.auth.access import Scope, bind_scope, scope_of
from telasto.auth.principal_cache import Found, PrincipalCache
from telasto.db.session import database_unavailable, session_factory
from telasto.jobs_glue import library_resolver

router = APIRouter(prefix="/api/jobs", tags=["jobs"], route_class=OneHopRoute)

POLL_INTERVAL_S = 0.2
KEEPALIVE_S = 15.0
STREAM_OUTAGE_S = 60.0  # a stream waits this long for the database to come back, then ends (clients resume)
FINAL_STATES = ("succeeded", "failed", "diverged", "cancelled")
CANCEL = errors(403, 404, 409)
DOWNLOAD = errors(404, 409)  # 409 until the job has finished
SSE_EVENT = {
    "type": "object",
    "description": "one event: id (seq), event (kind), data (JSON text)",
    "properties": {"id": {"type": "string"}, "event": {"type": "string"}, "data": {"type": "string"}},
}
EVENTS: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "server-sent events (docs/CONTRACTS.md)",
        "content": {"text/event-stream": {"schema": SSE_EVENT}},
    },
    **ITEM,
}


def _queue(request: Request) -> JobQueue:
    # One queue client per app (on app.state, not a module global).
    state = request.app.state
    if getattr(state, "telasto_jobs_queue", None) is None:
        state.telasto_jobs_queue = make_queue(get_app_settings(request))
    queue: JobQueue = state.telasto_jobs_queue
    return queue


def get_resolver(request: Request) -> Resolver:
    """How an assembly name becomes a rig: ``app.state.job_resolver`` when an app sets one (plugins, the
    team-mode test app), else the design library. Still a dependency, so in-process tests may override it.

    Why not ``app.dependency_overrides`` for a served app: FastAPI rebuilds every dependency of every request
    (signature inspection) while any override is set, which took ~40% of the API's event loop under load."""
    resolver: Resolver = getattr(request.app.state, "job_resolver", None) or library_resolver
    return resolver


ResolverDep = Annotated[Resolver, Depends(get_resolver)]


@router.post("", status_code=202, response_model=JobPublic, dependencies=[SubmissionRate], responses=SUBMIT)
def submit_job(
    body: JobCreate,
    request: Request,
    session: SessionDep,
    resolver: ResolverDep,
    user: CurrentUser,
    settings: SettingsDep,
) -> JobPublic:
    """Queue a run in the request's project (``?project=``); 429 over the per-user rate."""
    job = interface.submit(
        session, body, user, queue=_queue(request), resolver=resolver, max_end_time_s=settings.max_end_time_s
    )
    return interface.to_public(job)


@router.get("", response_model=JobList, responses=ITEM)
def list_jobs(
    session: SessionDep,
    state: JobState | None = None,
    assembly: str | None = None,
    user: str | None = None,
    limit: Annotated[int, Query(ge=1, le=500)] = 50,
    offset: OffsetQuery = 0,
) -> JobList:
    jobs, total = interface.list_jobs(session, state, assembly, user, limit, offset)
    return JobList(items=[interface.to_public(job) for job in jobs], total=total)


@router.get("/{job_id}", response_model=JobPublic, responses=ITEM)
def get_job(job_id: IdPath, session: SessionDep) -> JobPublic:
    return interface.to_public(interface.get(session, job_id))


@router.post("/{job_id}/cancel", response_model=JobPublic, responses=CANCEL)
def cancel_job(job_id: IdPath, session: SessionDep, user: CurrentUser) -> JobPublic:
    return interface.to_public(interface.cancel(session, job_id, user))


def _download(request: Request, session: Session, job_id: int, fmt: str, kind: str) -> Response:
    media = "text/csv" if fmt == "csv" else "application/vnd.apache.parquet"
    store = interface.default_store(get_app_settings(request))
    data = interface.result_bytes(session, job_id, fmt=fmt, kind=kind, store=store)  # type: ignore[arg-type]
    suffix = "" if kind == "series" else f".{kind}"
    headers = {"Content-Disposition": f'attachment; filename="job-{job_id}{suffix}.{fmt}"'}
    return Response(content=data, media_type=media, headers=headers)


@router.get("/{job_id}/results.csv", responses=DOWNLOAD)
def results_csv(job_id: IdPath, request: Request, session: SessionDep) -> Response:
    return _download(request, session, job_id, "csv", "series")


@router.get("/{job_id}/results.parquet", responses=DOWNLOAD)
def results_parquet(job_id: IdPath, request: Request, session: SessionDep) -> Response:
    return _download(request, session, job_id, "parquet", "series")


@router.get("/{job_id}/poses.parquet", responses=DOWNLOAD)
def poses_parquet(job_id: IdPath, request: Request, session: SessionDep) -> Response:
    return _download(request, session, job_id, "parquet", "poses")


@router.get(
    "/{job_id}/rig", responses=ITEM, summary="The resolved rig the job runs (a Type1Rig, or a VehicleRig for type 2/3)"
)
def job_rig(job_id: IdPath, session: SessionDep) -> dict[str, Any]:
    """As stored with the job at submission (SI, side view): what the 3D view draws a run with."""
    return dict(interface.get(session, job_id).rig)


ACCESS_RECHECK_S = 1.0  # a stream looks its token up again at most this often (revocation ends it within ~1 s)


@dataclass
class StreamAccess:
    """Who reads a stream: the request's scope, and (team mode) its token, looked up again every
    ``ACCESS_RECHECK_S`` so that a revoked token or a lost membership ends the stream within a second.

    Not at every 0.2 s poll: twenty streams made that 100 token look-ups (two queries and a connection
    checkout each) per second, most of the API's database work under load. One stream's polls run one after
    the other, so the cached principal needs no lock."""

    scope: Scope
    token: str | None = None
    checked_at: float = -math.inf
    cache: PrincipalCache | None = None  # the app's: a recheck it can answer needs no database read

    def due(self) -> bool:
        """The token is to be looked up again (a database read) before the next answer; a recheck that
        the app's cache answers (a token no process changed since it was looked up) is made here."""
        if self.token is None or time.monotonic() - self.checked_at < ACCESS_RECHECK_S:
            return False
        found = self.cache.get(self.token, None) if self.cache is not None else None
        if found is None:
            return True
        self.scope = replace(self.scope, principal=found[0])
        self.checked_at = time.monotonic()
        return False

    def bind(self, session: Session) -> None:
        now = time.monotonic()
        if self.token is not None and self.due():
            token = self.token

            def look_up() -> Found | None:
                return auth_service.principal_and_scope(session, token, None)

            # Kept in the app's cache: twenty streams of one user then make one look-up, not twenty.
            found = self.cache.through(token, None, look_up) if self.cache is not None else look_up()
            if found is None:
                raise JobNotFoundError("the stream's token was revoked")
            self.scope = replace(self.scope, principal=found[0])
            self.checked_at = now
        bind_scope(session, self.scope)


def _live_events(request: Request) -> LiveEvents:
    # One per app (on app.state, not a module global): every stream of a job shares its newest events.
    state = request.app.state
    if getattr(state, "telasto_live_events", None) is None:
        state.telasto_live_events = LiveEvents(max_age_s=POLL_INTERVAL_S)
    live: LiveEvents = state.telasto_live_events
    return live


STREAM_THREADS = 4
# A stream hands the event loop back after sending this much of a batch. Why: sending does not wait unless the
# socket pushes back, so a catch-up batch (500 events with their pose frames, megabytes) went out in one go,
# and twenty pages opening at once kept every other request waiting behind their catch-ups.
SEND_SLICE_CHARS = 64 * 1024
_STREAM_LIMITERS: weakref.WeakKeyDictionary[asyncio.AbstractEventLoop, anyio.CapacityLimiter] = (
    weakref.WeakKeyDictionary()
)


def _stream_limiter() -> anyio.CapacityLimiter:
    """At most ``STREAM_THREADS`` stream polls in threads at once (per event loop; a limiter is bound to one).

    Without it twenty streams' polls (catch-up reads of 500 events each when they open) took twenty of the 40
    threads every request shares and contended with the event loop for the GIL: requests queued behind them.
    Most polls are answered from the shared window, so four threads keep up."""
    loop = asyncio.get_running_loop()
    limiter = _STREAM_LIMITERS.get(loop)
    if limiter is None:
        limiter = _STREAM_LIMITERS[loop] = anyio.CapacityLimiter(STREAM_THREADS)
    return limiter


def _fetch_events(
    live: LiveEvents,
    sessions: sessionmaker[Session],
    access: StreamAccess,
    job_id: int,
    seq: int,
    latest_poses: bool = False,
) -> tuple[list[dict[str, Any]], bool]:
    """Events after ``seq`` and whether the stream is exhausted (job finished, nothing left to send)."""
    with sessions() as session:
        access.bind(session)
        return _outcome(live.batch(session, job_id, seq, latest_poses), seq)


def _outcome(answer: tuple[str, int, list[dict[str, Any]]], seq: int) -> tuple[list[dict[str, Any]], bool]:
    """A batch's events and whether the stream is exhausted (job finished, nothing left to send)."""
    state, last_seq, events = answer
    return events, not events and state in FINAL_STATES and seq >= last_seq


async def _poll(
    live: LiveEvents,
    sessions: sessionmaker[Session],
    access: StreamAccess,
    job_id: int,
    seq: int,
    latest_poses: bool,
) -> tuple[list[dict[str, Any]], bool]:
    """One poll: from the shared window on the event loop when it can answer (no I/O), else in a thread."""
    cached = None if access.due() else live.cached(access.scope, job_id, seq, latest_poses)
    if cached is not None:
        return _outcome(cached, seq)
    return await anyio.to_thread.run_sync(
        _fetch_events, live, sessions, access, job_id, seq, latest_poses, limiter=_stream_limiter()
    )


def latest_poses_only(events: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The batch without its ``poses`` events but the last one (a catch-up of a run's history carries one
    every flush, megabytes of frames a page that only shows the newest pose does not need). The batch's last
    event is always kept, so the stream's seq still reaches the batch's end."""
    last = max((i for i, event in enumerate(events) if event["kind"] == "poses"), default=-1)
    return [event for i, event in enumerate(events) if event["kind"] != "poses" or i == last]


def _is_final(event: dict[str, Any]) -> bool:
    return event["kind"] == "state" and event["data"].get("state") in FINAL_STATES


def sse_slices(events: list[dict[str, Any]]) -> Iterator[tuple[str, int, bool]]:
    """The events' SSE texts joined into slices of about ``SEND_SLICE_CHARS``, one send each: (text, the
    slice's last seq, whether it ends with a final state, after which nothing follows).

    Why joined: every send passes through each middleware's ``send`` and uvicorn's, and a catch-up of a run's
    history is hundreds of small events (progress, samples) per page; twenty pages opening at once made
    thousands of sends in a burst where a few dozen do."""
    parts: list[str] = []
    size = 0
    for event in events:
        parts.append(event["text"])
        size += len(event["text"])
        final = _is_final(event)
        if final or size >= SEND_SLICE_CHARS:
            yield "".join(parts), event["seq"], final
            if final:
                return
            parts, size = [], 0
    if parts:
        yield "".join(parts), events[-1]["seq"], False


async def _event_stream(
    live: LiveEvents,
    sessions: sessionmaker[Session],
    access: StreamAccess,
    job_id: int,
    after: int,
    latest_poses: bool = False,
) -> AsyncIterator[str]:
    seq, idle_s, outage_s = after, 0.0, 0.0
    while True:
        try:
            events, exhausted = await _poll(live, sessions, access, job_id, seq, latest_poses)
        except JobError:  # the job is gone or no longer readable
            return
        except (DBAPIError, DisconnectionError) as exc:  # the database is away: wait for it, then go on
            if not database_unavailable(exc):
                raise
            if outage_s >= STREAM_OUTAGE_S:
                return
            outage_s += 1.0
            await asyncio.sleep(1.0)
            continue
        outage_s = 0.0
        if exhausted:
            return
        for text, last_seq, final in sse_slices(latest_poses_only(events) if latest_poses else events):
            seq = last_seq
            yield text
            if final:
                return
            await asyncio.sleep(0)  # a catch-up batch: let the other requests in between its slices
        if events:
            idle_s = 0.0
            continue
        idle_s += POLL_INTERVAL_S
        if idle_s >= KEEPALIVE_S:
            idle_s = 0.0
            yield ": keep-alive\n\n"
        await asyncio.sleep(POLL_INTERVAL_S)


@router.get("/{job_id}/events", responses=EVENTS)
def job_events(
    job_id: IdPath,
    request: Request,
    session: SessionDep,
    engine: ReadingEngineDep,
    principal: PrincipalDep,
    after: Annotated[int, Query(ge=0, le=MAX_DB_INT)] = 0,
    last_event_id: Annotated[int | None, Header(alias="Last-Event-ID", ge=0, le=MAX_DB_INT)] = None,
    poses: Annotated[
        Literal["all", "latest"],
        Query(description="`latest`: of each batch read (a catch-up reads 500 events), only its last poses event"),
    ] = "all",
) -> StreamingResponse:
    """Server-sent events after seq ``after`` (or a client's Last-Event-ID) to the final state."""
    interface.get(session, job_id)
    start = max(after, last_event_id or 0)
    headers = {"Cache-Control": "no-cache", "X-Accel-Buffering": "no"}
    # SSE streams open short sessions (one per poll) on the app's engine, not one for the whole stream; the
    # engine comes through the dependency so that overrides (tests, plugins) reach the stream too.
    token = request_token(request) if principal.user_id is not None else None
    checked_at = time.monotonic()  # get_principal just looked
    access = StreamAccess(scope_of(session), token, checked_at, principal_cache_of(request.app))
    # Give the request's connection back now: a stream lasts minutes, and twenty of them must not hold the
    # pool (nor a connection a database restart kills under the open response).
    session.rollback()
    live = _live_events(request)
    stream = _event_stream(live, session_factory(engine), access, job_id, start, latest_poses=poses == "latest")
    return StreamingResponse(stream, media_type="text/event-stream", headers=headers)
