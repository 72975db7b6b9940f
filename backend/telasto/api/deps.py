"""Shared FastAPI dependencies (``Annotated`` aliases): settings, engine, principal, scoped session, limits.

The engine is built once per app from its settings (``app.state.settings``, else
``telasto.config.get_settings()``) and kept on ``app.state``; tests override ``get_engine`` with
``app.dependency_overrides``.

Identity: in embedded mode (``Settings.auth_required`` false, bound to loopback) the principal is the local
user, named by the ``X-Telasto-User`` header as a label (default ``local``). In team mode it comes from an API
token (``Authorization: Bearer``) or the browser's session cookie, looked up in the database or found in the
process's ``PrincipalCache`` (dropped at any change of tokens, users or memberships, in any process: see
``auth/principal_cache.py``); a token of scope ``read`` may only read (403 on writes). A request that
arrives on a non-loopback address of an embedded server is treated as team mode too, so a mistaken
``--host 0.0.0.0`` never opens the workbench to the network.
"""

from __future__ import annotations

import ipaddress
import math
import threading
import time
from collections import deque
from collections.abc import AsyncIterator, Callable
from typing import Annotated, Any

import anyio
from fastapi import Depends, Header, HTTPException, Query, Request
from sqlalchemy import Engine
from sqlalchemy.orm import Session
from starlette.requests import HTTPConnection

from telasto.auth import service as auth_service
from telasto.auth.access import LOCAL_USER, Principal, bind_scope, local_principal
from telasto.auth.constants import BEARER, DEFAULT_PROJECT, SESSION_COOKIE, USER_HEADER
from telasto.auth.principal_cache import Found, PrincipalCache
from telasto.config import Settings, get_settings
from telasto.db.session import make_engine, open_session

# The API's PostgreSQL pool: a request holds up to three short sessions and anyio runs 40 sync handlers at
# once; SQLAlchemy's default (5 kept, 10 more opened and closed again) made the server open a new PostgreSQL
# connection (a backend process) for many requests under load. 20 kept, 20 more at the peak.
API_POOL: dict[str, Any] = {"pool_size": 20, "max_overflow": 20}
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})
COMPUTE_ONLY_POSTS = frozenset({"/api/studies/check", "/api/validation"})  # answer a computation, store nothing


def get_app_settings(request: HTTPConnection) -> Settings:
    settings = getattr(request.app.state, "settings", None)
    return settings if isinstance(settings, Settings) else get_settings()


async def app_settings(request: HTTPConnection) -> Settings:
    # The cheap dependencies are ``async``: FastAPI runs a sync one in the thread pool, and each such hop
    # waits for a thread and the GIL, milliseconds per request when twenty requests and streams are in flight.
    return get_app_settings(request)


SettingsDep = Annotated[Settings, Depends(app_settings)]


async def get_engine(request: Request, settings: SettingsDep) -> Engine:
    """The app's engine (no I/O: made once, connections are opened by the sessions)."""
    return engine_of(request.app, settings)


def engine_of(app: Any, settings: Settings) -> Engine:
    """The app's engine (made on first use); websocket handlers call this directly."""
    override = app.dependency_overrides.get(get_engine) if hasattr(app, "dependency_overrides") else None
    if override is not None:  # tests hand their engine in through the dependency
        try:
            overridden = override()
        except TypeError:  # an override that wants arguments: not a plain engine hand-in
            overridden = None
        if isinstance(overridden, Engine):
            return overridden
    engine = getattr(app.state, "engine", None)
    if not isinstance(engine, Engine):
        url = settings.resolved_database_url
        engine = make_engine(url, **(API_POOL if url.startswith("postgresql") else {}))
        app.state.engine = engine
    return engine


EngineDep = Annotated[Engine, Depends(get_engine)]


def auth_required(request: HTTPConnection, settings: Settings) -> bool:
    """Team mode, or a request that reached this server on a non-loopback address."""
    if settings.auth_required:
        return True
    server = request.scope.get("server") or ("", 0)
    try:
        return not ipaddress.ip_address(str(server[0])).is_loopback
    except ValueError:  # not an IP address (the test client's "testserver"): a local, in-process call
        return False


def request_token(request: HTTPConnection) -> str | None:
    """The API token of the request: ``Authorization: Bearer <token>``, else the session cookie."""
    header = request.headers.get("authorization", "")
    if header[: len(BEARER)].lower() == BEARER:
        return header[len(BEARER) :].strip() or None
    return request.cookies.get(SESSION_COOKIE) or None


def labelled_local_principal(user_label: str | None) -> Principal:
    """Embedded mode's principal, named by the ``X-Telasto-User`` label (default ``local``)."""
    return local_principal((user_label or "").strip()[:200] or LOCAL_USER)


def principal_cache_of(app: Any) -> PrincipalCache | None:
    """The app's cache of looked-up tokens (``create_app`` makes it; its lifespan's listener turns it on)."""
    cache = getattr(app.state, "principal_cache", None)
    return cache if isinstance(cache, PrincipalCache) else None


