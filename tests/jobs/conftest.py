"""Queue test fixtures: an embedded (SQLite) set-up per test, PostgreSQL schemas, Redis queue names."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from sqlalchemy.orm import Session, sessionmaker
from telasto.config import Settings, get_settings
from telasto.db.base import Base
from telasto.db.models_jobs import Job, JobEvent, JobResult
from telasto.db.session import upgrade_database
from telasto_jobs.db import make_jobs_engine, make_session_factory
from telasto_jobs.queue import JobQueue, make_queue
from testkit.postgres import private_queue, private_schema

JOB_TABLES = [Job.__table__, JobEvent.__table__, JobResult.__table__]


def create_job_tables(url: str) -> None:
    """Only the job tables (the design library's migration is not needed by the queue)."""
    engine = make_jobs_engine(url)
    Base.metadata.create_all(engine, tables=JOB_TABLES)  # type: ignore[arg-type]
    engine.dispose()


@pytest.fixture
def jobs_settings(embedded_url: str) -> Settings:
    """Embedded mode in a fresh folder (``embedded_url``) with only the job tables."""
    create_job_tables(embedded_url)
    return get_settings()


@pytest.fixture
def sessions(jobs_settings: Settings) -> sessionmaker[Session]:
    return make_session_factory(jobs_settings.resolved_database_url)


@pytest.fixture
def queue(jobs_settings: Settings) -> JobQueue:
    return make_queue(jobs_settings)


@pytest.fixture(scope="module")
def postgres_url() -> Iterator[str]:
    """A private schema in the shared ``test`` database, dropped afterwards (repeatable, no collisions)."""
    with private_schema("telasto_jobs") as (_schema, url):
        upgrade_database(url)  # the real migrations, 0002_jobs included
        yield url


@pytest.fixture(scope="module")
def redis_queue_url() -> Iterator[str]:
    """A queue name of its own on the shared Redis; its keys are deleted afterwards."""
    with private_queue("telastotest") as url:
        yield url
