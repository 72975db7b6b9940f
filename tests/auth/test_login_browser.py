"""The log-in page in a real browser: a team-mode server (uvicorn subprocess, SQLite, ``TELASTO_AUTH=required``)
sends a visitor to /login, refuses a wrong password, logs a user in to the page they asked for and out again."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from telasto.auth import service
from telasto.auth.access import Principal
from telasto.db.session import make_engine, session_factory, upgrade_database

REPO = Path(__file__).resolve().parents[2]
CHROMIUM = "/usr/bin/chromium"
ARTIFACTS = REPO / "test-artifacts"


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@pytest.fixture(scope="module")
def team_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    storage = tmp_path_factory.mktemp("team-login")
    url = f"sqlite:///{storage / 'telasto.db'}"
    upgrade_database(url)
    engine = make_engine(url)
    with session_factory(engine)() as session:
        service.add_user(session, "mia", "correct horse")
        service.set_member(session, Principal("admin", everywhere=True), "default", "mia", "member")
    engine.dispose()
    port = _free_port()
    env = {
        **os.environ,
        "TELASTO_AUTH": "required",
        "TELASTO_STORAGE_DIR": str(storage),
        "TELASTO_DATABASE_URL": url,
        "TELASTO_EMBEDDED_WORKER": "false",
        "TELASTO_VIEWER_ENABLED": "false",
    }
    log = open(storage / "api.log", "wb")  # noqa: SIM115 - closed below, after the server
    server = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "uvicorn",
            "telasto.api.app:create_app",
            "--factory",
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
            "--log-level",
            "warning",
        ],
        cwd=REPO,
        env=env,
        stdout=log,
        stderr=log,
    )
    base = f"http://127.0.0.1:{port}"
    try:
        _wait_up(base, server)
        yield base
    finally:
        server.terminate()
        server.wait(10)
        log.close()


def _wait_up(base: str, server: subprocess.Popen[bytes]) -> None:
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and server.poll() is None:
        try:
            if httpx.get(f"{base}/api/health", timeout=1).status_code == 200:
                return
        except httpx.HTTPError:
            time.sleep(0.2)
    raise RuntimeError("the team-mode server did not come up")


def test_login_page_logs_in_and_out(team_server: str) -> None:
    sync_api = pytest.importorskip("playwright.sync_api")
    if not os.path.exists(CHROMIUM):
        pytest.skip("Debian chromium missing")
    ARTIFACTS.mkdir(exist_ok=True)
    assert httpx.get(f"{team_server}/api/jobs", timeout=5).status_code == 401
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, headless=True, args=["--no-sandbox"])
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 700})
            page.goto(f"{team_server}/runs")
            assert page.url.endswith("/login?next=/runs")
            page.fill("#login-user", "mia")
            page.fill("#login-password", "wrong password")
            page.click("button[type=submit]")
            page.wait_for_selector("#login-error:not([hidden])")
            assert "wrong password" in page.inner_text("#login-error")
            page.screenshot(path=str(ARTIFACTS / "login-refused.png"))
            page.fill("#login-password", "correct horse")
            page.click("button[type=submit]")
            page.wait_for_url(f"{team_server}/runs")
            page.wait_for_selector("#account .who")
            assert page.inner_text("#account .who") == "mia"
            page.screenshot(path=str(ARTIFACTS / "login-done.png"))
            cookie = next(c for c in page.context.cookies() if c["name"] == "telasto_session")
            assert cookie["httpOnly"] and cookie["sameSite"] == "Strict"
            page.click("#account button")
            page.wait_for_url(f"{team_server}/login")
            page.goto(f"{team_server}/")
            assert "/login" in page.url
        finally:
            browser.close()


PAGES = ("/", "/runs", "/studies", "/compare", "/validation", "/terra")


def test_pages_run_under_the_content_security_policy(team_server: str) -> None:
    """Each page, logged in, in chromium: its scripts run (the account name is filled in by them) and the
    browser reports no CSP violation; an inline script injected on purpose is blocked and reported (so the
    policy is enforced and the check would see a violation)."""
    sync_api = pytest.importorskip("playwright.sync_api")
    if not os.path.exists(CHROMIUM):
        pytest.skip("Debian chromium missing")
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, headless=True, args=["--no-sandbox"])
        try:
            page = browser.new_page()
            messages: list[str] = []
            page.on("console", lambda message: messages.append(message.text))
            page.goto(f"{team_server}/login")
            page.fill("#login-user", "mia")
            page.fill("#login-password", "correct horse")
            page.click("button[type=submit]")
            page.wait_for_url(f"{team_server}/")
            for path in PAGES:
                page.goto(f"{team_server}{path}")
                page.wait_for_selector("#account .who")
                assert page.inner_text("#account .who") == "mia", path
            assert not [m for m in messages if "Content Security Policy" in m], messages
            page.evaluate(
                "document.body.append(Object.assign(document.createElement('script'),"
                " {textContent: 'window.injected = 1'}))"
            )
            page.wait_for_timeout(200)
            assert page.evaluate("window.injected") is None
            assert [m for m in messages if "Content Security Policy" in m]
        finally:
            browser.close()
