"""Fixtures of the study tests: a migrated, seeded SQLite database per test, a queue, and a fast runner."""

from __future__ import annotations

import pytest
from sqlalchemy.orm import Session, sessionmaker
from telasto.config import Settings, get_settings
from telasto.db.session import upgrade_database
from telasto.library.seed import ensure_seeded
from telasto_jobs.db import make_session_factory
from telasto_jobs.queue import JobQueue, make_queue


@pytest.fixture
def study_settings(embedded_url: str) -> Settings:
    """Embedded mode in a fresh folder (``embedded_url``), migrated and seeded."""
    upgrade_database(embedded_url)
    with make_session_factory(embedded_url)() as session:
        ensure_seeded(session)
    return get_settings()


@pytest.fixture
def sessions(study_settings: Settings) -> sessionmaker[Session]:
    return make_session_factory(study_settings.resolved_database_url)


@pytest.fixture
def queue(study_settings: Settings) -> JobQueue:
    return make_queue(study_settings)
