"""Who a token is, kept between requests by each API process, and dropped when telasto changes any token,
user, membership or project, in this process or in any other on the same PostgreSQL database.

Why: looking the token up (token, user, memberships and the named project, one query) and the thread-pool hop
it needs were about a quarter of the API's CPU per read (``bench/bench_request_cost.py``), on every request.

What stays true (docs/security.md, "Token look-ups"):
- A change made through telasto (API, CLI, any process) is announced in its own transaction
  (``NOTIFY telasto_auth``, sent by PostgreSQL at commit). The process that made it drops its cached
  principals at its commit, before its answer goes out; every other process drops them when the notification
  reaches its listener (milliseconds).
- An entry is used for at most ``TTL_S``, so even a change the listener missed (an SQL edit by hand, a dropped
  connection) holds within that.
- Nothing is cached while the listener is not listening (SQLite, an app without its lifespan, the
  database away), and unknown or revoked tokens are never cached: a wrong token costs a look-up each time.
"""

from __future__ import annotations

import threading
import time
import weakref
from collections.abc import Callable
from typing import Any

import psycopg
from sqlalchemy import Connection, event, text
from sqlalchemy.engine import make_url
from sqlalchemy.orm import Session, UOWTransaction

from telasto.auth.access import Principal, Scope
from telasto.auth.credentials import token_hash
from telasto.db.models_auth import ApiToken, Project, ProjectMember, User

CHANNEL = "telasto_auth"
LISTENER_NAME = "telasto-auth-listener"  # its connection's application_name (pg_stat_activity shows it)
TTL_S = 5.0
MAX_PROJECT_CHARS = 120  # a project's longest name (auth.service.PROJECT_NAME)
MAX_ENTRIES = 10_000  # (token, project) pairs; beyond, the cache starts again (many tokens: a look-up each)
AUTH_MODELS = (ApiToken, User, ProjectMember, Project)
GRANTS = (ProjectMember, Project)
_CHANGED = "telasto_auth_changed"  # session.info flag: this transaction announced a change
_CACHES: weakref.WeakSet[PrincipalCache] = weakref.WeakSet()  # this process's caches, dropped at its commits

Found = tuple[Principal, Scope]


class PrincipalCache:
    """(token, named project) -> (principal, scope) for ``ttl_s``; thread-safe. ``live`` is set by the listener
    while it listens: otherwise ``get`` finds nothing and ``put`` keeps nothing."""

    def __init__(self, ttl_s: float = TTL_S, clock: Callable[[], float] = time.monotonic) -> None:
        self.ttl_s = ttl_s
        self.clock = clock
        self.live = False
        self.generation = 0  # counts the drops: a look-up that began before one must not be kept after it
        self._entries: dict[tuple[str, str | None], tuple[float, Found]] = {}
        self._lock = threading.Lock()
        _CACHES.add(self)

    def get(self, token: str, project: str | None) -> Found | None:
        if not self.live:
            return None
        with self._lock:
            entry = self._entries.get((token_hash(token), project))
        if entry is None or self.clock() - entry[0] >= self.ttl_s:
            return None
        return entry[1]

    def put(self, token: str, project: str | None, found: Found, generation: int) -> None:
        """Keep a look-up's answer, unless the cache was dropped since ``generation`` was read (before it)."""
        if project is not None and len(project) > MAX_PROJECT_CHARS:
            return  # no project has such a name (the request gets its 422): not a key to keep
        with self._lock:
            if not self.live or generation != self.generation:
                return
            if len(self._entries) >= MAX_ENTRIES:
                self._entries.clear()
            self._entries[(token_hash(token), project)] = (self.clock(), found)

    def through(self, token: str, project: str | None, look_up: Callable[[], Found | None]) -> Found | None:
        """The kept answer for (token, project), else ``look_up()``'s, kept when it found one (unless a drop
        came while it ran: the generation is read before the look-up begins)."""
        found = self.get(token, project)
        if found is not None:
            return found
        generation = self.generation
        found = look_up()
        if found is not None:
            self.put(token, project, found, generation)
        return found

    def drop(self) -> None:
        with self._lock:
            self.generation += 1
            self._entries.clear()

    def set_live(self, live: bool) -> None:
        with self._lock:
            self.live = live
        self.drop()


def announce_auth_change(connection: Connection) -> None:
    """Tell every telasto process on this PostgreSQL database, at the transaction's commit, that tokens,
    users, memberships or projects changed (a no-op on SQLite: no other process caches there)."""
    if connection.dialect.name == "postgresql":
        connection.execute(text("SELECT pg_notify(:channel, '')"), {"channel": CHANNEL})


@event.listens_for(Session, "after_flush")
def _announce_flushed_changes(session: Session, flush_context: UOWTransaction) -> None:
    # Every ORM write of an auth row (service functions, the CLI, tests) goes through a flush: announce it in
    # the same transaction, so that a rolled-back change announces nothing.
    if session.info.get(_CHANGED):
        return
    # A new token or user cannot be stale in any cache; a new membership or project can (a scope named it).
    touched = (*session.dirty, *session.deleted, *(row for row in session.new if isinstance(row, GRANTS)))
    if any(isinstance(row, AUTH_MODELS) for row in touched):
        announce_auth_change(session.connection())
        session.info[_CHANGED] = True


@event.listens_for(Session, "after_commit")
def _drop_local_caches(session: Session) -> None:
    # This process's caches drop at the commit itself, before the request that made the change answers.
    if session.info.pop(_CHANGED, False):
        for cache in list(_CACHES):
            cache.drop()


@event.listens_for(Session, "after_rollback")
def _forget_announcement(session: Session) -> None:
    session.info.pop(_CHANGED, None)


class ChangeListener:
    """A thread holding ``LISTEN telasto_auth`` on a connection of its own (not the pool's): each notification
    drops the cache; while it is not connected the cache is off. Reconnects every ``retry_s``."""

    def __init__(self, database_url: str, cache: PrincipalCache, retry_s: float = 1.0) -> None:
        self.conninfo = make_url(database_url).set(drivername="postgresql").render_as_string(hide_password=False)
        self.cache = cache
        self.retry_s = retry_s
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=LISTENER_NAME, daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5.0)
        self.cache.set_live(False)

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                with psycopg.connect(
                    self.conninfo, autocommit=True, connect_timeout=5, application_name=LISTENER_NAME
                ) as connection:
                    connection.execute(f"LISTEN {CHANNEL}")
                    self.cache.set_live(True)  # (drops too: changes made while it was away were not heard)
                    self._listen(connection)
            except psycopg.Error:
                pass  # the database is away or restarting: no cache until the listener is back
            self.cache.set_live(False)
            self._stop.wait(self.retry_s)

    def _listen(self, connection: psycopg.Connection[Any]) -> None:
        while not self._stop.is_set():
            for _ in connection.notifies(timeout=0.5):
                self.cache.drop()
