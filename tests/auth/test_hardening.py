"""Token scopes, the cross-site write check, the security headers and the audit log, in the team-mode world
(``world.py``: p1 with an owner, a member, a viewer; an outsider) and in embedded mode."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine
from telasto.auth import service
from telasto.auth.constants import SESSION_COOKIE
from telasto.cli import main as cli_main
from telasto.config import get_settings
from testkit.app import app_on

from .world import World, build_world

P1 = {"project": "p1"}
OWN_ORIGIN = {"Origin": "http://testserver"}
TEMPLATES = Path(__file__).resolve().parents[2] / "backend" / "telasto" / "api" / "templates"


def _read_token(world: World, user: str = "mia") -> str:
    with world.session() as session:
        return service.create_token(session, user, "dashboard", "read")[1]


def test_a_read_token_reads_and_is_refused_writes(world: World) -> None:
    dashboard = TestClient(world.app, headers={"Authorization": f"Bearer {_read_token(world)}"})
    assert dashboard.get("/api/jobs", params=P1).status_code == 200
    assert dashboard.get(f"/api/studies/{world.study_id}", params=P1).status_code == 200
    spec = world.spec_copy("templates")
    refused = dashboard.post("/api/templates", params=P1, json=spec)
    assert refused.status_code == 403 and "scope 'read'" in str(refused.json()["detail"])
    assert dashboard.post("/api/tokens", json={"label": "escalate"}).status_code == 403  # no full token from it
    assert dashboard.post(f"/api/jobs/{world.job_id}/cancel", params=P1).status_code == 403
    check = {"name": "s", "base": {"assembly": "p1-assemblies"}, "speeds_kmh": [20]}
    assert dashboard.post("/api/studies/check", params=P1, json=check).status_code == 200  # stores nothing
    assert world.client("member").post("/api/templates", params=P1, json=spec).status_code == 201  # full token


def test_read_tokens_from_the_api_and_the_cli_say_their_scope(
    seeded_sqlite_engine: Engine, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """SQLite only: the CLI reads the database URL, and the PostgreSQL fixture's private schema is not in it."""
    world = build_world(seeded_sqlite_engine, tmp_path)
    made = world.client("member").post("/api/tokens", json={"label": "grafana", "scope": "read"})
    assert made.status_code == 201 and made.json()["scope"] == "read"
    listed = {t["label"]: t["scope"] for t in world.client("member").get("/api/tokens").json()["items"]}
    assert listed["grafana"] == "read" and listed["test"] == "full"
    assert world.client("member").post("/api/tokens", json={"scope": "admin"}).status_code == 422
    monkeypatch.setenv("TELASTO_DATABASE_URL", world.engine.url.render_as_string(hide_password=False))
    get_settings.cache_clear()
    try:
        assert cli_main(["tokens", "create", "mia", "--scope", "read", "--label", "wall"]) == 0  # a member
        secret = capsys.readouterr().out.strip()
    finally:
        get_settings.cache_clear()
    wall = TestClient(world.app, headers={"Authorization": f"Bearer {secret}"})
    assert wall.get("/api/jobs", params=P1).status_code == 200
    assert wall.post(f"/api/jobs/{world.job_id}/cancel", params=P1).status_code == 403  # mia may; the token not


def test_cookie_writes_need_a_same_origin_browser(world: World) -> None:
    browser = TestClient(world.app, cookies={SESSION_COOKIE: world.tokens["member"]})
    spec = world.spec_copy("templates")
    bare = browser.post("/api/templates", params=P1, json=spec)
    assert bare.status_code == 403 and bare.json()["detail"][0]["type"] == "csrf"
    for evil in (
        {"Origin": "https://evil.example"},
        {"Sec-Fetch-Site": "cross-site"},
        {"Sec-Fetch-Site": "same-site", "Origin": "http://testserver:9999"},
        {"Origin": "null"},
    ):
        assert browser.post("/api/templates", params=P1, json=spec, headers=evil).status_code == 403, evil
    assert browser.get("/api/jobs", params=P1).status_code == 200  # reads need no proof
    same = {**OWN_ORIGIN, "Sec-Fetch-Site": "same-origin"}
    assert browser.post("/api/templates", params=P1, json=spec, headers=same).status_code == 201


