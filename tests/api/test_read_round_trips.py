"""A read on PostgreSQL runs in autocommit (``api/deps.reading_engine``): psycopg sends no BEGIN before its
first query and no ROLLBACK at its close, two round trips fewer per read; a write still runs in a transaction
of its own and commits. Counted at the driver: the commands psycopg sends besides the queries."""

from __future__ import annotations

from collections.abc import Iterator

import psycopg
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine
from testkit.app import app_on

from api.test_design_api import _material

pytestmark = pytest.mark.postgres


@pytest.fixture
def commands(monkeypatch: pytest.MonkeyPatch) -> list[bytes]:
    """Every transaction command (BEGIN, COMMIT, ROLLBACK) psycopg sends, in order."""
    sent: list[bytes] = []
    real = psycopg.Connection._exec_command

    def recording(self: psycopg.Connection, command: object, *args: object, **kwargs: object) -> object:
        sent.append(bytes(command) if isinstance(command, bytes | bytearray) else str(command).encode())
        return real(self, command, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(psycopg.Connection, "_exec_command", recording)
    return sent


@pytest.fixture
def client(seeded_postgres_engine: Engine) -> Iterator[TestClient]:
    app = app_on(seeded_postgres_engine)
    yield TestClient(app)
    app.dependency_overrides.clear()


def transaction_commands(sent: list[bytes]) -> list[str]:
    words = [command.split()[0].decode().upper() for command in sent if command.strip()]
    return [word for word in words if word in ("BEGIN", "COMMIT", "ROLLBACK")]


def test_reads_send_no_begin_and_no_rollback(client: TestClient, commands: list[bytes]) -> None:
    client.get("/api/health")  # the app's first request: whatever it sets up is not counted
    commands.clear()
    listed = client.get("/api/assemblies", params={"limit": 200})
    one = client.get("/api/assemblies/thesis-sled-type1/revisions")
    assert listed.status_code == one.status_code == 200
    assert len(listed.json()["items"]) >= 3, "the reads did read (the seed library)"
    assert transaction_commands(commands) == []


def test_a_write_still_runs_in_a_transaction_and_commits(client: TestClient, commands: list[bytes]) -> None:
    commands.clear()
    made = client.post("/api/materials", json=_material("round-trips-pair"))
    assert made.status_code == 201, made.text
    assert transaction_commands(commands)[:1] == ["BEGIN"] and "COMMIT" in transaction_commands(commands)
    assert client.get("/api/materials/round-trips-pair").status_code == 200