def through_cache(
    connection: HTTPConnection, token: str, project: str | None, look_up: Callable[[], Found | None]
) -> Found | None:
    """The app's kept answer for (token, project), else ``look_up()``'s (kept for the next request)."""
    cache = principal_cache_of(connection.app)
    return cache.through(token, project, look_up) if cache is not None else look_up()


def kept_answer(connection: HTTPConnection, settings: Settings, project: str | None) -> Found | None:
    """The cache's answer for the request's token and ``project`` (no I/O), or None: no token, embedded
    mode, or a token the cache does not know (a look-up is needed)."""
    cache = principal_cache_of(connection.app)
    if cache is None or not auth_required(connection, settings):
        return None
    token = request_token(connection)
    return cache.get(token, project) if token else None


def resolve_principal(
    connection: HTTPConnection, settings: Settings, engine: Engine, user_label: str | None = None
) -> Principal | None:
    """The principal of a page request or websocket, or None (team mode without a live token); a token is
    looked up (unless cached) in a short session of its own."""
    if not auth_required(connection, settings):
        return labelled_local_principal(user_label)
    token = request_token(connection)
    if not token:
        return None

    def look_up() -> Found | None:
        with open_session(engine) as own:
            return auth_service.principal_and_scope(own, token, None)

    found = through_cache(connection, token, None, look_up)
    return found[0] if found is not None else None


async def resolve_principal_without_hop(
    connection: HTTPConnection, settings: Settings, engine: Engine, user_label: str | None = None
) -> Principal | None:
    """``resolve_principal`` on the event loop when it needs no look-up (embedded mode, no token, a cached
    token); only a look-up goes to a worker thread."""
    if auth_required(connection, settings) and request_token(connection):
        found = kept_answer(connection, settings, None)
        if found is not None:
            return found[0]
        return await anyio.to_thread.run_sync(resolve_principal, connection, settings, engine, user_label)
    return resolve_principal(connection, settings, engine, user_label)  # no look-up: no I/O


def principal_and_scope(request: Request, settings: Settings, session: Session, user_label: str | None) -> Found | None:
    """The principal of an API request and the scope of the project it names (``?project=``), or None (team
    mode without a live token): in team mode one query for both, kept in the app's ``PrincipalCache``."""
    project = request.query_params.get("project")
    if not auth_required(request, settings):
        principal = labelled_local_principal(user_label)
        return principal, auth_service.scope_for(session, principal, project)
    token = request_token(request)
    if not token:
        return None
    return through_cache(request, token, project, lambda: auth_service.principal_and_scope(session, token, project))


async def get_request_session(request: Request, engine: EngineDep) -> AsyncIterator[Session]:
    """The request's one database session: the principal's look-up, the scope's and the handler's work share
    it (one pooled connection), instead of a session each.

    ``async``: a session opens no connection until its first query, so it is made on the event loop. A read
    on PostgreSQL runs in autocommit (``reading_engine``): no BEGIN before its first query and no ROLLBACK at
    its close, which then has no I/O and stays on the loop too. A write's close hands the connection back
    with a ROLLBACK (a round trip) in a worker thread. Why: a sync generator dependency costs two thread-pool
    hops (enter and exit), and under load each hop and each round trip waits for a thread and the GIL."""
    bind = reading_engine(request.app, engine) if request.method in SAFE_METHODS else engine
    session = open_session(bind)
    try:
        yield session
    finally:
        if session.in_transaction() and bind is engine:  # not in autocommit: a ROLLBACK to send
            with anyio.CancelScope(shield=True):  # a client gone mid-request still gets its connection back
                await anyio.to_thread.run_sync(session.close)
        else:
            session.close()  # nothing to roll back: no I/O


def reading_engine(app: Any, engine: Engine) -> Engine:
    """``engine`` (its pool) with its PostgreSQL connections in autocommit, for the reads of safe-method
    requests (SQLite's engine as it is); made once per app and engine (kept on ``app.state``: ~70 us each).

    Why it is the same answer: PostgreSQL's default isolation, read committed, gives each statement its own
    snapshot whether or not the statements share a transaction, and a read takes no locks to keep. What it
    saves is two round trips per read (psycopg's BEGIN before the first query, the ROLLBACK at the close).
    A write made in such a request would commit at once: the safe methods make none."""
    if engine.dialect.name != "postgresql":
        return engine
    kept = getattr(app.state, "reading_engine", None)
    if kept is not None and kept[0] is engine:
        return kept[1]  # type: ignore[no-any-return]
    reading = engine.execution_options(isolation_level="AUTOCOMMIT")
    app.state.reading_engine = (engine, reading)
    return reading


async def get_reading_engine(request: Request, engine: EngineDep) -> Engine:
    """The app's engine for a route that only reads (pages' checks, event streams): see ``reading_engine``."""
    return reading_engine(request.app, engine)


