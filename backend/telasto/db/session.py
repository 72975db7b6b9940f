"""Engines, sessions and schema upgrades (Alembic, run programmatically from the packaged migrations)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from alembic import command
from alembic.config import Config
from sqlalchemy import Engine, create_engine, event
from sqlalchemy.exc import DataError, DBAPIError, DisconnectionError, IntegrityError
from sqlalchemy.orm import Session, sessionmaker

MIGRATIONS_DIR = Path(__file__).resolve().parent / "migrations"
# A server that does not answer (down, a black-holed address) fails a connect after this, never hangs a request.
CONNECT_TIMEOUT_S = 5
# SQLSTATEs and SQLite codes of a write the database refuses for good (retrying cannot help): disk full, a
# value too large, out of memory; PostgreSQL's classes 22 (data) and 23 (integrity) too.
REFUSED_WRITE_SQLSTATES = ("53100", "53200", "54000")
REFUSED_WRITE_SQLITE = ("SQLITE_FULL", "SQLITE_TOOBIG", "SQLITE_NOMEM")
# A pooled PostgreSQL connection back in the pool for less than this is handed out without a ping. Why: the
# ping is a round trip per checkout, and under load (twenty pages, two simulating workers on two cores) each
# round trip is also a wait for the GIL on return; connections in use are back within milliseconds. A
# restart of the server takes longer than this, so a connection it dropped has always been idle longer and is
# pinged (and replaced) before a request gets it.
FRESH_CONNECTION_S = 0.25
_RETURNED_AT = "telasto_returned_at"


def make_engine(url: str, **kwargs: Any) -> Engine:
    """An engine for ``url``; SQLite gets foreign keys on and a parent folder that exists."""
    if url.startswith("sqlite"):
        database = url.split(":///", 1)[-1]
        if database and database != ":memory:":
            Path(database).parent.mkdir(parents=True, exist_ok=True)
        # timeout: wait up to 30 s for the worker's write lock instead of failing at sqlite3's default 5 s
        engine = create_engine(url, connect_args={"check_same_thread": False, "timeout": 30.0}, **kwargs)
        event.listen(engine, "connect", _sqlite_pragmas)
        return engine
    if not url.startswith("postgresql"):
        return create_engine(url, pool_pre_ping=True, **kwargs)
    kwargs["connect_args"] = {"connect_timeout": CONNECT_TIMEOUT_S, **kwargs.get("connect_args", {})}
    engine = create_engine(url, **kwargs)
    ping_idle_connections(engine)
    return engine


def ping_idle_connections(engine: Engine, fresh_s: float = FRESH_CONNECTION_S) -> None:
    """Pre-ping at checkout, but only a connection that sat in the pool ``fresh_s`` or longer: one the server
    dropped (a restart) is replaced at checkout, not handed to a request (``DisconnectionError`` from a
    checkout makes the pool retry with a new connection, SQLAlchemy's documented pessimistic recipe)."""

    def returned(_dbapi_connection: Any, record: Any) -> None:
        record.info[_RETURNED_AT] = time.monotonic()

    def checkout(dbapi_connection: Any, record: Any, _proxy: Any) -> None:
        if time.monotonic() - record.info.get(_RETURNED_AT, -float("inf")) < fresh_s:
            return
        try:
            engine.dialect.do_ping(dbapi_connection)
        except engine.dialect.loaded_dbapi.Error as exc:
            raise DisconnectionError(f"ping failed: {type(exc).__name__}") from exc

    event.listen(engine, "checkin", returned)
    event.listen(engine, "checkout", checkout)


def _sqlstate(exc: DBAPIError) -> str:
    return str(getattr(exc.orig, "sqlstate", None) or getattr(exc.orig, "pgcode", None) or "")


def write_refused(exc: BaseException) -> bool:
    """The database refused this write for good (disk full, value too large, bad data): do not retry it."""
    if not isinstance(exc, DBAPIError) or exc.connection_invalidated:
        return False
    if isinstance(exc, DataError | IntegrityError):
        return True
    state = _sqlstate(exc)
    if state in REFUSED_WRITE_SQLSTATES or state[:2] in ("22", "23"):
        return True
    return str(getattr(exc.orig, "sqlite_errorname", "")) in REFUSED_WRITE_SQLITE


def database_unavailable(exc: BaseException) -> bool:
    """The database cannot be reached right now (down, restarting, connection lost): worth a retry later."""
    if isinstance(exc, DisconnectionError):
        return True
    if not isinstance(exc, DBAPIError) or write_refused(exc):
        return False
    if exc.connection_invalidated:
        return True
    state = _sqlstate(exc)
    # 08: connection exception; 57P01-03: the server is shutting down or starting; 53300: too many connections
    if state[:2] == "08" or state in ("57P01", "57P02", "57P03", "53300"):
        return True
    # a refused connect has no SQLSTATE: the driver's OperationalError/InterfaceError without one
    return not state and type(exc).__name__ in ("OperationalError", "InterfaceError")


def _sqlite_pragmas(dbapi_connection: Any, _record: Any) -> None:
    cursor = dbapi_connection.cursor()
    cursor.execute("PRAGMA foreign_keys=ON")
    # WAL lets the embedded worker write job progress while the server reads
    cursor.execute("PRAGMA journal_mode=WAL")
    cursor.close()


def session_factory(engine: Engine) -> sessionmaker[Session]:
    return sessionmaker(bind=engine, expire_on_commit=False)


def open_session(engine: Engine) -> Session:
    """A session as ``session_factory(engine)()`` makes one, for the paths that make one per request.

    Why not through a new sessionmaker: each sessionmaker is a new Session subclass, for which SQLAlchemy
    builds the event dispatch again (~5 % of the API's CPU per read when made per request, py-spy), and a
    class is garbage that only a full collection frees."""
    return Session(bind=engine, expire_on_commit=False)


def alembic_config(url: str) -> Config:
    """A programmatic Alembic config pointing at the packaged migrations (no alembic.ini needed)."""
    config = Config()
    config.set_main_option("script_location", str(MIGRATIONS_DIR))
    config.set_main_option("sqlalchemy.url", url.replace("%", "%%"))
    return config


def upgrade_database(url: str | Engine, revision: str = "head") -> None:
    """Bring the database at ``url`` (or behind an engine) to ``revision`` (default: the newest)."""
    if isinstance(url, Engine):
        config = alembic_config(url.url.render_as_string(hide_password=False))
        with url.begin() as connection:
            config.attributes["connection"] = connection
            command.upgrade(config, revision)
        return
    command.upgrade(alembic_config(url), revision)
