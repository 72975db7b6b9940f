"""The API's PostgreSQL pool pings a connection at checkout only after it sat idle (``ping_idle_connections``).

A ping per checkout was one more round trip for every request; a connection back in the pool for less than
``FRESH_CONNECTION_S`` is handed out as it is. One the server dropped while it sat idle (a restart, a killed
backend) is pinged, found dead and replaced before a request gets it."""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest
from sqlalchemy import Engine, create_engine, text
from sqlalchemy.exc import DBAPIError
from telasto.db.session import FRESH_CONNECTION_S, database_unavailable, make_engine, ping_idle_connections
from testkit.postgres import POSTGRES_URL

pytestmark = pytest.mark.postgres


@pytest.fixture
def engine() -> Iterator[Engine]:
    engine = make_engine(POSTGRES_URL, pool_size=1, max_overflow=0)
    try:
        with engine.connect():
            pass
    except DBAPIError as exc:
        pytest.skip(f"PostgreSQL at {POSTGRES_URL} unavailable: {exc}")
    yield engine
    engine.dispose()


def backend_pid(engine: Engine) -> int:
    with engine.connect() as connection:
        return int(connection.execute(text("SELECT pg_backend_pid()")).scalar_one())


def terminate(pid: int) -> None:
    admin = create_engine(POSTGRES_URL, isolation_level="AUTOCOMMIT")
    with admin.connect() as connection:
        connection.execute(text("SELECT pg_terminate_backend(:pid)"), {"pid": pid})
    admin.dispose()
    time.sleep(0.05)  # the backend's exit reaches the client's socket


def pings_counted(engine: Engine, monkeypatch: pytest.MonkeyPatch) -> list[int]:
    calls: list[int] = []
    real = engine.dialect.do_ping

    def counting(dbapi_connection: object) -> bool:
        calls.append(1)
        return real(dbapi_connection)  # type: ignore[arg-type]

    monkeypatch.setattr(engine.dialect, "do_ping", counting)
    return calls


def test_a_connection_just_returned_is_not_pinged(engine: Engine, monkeypatch: pytest.MonkeyPatch) -> None:
    pings = pings_counted(engine, monkeypatch)
    first = backend_pid(engine)
    assert [backend_pid(engine) for _ in range(5)] == [first] * 5
    assert pings == [], "five checkouts within milliseconds of each return: no round trip for a ping"
    time.sleep(FRESH_CONNECTION_S + 0.05)
    assert backend_pid(engine) == first and len(pings) == 1, "idle longer: pinged once, alive, kept"


def test_a_connection_dropped_while_idle_is_replaced_before_use(
    engine: Engine, monkeypatch: pytest.MonkeyPatch
) -> None:
    pings = pings_counted(engine, monkeypatch)
    first = backend_pid(engine)
    terminate(first)
    time.sleep(FRESH_CONNECTION_S + 0.05)
    second = backend_pid(engine)  # no error: the ping found it dead and the pool opened a new one
    assert second != first and len(pings) >= 1


def test_a_connection_dropped_within_the_fresh_time_fails_one_request_as_unavailable(engine: Engine) -> None:
    """The price of skipping the ping: a backend killed in the moment after its connection came back fails
    the next request on it with an error the API answers 503 (db_outage); the pool then replaces it. (A
    fresh time of a minute here, so that a slow machine's kill still falls inside it.)"""
    patient = create_engine(POSTGRES_URL, pool_size=1, max_overflow=0)
    ping_idle_connections(patient, fresh_s=60.0)
    first = backend_pid(patient)
    terminate(first)
    with pytest.raises(DBAPIError) as failed:
        backend_pid(patient)
    assert database_unavailable(failed.value)
    assert backend_pid(patient) != first
    patient.dispose()