ReadingEngineDep = Annotated[Engine, Depends(get_reading_engine)]
RequestSession = Annotated[Session, Depends(get_request_session)]


async def get_principal(
    request: Request,
    settings: SettingsDep,
    engine: EngineDep,
    session: RequestSession,
    x_telasto_user: Annotated[str | None, Header(alias=USER_HEADER, max_length=200)] = None,
) -> Principal:
    """Who is asking; 401 in team mode without a live token. Also looks up the scope of the project the
    request names (``?project=``, see ``get_session``) in the same query, kept on ``request.state``.

    ``async``: a principal the cache knows costs no thread-pool hop; only a look-up goes to a thread."""
    found = kept_answer(request, settings, request.query_params.get("project"))
    if found is None:
        found = await anyio.to_thread.run_sync(_looked_up, request, settings, session, x_telasto_user)
    principal, scope = found
    if principal.read_only and not is_read(request):
        detail = "token: this token has scope 'read' (read-only); writing needs a token of scope 'full'"
        raise HTTPException(403, detail=detail)
    request.state.principal = principal
    request.state.scope = scope
    return principal


def _looked_up(request: Request, settings: Settings, session: Session, user_label: str | None) -> Found:
    """The principal and scope from the database (in a worker thread); 401 without a live token."""
    found = principal_and_scope(request, settings, session, user_label)
    if found is None:
        detail = "authentication: a valid API token is required (Authorization: Bearer <token>, or log in)"
        raise HTTPException(401, detail=detail, headers={"WWW-Authenticate": "Bearer"})
    if session.get_bind().dialect.name != "postgresql":
        # SQLite: a read transaction held into the handler's first write cannot wait for the lock (the upgrade
        # fails at once with "database is locked"). PostgreSQL (read committed) has no such upgrade, and
        # keeping the connection saves a ROLLBACK, a pool checkout and a BEGIN per request.
        session.rollback()
    return found


def is_read(request: Request) -> bool:
    """A request a read-only token may make: a safe method, or a POST that only computes (stores nothing)."""
    return request.method in SAFE_METHODS or (request.method == "POST" and request.url.path in COMPUTE_ONLY_POSTS)


PrincipalDep = Annotated[Principal, Depends(get_principal)]
Authenticated = Depends(get_principal)
ProjectQuery = Annotated[
    str | None, Query(max_length=120, description="the project of names and new items (default: 'default')")
]


async def get_session(
    request: Request, session: RequestSession, principal: PrincipalDep, project: ProjectQuery = None
) -> Session:
    """The request's session, bound to its scope (principal + project, looked up by ``get_principal``);
    services commit and filter by that scope, anything left open is rolled back when the session closes.
    ``async``: no I/O left here, so no thread-pool hop."""
    scope = request.state.scope
    if scope.principal is not principal or scope.project_name != (project or DEFAULT_PROJECT)[:120]:
        raise RuntimeError("get_session: the scope was looked up for another principal or project")
    bind_scope(session, scope)
    return session


SessionDep = Annotated[Session, Depends(get_session)]


async def get_current_user(principal: PrincipalDep) -> str:
    """The name recorded as author of revisions and submitter of jobs."""
    return principal.name


CurrentUser = Annotated[str, Depends(get_current_user)]


class SubmissionLimiter:
    """At most ``per_minute`` submissions per user in any 60 s (per API process: a sliding window)."""

    def __init__(self, per_minute: int) -> None:
        self.per_minute = per_minute
        self._times: dict[str, deque[float]] = {}
        self._lock = threading.Lock()

    def retry_after(self, user: str, now: float | None = None) -> float:
        """0 and counts the submission when allowed, else the seconds until the next one may go."""
        now = time.monotonic() if now is None else now
        with self._lock:
            times = self._times.setdefault(user, deque())
            while times and now - times[0] >= 60.0:
                times.popleft()
            if len(times) >= self.per_minute:
                return 60.0 - (now - times[0])
            times.append(now)
            return 0.0


def check_submission_rate(request: Request, settings: SettingsDep, principal: PrincipalDep) -> None:
    """429 with ``Retry-After`` when the user submitted ``max_submissions_per_minute`` in the last minute."""
    limiter = getattr(request.app.state, "submission_limiter", None)
    if not isinstance(limiter, SubmissionLimiter) or limiter.per_minute != settings.max_submissions_per_minute:
        limiter = SubmissionLimiter(settings.max_submissions_per_minute)
        request.app.state.submission_limiter = limiter
    wait_s = limiter.retry_after(principal.name)
    if wait_s > 0:
        seconds = max(1, math.ceil(wait_s))
        detail = f"submissions: more than {limiter.per_minute} per minute; retry in {seconds} s"
        raise HTTPException(429, detail=detail, headers={"Retry-After": str(seconds)})


SubmissionRate = Depends(check_submission_rate)
