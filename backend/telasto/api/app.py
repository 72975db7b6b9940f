"""The FastAPI application factory and its start-up: schema upgrade, seed, embedded worker and 3D viewer."""

from __future__ import annotations

import gc
from collections.abc import AsyncIterator, Iterator
from contextlib import AsyncExitStack, asynccontextmanager, contextmanager
from typing import Any

from fastapi import Depends, FastAPI

from telasto import __version__
from telasto.api.db_outage import install_database_outage_answers
from telasto.api.deps import Authenticated, engine_of
from telasto.api.error_answers import install_error_answers
from telasto.api.limits import install_limits
from telasto.api.openapi_truth import refuse_unknown_query
from telasto.api.routers import (
    auth,
    ensembles,
    health,
    jobs,
    library,
    pages,
    projects,
    studies,
    study_examples,
    terra,
)
from telasto.api.schemas_errors import AUTHENTICATED, COMMON
from telasto.api.security import install_security
from telasto.api.server_timing import install_server_timing
from telasto.auth.principal_cache import ChangeListener, PrincipalCache
from telasto.config import Settings, get_settings

# Team mode: every API router needs a principal (401 without); health and the log-in do not; the pages
# redirect to /login by themselves and serve their static assets to anyone (the log-in page needs them).
PUBLIC_ROUTERS = (health.router, auth.public_router, pages.router)
API_ROUTERS = (
    auth.router,
    projects.router,
    *library.ROUTERS,
    terra.router,
    jobs.router,
    study_examples.router,
    studies.router,
    ensembles.router,
)


def _prepare_database(settings: Settings) -> None:
    """Upgrade the schema to head and load the built-in designs (idempotent; the same as every CLI command)."""
    from telasto.library.seed import prepare_database

    prepare_database(settings.resolved_database_url)


def _start_embedded_services(app: FastAPI, settings: Settings, stack: AsyncExitStack) -> None:
    """The job reaper always; in embedded mode also a worker; and the viser view. All stop with the server."""
    import telasto_jobs.interface as job_queue

    jobs_handle: Any = job_queue.start_embedded(settings)  # starts the worker only when settings.embedded_worker
    stack.callback(jobs_handle.stop)
    if settings.viewer_enabled:
        from telasto.viewer import server as viewer_server

        viewer: Any = viewer_server.start(settings)
        app.state.viewer = viewer  # the /viewer/ relay reads the port viser really bound (it may move on)
        stack.callback(viewer.stop)


@contextmanager
def frozen_start_up_heap() -> Iterator[None]:
    """Keep the objects that exist once the app has started (modules, functions, models: ~270 000) out of the
    garbage collector's full collections while it serves, and give them back when it stops.

    Why: a full (generation 2) collection walks every tracked object and holds the GIL throughout, stopping
    the event loop and every request thread. With the start-up heap in it, each one took 190-390 ms on the
    2-core machine under the load benchmark, every ~10 s, and took longer as the served objects piled up: the
    reads' p99 grew with the round's length. ``gc.freeze`` moves the heap to a permanent generation that no
    collection visits; the objects made while serving are still collected as before. Garbage first, so that
    none is frozen for good; ``unfreeze`` at the stop so that apps made and stopped in one process (tests)
    leave nothing behind."""
    gc.collect()
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def _start_principal_cache(app: FastAPI, settings: Settings, stack: AsyncExitStack) -> None:
    """On PostgreSQL, the listener that keeps the app's cache of looked-up tokens in step with every process's
    changes (``auth/principal_cache.py``); without it (SQLite) the cache stays off and every request looks up."""
    engine = engine_of(app, settings)  # the app's own (tests hand theirs in)
    if engine.dialect.name == "postgresql":
        listener = ChangeListener(engine.url.render_as_string(hide_password=False), app.state.principal_cache)
        listener.start()
        stack.callback(listener.stop)


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the app. Start-up work runs in the lifespan, so importing or constructing the app is cheap."""
    settings = settings or get_settings()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        async with AsyncExitStack() as stack:
            if settings.prepare_database:
                _prepare_database(settings)
            _start_embedded_services(app, settings, stack)
            _start_principal_cache(app, settings, stack)
            stack.enter_context(frozen_start_up_heap())  # last: after the start-up's own imports and objects
            yield

    app = FastAPI(
        title="telasto", version=__version__, description="snowmobile track design workbench", lifespan=lifespan
    )
    app.state.settings = settings
    app.state.principal_cache = PrincipalCache()
    strict_query = Depends(refuse_unknown_query)  # the documented routes refuse undeclared query parameters
    for router in PUBLIC_ROUTERS:
        app.include_router(router, responses=COMMON, dependencies=[] if router is pages.router else [strict_query])
    for router in API_ROUTERS:
        app.include_router(router, dependencies=[Authenticated, strict_query], responses=AUTHENTICATED)
    install_limits(app, settings)  # body size (chunked too) and no NUL, for every route
    # one handler, one error shape for every refusal; the OpenAPI document names it and the log-in
    install_error_answers(app, team_mode=settings.auth_required, login_routers=API_ROUTERS)
    install_security(app, settings)  # CSRF check, security headers, refused documents (api/security.py)
    install_database_outage_answers(app)  # 503 while the database is away, never a hang or a 500
    install_server_timing(app)  # last added = outermost: the app's own time per answer (api/server_timing.py)
    return app
