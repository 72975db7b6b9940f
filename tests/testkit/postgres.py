"""The shared servers of the tests, made private: a PostgreSQL schema and a Redis queue name of one's own.

Both are shared and real (PostgreSQL 127.0.0.1:5432, trust, database ``test``; Redis 127.0.0.1:6379); a test
run never touches another's data and leaves nothing behind. Unreachable servers skip the test, not fail it.
"""

from __future__ import annotations

import uuid
from collections.abc import Iterator
from contextlib import contextmanager

import pytest
from sqlalchemy import create_engine, text

POSTGRES_URL = "postgresql+psycopg://postgres@127.0.0.1:5432/test"
REDIS_URL = "redis://127.0.0.1:6379/0"


@contextmanager
def private_schema(prefix: str) -> Iterator[tuple[str, str]]:
    """A fresh schema ``<prefix>_<hex>`` in the shared database, dropped afterwards: ``(schema, url)``, the URL's
    search_path set to it (``options=-csearch_path=...``, as an engine, a server or a CLI subprocess reads it)."""
    schema = f"{prefix}_{uuid.uuid4().hex[:10]}"
    admin = create_engine(POSTGRES_URL, isolation_level="AUTOCOMMIT")
    try:
        with admin.connect() as connection:
            connection.execute(text(f'CREATE SCHEMA "{schema}"'))
    except Exception as exc:  # the server is not there: skip, do not fail
        admin.dispose()
        pytest.skip(f"PostgreSQL at {POSTGRES_URL} unavailable: {exc}")
    try:
        yield schema, f"{POSTGRES_URL}?options=-csearch_path%3D{schema}"
    finally:
        with admin.connect() as connection:
            connection.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))
        admin.dispose()


@contextmanager
def private_queue(prefix: str) -> Iterator[str]:
    """A queue URL with a name of its own on the shared Redis; its keys are deleted afterwards."""
    import redis

    name = f"{prefix}{uuid.uuid4().hex[:10]}"  # huey keeps only [a-z0-9] of a name
    client = redis.Redis.from_url(REDIS_URL)
    try:
        client.ping()
    except Exception as exc:  # the server is not there: skip, do not fail
        pytest.skip(f"Redis at {REDIS_URL} unavailable: {exc}")
    try:
        yield f"{REDIS_URL}?name={name}"
    finally:
        for key in client.scan_iter(f"huey.*{name}*"):
            client.delete(key)
