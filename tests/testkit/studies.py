"""The one study factory of the tests: a study's body, the app that takes it, and running its queued jobs.

A study body is what ``POST /api/studies`` takes: the seeded type-1 sled as the base, two speeds (km/h) and a
short run (1 s, the torque averaged over 0.5-1 s), with the variants and any further fields the test names.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient
from sqlalchemy import Engine, select
from telasto.db.models_jobs import Job
from telasto.db.session import session_factory
from telasto_jobs.worker import execute_job

from testkit.app import app_on
from testkit.stand_in import FAST, linear_runner

BASE_ASSEMBLY = "thesis-sled-type1"
SPEEDS_KMH = (10, 25)
SETTINGS = {"end_time_s": 1.0, "window_s": [0.5, 1.0]}


def study_body(name: str, variants: list[dict[str, Any]], **fields: Any) -> dict[str, Any]:
    """The JSON body of a study ``name`` on the seeded sled with ``variants``; ``fields`` add or replace keys
    (``uncertainty``, ``library``, ``speeds_kmh``, ...)."""
    body = {"name": name, "base": {"assembly": BASE_ASSEMBLY}, "speeds_kmh": list(SPEEDS_KMH)}
    return {**body, "settings": dict(SETTINGS), "variants": variants, **fields}


@contextmanager
def study_api(engine: Engine, queue_dir: Path) -> Iterator[tuple[TestClient, Engine]]:
    """A client of the app on ``engine`` whose queue (in ``queue_dir``) nothing consumes: run it with
    ``run_queued``."""
    app = app_on(engine, queue_dir=queue_dir)
    try:
        yield TestClient(app), engine
    finally:
        app.dependency_overrides.clear()


def run_queued(engine: Engine, runner: Callable[..., Any] = linear_runner) -> int:
    """Run every queued job of ``engine`` here and now with ``runner`` (what a worker would do); how many ran."""
    sessions = session_factory(engine)
    with sessions() as session:
        queued = session.execute(select(Job.id).where(Job.state == "queued")).scalars().all()
    for job_id in queued:
        execute_job(job_id, sessions, runner=runner, config=FAST)
    return len(queued)
