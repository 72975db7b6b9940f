"""The pages router on its own: pages render, assets are served (only assets), the nav marks the page."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from telasto.api.routers import pages
from testkit.app import pages_alone

STATIC = Path(pages.STATIC_DIR)


@pytest.fixture
def client(tmp_path: Path) -> TestClient:
    return TestClient(pages_alone(tmp_path))


@pytest.mark.parametrize(
    ("path", "heading"),
    [
        ("/", "Design library"),
        ("/runs", "Runs"),
        ("/runs/42", "Run"),
        ("/compare", "Compare runs"),
        ("/terra", "Terramechanics"),
    ],
)
def test_pages_render_with_their_module_and_no_cdn(client: TestClient, path: str, heading: str) -> None:
    response = client.get(path)
    assert response.status_code == 200
    html = response.text
    assert f"<h1>{heading}" in html
    for src in re.findall(r'(?:src|href)="([^"]+)"', html):
        assert not src.startswith(("http:", "https:", "//")), f"external asset {src}"
        if src.startswith("/static/"):
            assert (STATIC / src.removeprefix("/static/")).is_file() or src.startswith("/static/vendor/"), src
    assert "$" not in re.sub(r"<script.*?</script>", "", html, flags=re.S).replace("$job_id", "")


def test_run_page_embeds_the_run_view_and_csv(client: TestClient) -> None:
    html = client.get("/runs/42").text
    assert 'src="/viewer/job/42/"' in html and "/api/jobs/42/results.csv" in html
    assert client.get("/runs/..%2F..").status_code == 404


def test_nav_marks_the_current_page(client: TestClient) -> None:
    html = client.get("/runs/7").text
    assert '<a href="/runs" aria-current="page">Runs</a>' in html
    assert html.count('aria-current="page"') == 1


def test_static_files_are_served_and_traversal_is_refused(client: TestClient) -> None:
    assert (
        client.get("/static/js/logic.js")
        .headers["content-type"]
        .startswith(("text/javascript", "application/javascript"))
    )
    assert client.get("/static/css/app.css").status_code == 200
    assert client.get("/static/../routers/pages.py").status_code == 404
    assert client.get("/static/%2e%2e/routers/pages.py").status_code == 404
    assert client.get("/static/nothing.js").status_code == 404


def test_every_page_module_exists(client: TestClient) -> None:
    for page in pages.PAGES:
        assert (STATIC / "js" / f"{page}.js").is_file()


def test_viewer_relay_reports_a_missing_viewer(client: TestClient, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(pages, "viewer_address", lambda app: ("127.0.0.1", 9))  # nothing listens on port 9
    response = client.get("/viewer/")
    assert response.status_code == 503 and "3D view unavailable" in response.text
    redirect = client.get("/viewer/assembly/thesis_sled/2/", follow_redirects=False)
    assert redirect.status_code == 307
    assert redirect.headers["location"] == "/viewer/?websocket=ws://testserver/viewer/assembly/thesis_sled/2"
    in_project = client.get("/viewer/assembly/thesis_sled/2/?project=default", follow_redirects=False)
    assert in_project.headers["location"].endswith("/viewer/assembly/thesis_sled/2%3Fproject%3Ddefault")
    hostile = client.get("/viewer/assembly/thesis_sled/2/?project=../x", follow_redirects=False)
    assert hostile.headers["location"].endswith("/viewer/assembly/thesis_sled/2")  # not a name: dropped
    assert client.get("/viewer/?assembly=../x", follow_redirects=False).status_code == 503  # not a selection
