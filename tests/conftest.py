"""Shared fixtures: a migrated database per backend, sessions, a seeded session and an API client.

- ``engine``: a migrated, empty database, once on SQLite (a fresh file per test) and once on PostgreSQL
  (127.0.0.1:5432, database ``test``, a private schema per test session, emptied after each test; marked
  ``postgres`` and skipped when the server is unreachable). Also ``sqlite_engine``, ``postgres_engine``.
- ``seeded_engine``: the same holding the seed library (``telasto.library.seed.ensure_seeded``).
- ``session`` / ``seeded_session``: a SQLAlchemy session on ``engine`` / ``seeded_engine``.
- ``client`` / ``seeded_client``: a ``fastapi.testclient.TestClient`` of ``telasto.api.app.create_app()``
  whose database dependency (``telasto.api.deps.get_engine``) is ``engine`` / ``seeded_engine``; the app's
  start-up hooks (lifespan) are not run.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
import telasto.sim.engine  # noqa: F401 (first: selects Exudyn's fast module before a test module imports exudyn)
from sqlalchemy import Engine, text
from sqlalchemy.orm import Session
from telasto.auth.service import ensure_builtin_projects
from telasto.db.models import Base
from telasto.db.session import make_engine, session_factory, upgrade_database
from testkit.postgres import POSTGRES_URL, private_schema


@pytest.fixture(scope="session", autouse=True)
def _isolated_storage(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """Point every default (database file, queue file, results) at a temporary folder, never at ``storage/``;
    and keep the CLI local: no server or token of the developer's (``telasto login``) reaches the tests."""
    from telasto.config import get_settings

    storage = tmp_path_factory.mktemp("storage")
    keys = (
        "TELASTO_STORAGE_DIR",
        "TELASTO_DATABASE_URL",
        "TELASTO_QUEUE_URL",
        "TELASTO_CONFIG_DIR",
        "TELASTO_SERVER",
        "TELASTO_TOKEN",
    )
    saved = {key: os.environ.get(key) for key in keys}
    os.environ["TELASTO_STORAGE_DIR"] = str(storage)
    os.environ["TELASTO_CONFIG_DIR"] = str(tmp_path_factory.mktemp("config"))
    for key in ("TELASTO_DATABASE_URL", "TELASTO_QUEUE_URL", "TELASTO_SERVER", "TELASTO_TOKEN"):
        os.environ.pop(key, None)
    get_settings.cache_clear()
    yield storage
    for key, value in saved.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value
    get_settings.cache_clear()


@pytest.fixture
def embedded_url(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """Embedded mode in a fresh folder: the SQLite URL under ``tmp_path`` (nothing created yet), storage there,
    no queue URL (so the queue is a SqliteHuey file there); the settings cache is cleared around the test."""
    from telasto.config import get_settings

    url = f"sqlite:///{tmp_path / 'telasto.db'}"
    monkeypatch.setenv("TELASTO_STORAGE_DIR", str(tmp_path))
    monkeypatch.setenv("TELASTO_DATABASE_URL", url)
    monkeypatch.delenv("TELASTO_QUEUE_URL", raising=False)
    get_settings.cache_clear()
    yield url
    get_settings.cache_clear()


@pytest.fixture(scope="session")
def _migrated_sqlite_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One SQLite file migrated to head; each test gets a copy (migrating per test would be slow)."""
    path = tmp_path_factory.mktemp("sqlite-template") / "telasto.db"
    upgrade_database(f"sqlite:///{path}")
    return path


@pytest.fixture(scope="session")
def _seeded_sqlite_file(_migrated_sqlite_file: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    from telasto.library.seed import ensure_seeded

    path = tmp_path_factory.mktemp("sqlite-seeded") / "telasto.db"
    shutil.copyfile(_migrated_sqlite_file, path)
    engine = make_engine(f"sqlite:///{path}")
    ensure_seeded(engine)
    with engine.connect() as connection:  # fold the WAL back into the file before it is copied
        connection.exec_driver_sql("PRAGMA wal_checkpoint(TRUNCATE)")
    engine.dispose()
    return path


def _sqlite_copy(source: Path, tmp_path: Path, name: str) -> Iterator[Engine]:
    path = tmp_path / f"{name}.db"
    shutil.copyfile(source, path)
    engine = make_engine(f"sqlite:///{path}")
    yield engine
    engine.dispose()


@pytest.fixture
def sqlite_engine(_migrated_sqlite_file: Path, tmp_path: Path) -> Iterator[Engine]:
    yield from _sqlite_copy(_migrated_sqlite_file, tmp_path, "empty")


@pytest.fixture
def seeded_sqlite_engine(_seeded_sqlite_file: Path, tmp_path: Path) -> Iterator[Engine]:
    yield from _sqlite_copy(_seeded_sqlite_file, tmp_path, "seeded")


@pytest.fixture(scope="session")
def _postgres_schema_engine() -> Iterator[Engine]:
    """An engine whose search_path is a fresh schema (safe beside other engineers' test runs)."""
    with private_schema("t") as (schema, _url):
        engine = make_engine(POSTGRES_URL, connect_args={"options": f"-csearch_path={schema}"})
        upgrade_database(engine)
        yield engine
        engine.dispose()


@pytest.fixture
def postgres_engine(_postgres_schema_engine: Engine) -> Iterator[Engine]:
    yield _postgres_schema_engine
    tables = ", ".join(f'"{table.name}"' for table in Base.metadata.sorted_tables)
    with _postgres_schema_engine.begin() as connection:
        connection.execute(text(f"TRUNCATE {tables} RESTART IDENTITY CASCADE"))
        ensure_builtin_projects(connection)  # rows of migration 0004 that every database starts with


@pytest.fixture
def seeded_postgres_engine(postgres_engine: Engine) -> Engine:
    from telasto.library.seed import ensure_seeded

    ensure_seeded(postgres_engine)
    return postgres_engine


BACKENDS = ["sqlite", pytest.param("postgres", marks=pytest.mark.postgres)]


@pytest.fixture(params=BACKENDS)
def engine(request: pytest.FixtureRequest) -> Engine:
    """A migrated, empty database on each backend."""
    return request.getfixturevalue(f"{request.param}_engine")  # type: ignore[no-any-return]


@pytest.fixture(params=BACKENDS)
def seeded_engine(request: pytest.FixtureRequest) -> Engine:
    """A migrated database holding the seed library, on each backend."""
    return request.getfixturevalue(f"seeded_{request.param}_engine")  # type: ignore[no-any-return]


@pytest.fixture
def session(engine: Engine) -> Iterator[Session]:
    with session_factory(engine)() as db_session:
        yield db_session


@pytest.fixture
def seeded_session(seeded_engine: Engine) -> Iterator[Session]:
    with session_factory(seeded_engine)() as db_session:
        yield db_session


def _client_on(engine: Engine) -> Iterator[object]:
    from fastapi.testclient import TestClient
    from testkit.app import app_on

    app = app_on(engine)
    yield TestClient(app)
    app.dependency_overrides.clear()


@pytest.fixture
def client(engine: Engine) -> Iterator[object]:
    yield from _client_on(engine)


@pytest.fixture
def seeded_client(seeded_engine: Engine) -> Iterator[object]:
    yield from _client_on(seeded_engine)
