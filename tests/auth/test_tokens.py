"""Tokens and log-in: hashed at rest, revocation effective at the very next request, the browser session,
embedded mode without a log-in, and a non-loopback address that never gets the embedded free pass."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, select
from sqlalchemy.orm import Session
from telasto.auth import service
from telasto.auth.constants import SESSION_COOKIE
from telasto.cli import main as cli_main
from telasto.db.models_auth import ApiToken
from testkit.app import app_on

from .world import World

SAME_ORIGIN = {"Origin": "http://testserver"}  # the test client's host: what a browser sends on a write


def test_tokens_are_stored_only_as_hashes(world: World) -> None:
    with world.session() as session:
        stored = set(session.scalars(select(ApiToken.token_hash)))
    assert not stored & set(world.tokens.values())
    assert all(len(value) == 64 for value in stored)


def test_revoking_a_token_through_the_api_takes_effect_at_once(world: World) -> None:
    member = world.client("member")
    created = member.post("/api/tokens", json={"label": "laptop"})
    assert created.status_code == 201
    spare = TestClient(world.app, headers={"Authorization": f"Bearer {created.json()['token']}"})
    assert spare.get("/api/jobs", params={"project": "p1"}).status_code == 200
    assert member.delete(f"/api/tokens/{created.json()['id']}").json()["revoked_at"] is not None
    assert spare.get("/api/jobs", params={"project": "p1"}).status_code == 401
    stream = spare.get(f"/api/jobs/{world.job_id}/events")
    assert stream.status_code == 401
    listed = {t["id"]: t for t in member.get("/api/tokens").json()["items"]}
    assert listed[created.json()["id"]]["revoked_at"] is not None and "token" not in listed[created.json()["id"]]


def test_a_user_cannot_revoke_someone_elses_token(world: World) -> None:
    theirs = world.own_token_id("owner")
    assert world.client("member").delete(f"/api/tokens/{theirs}").status_code == 404


def test_revoking_with_the_cli_takes_effect_at_once(
    seeded_sqlite_engine: Engine, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from telasto.config import get_settings

    from .world import build_world

    world = build_world(seeded_sqlite_engine, tmp_path)
    monkeypatch.setenv("TELASTO_DATABASE_URL", seeded_sqlite_engine.url.render_as_string(hide_password=False))
    get_settings.cache_clear()
    try:
        assert cli_main(["tokens", "create", "mia", "--label", "cli"]) == 0
        secret = capsys.readouterr().out.strip().splitlines()[-1]
        client = TestClient(world.app, headers={"Authorization": f"Bearer {secret}"})
        assert client.get("/api/auth/me").json()["name"] == "mia"
        with world.session() as session:
            token_id = max(t.id for t, _ in service.list_tokens(session))
        assert cli_main(["tokens", "revoke", str(token_id)]) == 0
        assert client.get("/api/auth/me").status_code == 401
        assert cli_main(["tokens", "revoke", "99999"]) == 2  # a CLI error, not a traceback
    finally:
        get_settings.cache_clear()


def test_browser_login_sets_an_httponly_cookie_and_logout_revokes_it(world: World) -> None:
    browser = TestClient(world.app, follow_redirects=False)
    assert browser.get("/").status_code == 303
    assert browser.post("/api/auth/login", json={"username": "mia", "password": "wrong one"}).status_code == 401
    answer = browser.post("/api/auth/login", json={"username": "mia", "password": "correct horse"})
    assert answer.status_code == 200 and answer.json()["projects"] == {"p1": "member"}
    cookie = answer.headers["set-cookie"]
    assert SESSION_COOKIE in cookie and "HttpOnly" in cookie and "samesite=strict" in cookie.lower()
    assert browser.get("/").status_code == 200
    assert browser.get("/api/jobs", params={"project": "p1"}).status_code == 200
    session_token = browser.cookies[SESSION_COOKIE]
    assert browser.post("/api/auth/logout", headers=SAME_ORIGIN).status_code == 204  # as a browser sends it
    again = TestClient(world.app, cookies={SESSION_COOKIE: session_token}, follow_redirects=False)
    assert again.get("/api/auth/me").status_code == 401  # the session's token was revoked, not just forgotten


def test_login_with_a_token_and_with_a_revoked_one(world: World) -> None:
    browser = TestClient(world.app)
    assert browser.post("/api/auth/login", json={"token": world.tokens["revoked"]}).status_code == 401
    assert browser.post("/api/auth/login", json={"token": world.tokens["viewer"]}).json()["name"] == "vic"
    assert browser.get("/api/auth/me").json()["projects"] == {"p1": "viewer"}


def test_embedded_mode_needs_no_login_and_names_the_local_user(seeded_engine: Engine) -> None:
    client = TestClient(app_on(seeded_engine))
    assert client.get("/api/auth/me").json()["name"] == "local"
    assert client.get("/api/auth/me").json()["team_mode"] is False
    assert client.get("/api/materials").status_code == 200


def test_an_embedded_server_reached_on_a_network_address_asks_for_a_login(seeded_engine: Engine) -> None:
    """A mistaken non-loopback bind (``telasto serve --host 0.0.0.0``) must not open the workbench."""
    app = app_on(seeded_engine)
    remote = TestClient(app, base_url="http://192.0.2.10", follow_redirects=False)
    assert remote.get("/api/materials").status_code == 401
    assert remote.get("/").status_code == 303
    assert remote.get("/api/health").status_code == 200
    assert TestClient(app, base_url="http://127.0.0.1").get("/api/materials").status_code == 200


def test_an_open_event_stream_ends_when_its_token_is_revoked(world: World) -> None:
    """A live SSE stream re-checks its token at every poll: revoking it ends the stream within a poll."""
    import time

    job_id = world.new_job()  # stays queued: without the revocation its stream would never end
    with world.session() as session:
        token, secret = service.create_token(session, "mia", "stream")
    client = TestClient(world.app, headers={"Authorization": f"Bearer {secret}"})
    with client.stream("GET", f"/api/jobs/{job_id}/events") as response:
        assert response.status_code == 200
        lines = response.iter_lines()
        assert next(line for line in lines if line.startswith("data: "))
        with world.session() as session:
            service.revoke_token(session, token.id)
        started = time.monotonic()
        rest = list(lines)  # returns once the server ends the stream
    assert time.monotonic() - started < 5.0 and not [line for line in rest if line.startswith("data: ")]


def test_the_one_token_query_gives_every_membership_and_none(world: World) -> None:
    """``principal_for_token`` joins the memberships into its one query: a user with several, and one with none."""
    owner = world.client("owner")
    assert owner.post("/api/projects", json={"name": "p-extra"}).status_code == 201
    loner = world.new_user()
    with world.session() as session:
        olga = service.get_user(session, "olga")
        expected = service.principal_of(session, olga)
        got = service.principal_for_token(session, world.tokens["owner"])
        _, loner_secret = service.create_token(session, loner, "alone", scope="read")
        alone = service.principal_for_token(session, loner_secret)
        revoked = service.principal_for_token(session, world.tokens["revoked"])
        olga_id = olga.id
    assert got is not None and dict(got.roles) == dict(expected.roles) and len(got.roles) >= 2
    assert (got.name, got.user_id, got.read_only) == ("olga", olga_id, False) and got.token_id is not None
    assert alone is not None and alone.name == loner and dict(alone.roles) == {} and alone.read_only
    assert revoked is None


@pytest.fixture
def now(monkeypatch: pytest.MonkeyPatch) -> list[float]:
    """The streams' clock (``time.monotonic`` in the jobs router), moved by hand."""
    from telasto.api.routers import jobs as jobs_router

    clock = [1000.0]
    monkeypatch.setattr(jobs_router.time, "monotonic", lambda: clock[0])
    return clock


