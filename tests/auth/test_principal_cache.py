"""The API keeps looked-up tokens between requests (``auth/principal_cache.py``) and drops them whenever any
process changes a token, a user, a membership or a project: a revocation still holds at the next request.

The cache is on only while its listener holds ``LISTEN telasto_auth`` (PostgreSQL, the app's lifespan), so
these tests run the app with its lifespan on a private PostgreSQL schema. Each makes the cache's life long
(``ttl_s``) unless it checks the time limit itself: then only a dropped cache explains a refused token.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from faults.checks import wait_until
from sqlalchemy import Engine, event, text
from telasto.auth import service
from telasto.auth.access import Principal, Scope
from telasto.auth.principal_cache import LISTENER_NAME, PrincipalCache
from telasto.db.session import session_factory
from testkit.postgres import POSTGRES_URL

from .world import ADMIN, team_app

pytestmark = pytest.mark.postgres
REPO = Path(__file__).resolve().parents[2]
LONG_TTL_S = 600.0


def _found(name: str) -> tuple[Principal, Scope]:
    principal = Principal(name=name, user_id=1)
    return principal, Scope(principal, 2, "default", False)


def test_the_cache_keeps_an_answer_for_its_ttl_and_only_while_its_listener_listens() -> None:
    now = [0.0]
    cache = PrincipalCache(ttl_s=5.0, clock=lambda: now[0])
    cache.put("secret", None, _found("mia"), cache.generation)
    assert cache.get("secret", None) is None, "not live: nothing kept"
    cache.set_live(True)
    cache.put("secret", None, _found("mia"), cache.generation)
    assert cache.get("secret", None) == _found("mia")
    assert cache.get("secret", "p1") is None, "the named project is part of the key"
    now[0] = 4.9
    assert cache.get("secret", None) is not None
    now[0] = 5.0
    assert cache.get("secret", None) is None, "no older than ttl_s"


def test_a_look_up_that_began_before_a_drop_is_not_kept() -> None:
    cache = PrincipalCache()
    cache.set_live(True)
    before = cache.generation  # read before the look-up's query
    cache.drop()  # a change commits while the look-up runs
    cache.put("secret", None, _found("mia"), before)
    assert cache.get("secret", None) is None
    cache.put("secret", "p" * 121, _found("mia"), cache.generation)
    assert cache.get("secret", "p" * 121) is None, "no key longer than a project's name"
    cache.put("secret", None, _found("mia"), cache.generation)
    cache.set_live(False)
    assert cache.get("secret", None) is None, "a listener gone turns the cache off and drops it"


def test_through_looks_up_once_and_keeps_nothing_a_drop_overtook() -> None:
    cache = PrincipalCache()
    cache.set_live(True)
    calls: list[str] = []

    def look_up() -> tuple[Principal, Scope]:
        calls.append("query")
        return _found("mia")

    assert cache.through("secret", None, look_up) == _found("mia")
    assert cache.through("secret", None, look_up) == _found("mia")
    assert calls == ["query"], "the second answer came from the cache"

    def overtaken() -> tuple[Principal, Scope]:
        cache.drop()  # a change commits while this look-up runs
        return _found("ada")

    assert cache.through("other", None, overtaken) == _found("ada"), "the caller still gets its answer"
    assert cache.get("other", None) is None, "but it is not kept past the drop"
    assert cache.through("gone", None, lambda: None) is None and cache.get("gone", None) is None


class TokenLookUps:
    """Counts the statements that read ``api_tokens`` on an engine."""

    def __init__(self, engine: Engine) -> None:
        self.count = 0
        event.listen(engine, "before_cursor_execute", self._seen)
        self.engine = engine

    def _seen(self, *args: Any) -> None:
        statement = str(args[2])
        self.count += statement.lstrip().upper().startswith("SELECT") and "api_tokens" in statement

    def close(self) -> None:
        event.remove(self.engine, "before_cursor_execute", self._seen)


@contextmanager
def served(engine: Engine, tmp_path: Path) -> Iterator[tuple[TestClient, PrincipalCache, dict[str, str]]]:
    """The team app with its lifespan (so its listener), users mia (member of p1) and olga (p1's owner) with a
    token each, the cache's life long; yields (client, cache, tokens by user)."""
    with session_factory(engine)() as session:
        for user in ("olga", "mia"):
            service.add_user(session, user)
        service.create_project(session, "p1", service.principal_of(session, service.get_user(session, "olga")))
        service.set_member(session, ADMIN, "p1", "mia", "member")
        tokens = {user: service.create_token(session, user, "test")[1] for user in ("olga", "mia")}
    app = team_app(engine, tmp_path, database_url=schema_url(engine))  # the reaper on the same schema
    cache: PrincipalCache = app.state.principal_cache
    cache.ttl_s = LONG_TTL_S
    with TestClient(app, follow_redirects=False) as client:
        wait_until(lambda: cache.live, 10.0, "the listener to listen")
        yield client, cache, tokens


def schema_url(engine: Engine) -> str:
    """The URL of the engine's private schema (the fixture sets it in ``connect_args``), for other processes."""
    with engine.connect() as connection:
        schema = connection.execute(text("SHOW search_path")).scalar_one()
    return f"{POSTGRES_URL}?options=-csearch_path%3D{schema}"


def _get(client: TestClient, token: str, path: str = "/api/auth/me", **params: str) -> int:
    return client.get(path, params=params, headers={"Authorization": f"Bearer {token}"}).status_code


def test_a_token_is_looked_up_once_then_served_from_the_cache(seeded_postgres_engine: Engine, tmp_path: Path) -> None:
    with served(seeded_postgres_engine, tmp_path) as (client, _cache, tokens):
        look_ups = TokenLookUps(seeded_postgres_engine)
        try:
            assert [_get(client, tokens["mia"]) for _ in range(5)] == [200] * 5
            assert _get(client, tokens["mia"], "/api/jobs", project="p1") == 200
            assert _get(client, tokens["mia"], "/api/jobs", project="p1") == 200
            assert client.get("/", headers={"Authorization": f"Bearer {tokens['mia']}"}).status_code == 200
        finally:
            look_ups.close()
        assert look_ups.count == 2, "one look-up per (token, named project); the page shares the API's"
        assert _get(client, "not-a-token") == 401 and _get(client, "not-a-token") == 401


def test_revoking_through_the_api_holds_at_the_next_request(seeded_postgres_engine: Engine, tmp_path: Path) -> None:
    with served(seeded_postgres_engine, tmp_path) as (client, _cache, tokens):
        assert _get(client, tokens["mia"]) == 200
        mine = client.get("/api/tokens", headers={"Authorization": f"Bearer {tokens['mia']}"}).json()["items"]
        revoked = client.delete(f"/api/tokens/{mine[0]['id']}", headers={"Authorization": f"Bearer {tokens['mia']}"})
        assert revoked.status_code == 200
        assert _get(client, tokens["mia"]) == 401
        assert client.get("/", headers={"Authorization": f"Bearer {tokens['mia']}"}).status_code == 303


def test_a_membership_removed_holds_at_the_next_request(seeded_postgres_engine: Engine, tmp_path: Path) -> None:
    with served(seeded_postgres_engine, tmp_path) as (client, _cache, tokens):
        assert _get(client, tokens["mia"], "/api/jobs", project="p1") == 200
        owner = {"Authorization": f"Bearer {tokens['olga']}", "Origin": "http://testserver"}
        assert client.delete("/api/projects/p1/members/mia", headers=owner).status_code == 204
        assert _get(client, tokens["mia"], "/api/jobs", project="p1") == 404


def test_a_revocation_by_another_process_arrives_by_notification(
    seeded_postgres_engine: Engine, tmp_path: Path
) -> None:
    """The CLI in a process of its own: only the notification can tell this server's cache."""
    with served(seeded_postgres_engine, tmp_path) as (client, _cache, tokens):
        assert _get(client, tokens["mia"]) == 200
        token_id = client.get("/api/tokens", headers={"Authorization": f"Bearer {tokens['mia']}"}).json()["items"]
        env = {
            **os.environ,
            "TELASTO_DATABASE_URL": schema_url(seeded_postgres_engine),
            "TELASTO_STORAGE_DIR": str(tmp_path),
        }
        command = [sys.executable, "-m", "telasto.cli", "tokens", "revoke", str(token_id[0]["id"])]
        done = subprocess.run(command, env=env, cwd=REPO, capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        wait_until(lambda: _get(client, tokens["mia"]) == 401, 2.0, "the revoked token to be refused")


def test_a_change_made_by_hand_holds_within_the_ttl(seeded_postgres_engine: Engine, tmp_path: Path) -> None:
    """SQL around telasto announces nothing: the cached principal stays at most ``ttl_s`` (the documented
    bound; this also shows the cache is in use)."""
    with served(seeded_postgres_engine, tmp_path) as (client, cache, tokens):
        now = [0.0]
        cache.clock = lambda: now[0]
        assert _get(client, tokens["olga"]) == 200
        with seeded_postgres_engine.begin() as connection:
            connection.execute(text("UPDATE api_tokens SET revoked_at = now()"))
        assert _get(client, tokens["olga"]) == 200, "kept: nothing told the cache"
        now[0] = LONG_TTL_S
        assert _get(client, tokens["olga"]) == 401


def test_without_its_listener_the_cache_is_off_until_it_is_back(seeded_postgres_engine: Engine, tmp_path: Path) -> None:
    with served(seeded_postgres_engine, tmp_path) as (client, cache, tokens):
        assert _get(client, tokens["olga"]) == 200
        before = cache.generation
        with seeded_postgres_engine.begin() as connection:
            ended = connection.execute(
                text("SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE application_name = :name"),
                {"name": LISTENER_NAME},
            ).all()
        assert ended, "the listener's connection was found"
        # turned off (a drop), then on again (another): ~retry_s later
        wait_until(lambda: cache.live and cache.generation >= before + 2, 10.0, "the listener to reconnect")
        with seeded_postgres_engine.begin() as connection:
            connection.execute(text("UPDATE api_tokens SET revoked_at = now()"))  # by hand: no notification
        assert _get(client, tokens["olga"]) == 401, "a reconnected listener starts from an empty cache"