def test_bearer_requests_are_exempt_from_the_origin_check(world: World) -> None:
    spec = world.spec_copy("templates")
    answer = world.client("member").post(
        "/api/templates", params=P1, json=spec, headers={"Origin": "https://x.example"}
    )
    assert answer.status_code == 201


def test_embedded_mode_refuses_writes_from_another_site(seeded_engine: Engine) -> None:
    """No log-in on a local server, so any page could post to it: the Origin check is its only guard."""
    client = TestClient(app_on(seeded_engine))
    check = {"name": "s", "base": {"assembly": "thesis-sled-type1"}, "speeds_kmh": [20]}
    assert client.post("/api/studies/check", json=check, headers={"Origin": "http://evil.example"}).status_code == 403
    assert client.post("/api/studies/check", json=check).status_code == 200  # a script or the CLI: no Origin
    assert client.post("/api/studies/check", json=check, headers=OWN_ORIGIN).status_code == 200


def test_pages_carry_a_strict_policy_and_no_inline_script(world: World) -> None:
    browser = TestClient(world.app, cookies={SESSION_COOKIE: world.tokens["member"]})
    for path in ("/", "/runs", "/studies", "/compare", "/validation", "/terra", "/login", f"/runs/{world.job_id}"):
        page = browser.get(path, params=P1)
        assert page.status_code == 200, path
        policy = page.headers["content-security-policy"]
        assert "script-src 'self'" in policy and "frame-ancestors 'none'" in policy and "unsafe" not in policy
        assert page.headers["x-content-type-options"] == "nosniff"
        assert page.headers["referrer-policy"] == "same-origin" and page.headers["x-frame-options"] == "DENY"
        assert not re.search(r"<script(?![^>]*\bsrc=)[^>]*>", page.text), f"inline script on {path}"
        assert not re.search(r"\son[a-z]+\s*=", page.text), f"inline handler on {path}"
    api = browser.get("/api/jobs", params=P1)
    assert "frame-ancestors 'none'" in api.headers["content-security-policy"]


def test_no_template_holds_an_inline_script_or_style() -> None:
    for template in TEMPLATES.glob("*.html"):
        text = template.read_text(encoding="utf-8")
        assert not re.search(r"<script(?![^>]*\bsrc=)[^>]*>", text), template.name
        assert not re.search(r"\s(on[a-z]+|style)\s*=", text), template.name
        assert "<style" not in text and "javascript:" not in text, template.name


def test_the_relayed_viewer_may_be_framed_by_the_run_page_only(world: World) -> None:
    answer = TestClient(world.app, cookies={SESSION_COOKIE: world.tokens["member"]}).get(
        f"/viewer/job/{world.job_id}/", params=P1
    )
    assert answer.headers["content-security-policy"] == "frame-ancestors 'self'"
    assert answer.headers["x-frame-options"] == "SAMEORIGIN"


def test_owners_read_the_audit_log_of_their_project(world: World) -> None:
    mia = TestClient(world.app, client=("192.0.2.5", 4000))
    assert mia.post("/api/auth/login", json={"username": "mia", "password": "wrong"}).status_code == 401
    assert mia.post("/api/auth/login", json={"username": "mia", "password": "correct horse"}).status_code == 200
    assert mia.post("/api/auth/logout", headers=OWN_ORIGIN).status_code == 204
    world.client("owner").put("/api/projects/p1/members/vic", json={"role": "member"})
    TestClient(world.app).post("/api/auth/login", json={"username": "nora", "password": "wrong"})  # not of p1
    log = world.client("owner").get("/api/audit/p1")
    assert log.status_code == 200
    seen = [(e["event"], e["user_name"], e["client"]) for e in reversed(log.json()["items"])]
    for wanted in [
        ("login_failed", "mia", "192.0.2.5"),
        ("login_ok", "mia", "192.0.2.5"),
        ("token_created", "mia", None),
        ("token_revoked", "mia", "192.0.2.5"),
    ]:
        assert wanted in seen, wanted
    changes = [e for e in log.json()["items"] if e["event"] == "role_changed" and e["user_name"] == "vic"]
    assert changes[0]["actor"] == "olga" and changes[0]["detail"] == "p1: viewer -> member"
    assert all(user != "nora" for _, user, _ in seen)  # not a member of p1
    assert world.client("member").get("/api/audit/p1").status_code == 403
    assert world.client("outsider").get("/api/audit/p1").status_code == 404
