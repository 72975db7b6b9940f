"""The one app factory of the tests: the real telasto app on a given database (``create_app``; constructing it
runs no start-up hooks, so no worker, reaper or viewer starts)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from fastapi import FastAPI
from sqlalchemy import Engine
from telasto.api.app import create_app
from telasto.api.deps import get_engine
from telasto.api.routers.studies import get_queue
from telasto.config import Settings
from telasto_jobs.queue import make_queue


def app_on(
    engine: Engine | None = None,
    queue_dir: Path | None = None,
    overrides: dict[Callable[..., Any], Callable[..., Any]] | None = None,
) -> FastAPI:
    """The app whose database is ``engine``; with ``queue_dir`` its job queue is an embedded (SQLite) one in that
    folder that nothing consumes (the tests run the jobs themselves); ``overrides``: further dependencies."""
    app = create_app()
    if engine is not None:
        app.dependency_overrides[get_engine] = lambda: engine
    if queue_dir is not None:
        app.dependency_overrides[get_queue] = lambda: make_queue(Settings(storage_dir=queue_dir))
    app.dependency_overrides.update(overrides or {})
    return app


def pages_alone(storage_dir: Path, app: FastAPI | None = None) -> FastAPI:
    """The pages router alone (or after ``app``'s own routes), its settings on ``storage_dir``: a fresh folder,
    no database, so a page's access check cannot say and the page shows its shell.

    Why not the defaults: the session's storage folder gets a database once any test runs a CLI command on
    it, and the page for run 42 then answered 404 - in an order of the tests CI does not run, a subset did."""
    from telasto.api.routers import pages

    app = app or FastAPI()
    app.include_router(pages.router)
    app.state.settings = Settings(storage_dir=storage_dir)
    return app