@pytest.fixture
def looked(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The secrets of every token look-up (``service.principal_and_scope``) made from here on."""
    seen: list[str] = []
    real = service.principal_and_scope

    def counted(session: Session, secret: str, project: str | None) -> Any:
        seen.append(secret)
        return real(session, secret, project)

    monkeypatch.setattr(service, "principal_and_scope", counted)
    return seen


def test_a_stream_looks_its_token_up_at_most_once_a_second(world: World, now: list[float], looked: list[str]) -> None:
    """StreamAccess re-checks the token every ACCESS_RECHECK_S, not at every 0.2 s poll; a revoked token ends it."""
    from telasto.api.routers import jobs as jobs_router
    from telasto.auth.access import SYSTEM_SCOPE, scope_of
    from telasto_jobs.errors import JobNotFoundError

    with world.session() as session:
        token, secret = service.create_token(session, "mia", "stream")
    access = jobs_router.StreamAccess(SYSTEM_SCOPE, secret, checked_at=now[0])
    with world.session() as session:
        for _ in range(4):  # polls within the second: the principal from the request is used
            now[0] += 0.2
            access.bind(session)
        assert looked == [] and scope_of(session).principal is SYSTEM_SCOPE.principal
        now[0] += 0.2  # a second after the request's look-up
        access.bind(session)
        assert looked == [secret] and scope_of(session).principal.name == "mia"
        service.revoke_token(session, token.id)
        now[0] += jobs_router.ACCESS_RECHECK_S
        with pytest.raises(JobNotFoundError):
            access.bind(session)


def test_streams_of_one_token_share_their_recheck_through_the_apps_cache(
    world: World, now: list[float], looked: list[str]
) -> None:
    """Twenty streams of one user re-check their token through the app's cache: one look-up, not one each."""
    from telasto.api.routers import jobs as jobs_router
    from telasto.auth.access import SYSTEM_SCOPE, scope_of
    from telasto.auth.principal_cache import PrincipalCache

    cache = PrincipalCache()
    cache.set_live(True)  # as the app's listener does while it listens
    with world.session() as session:
        _token, secret = service.create_token(session, "mia", "streams")
    streams = [jobs_router.StreamAccess(SYSTEM_SCOPE, secret, checked_at=now[0], cache=cache) for _ in range(20)]
    now[0] += jobs_router.ACCESS_RECHECK_S
    with world.session() as session:
        for access in streams:
            access.bind(session)
            assert scope_of(session).principal.name == "mia"
    assert looked == [secret]
