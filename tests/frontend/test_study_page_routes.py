"""The studies, study and validation pages: routes, the friendly 404, the nav, and their node logic tests."""

from __future__ import annotations

from collections.abc import Iterator
from datetime import UTC, datetime
from pathlib import Path

import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient
from sqlalchemy import Engine
from telasto.api.deps import get_engine
from telasto.api.routers import pages
from telasto.db.models_studies import Study
from telasto.db.session import session_factory
from testkit.app import pages_alone

HERE = Path(__file__).resolve().parent


@pytest.fixture
def db_client(sqlite_engine: Engine) -> Iterator[tuple[TestClient, Engine]]:
    """The pages router alone on a migrated SQLite database."""
    app = FastAPI()
    app.include_router(pages.router)
    app.dependency_overrides[get_engine] = lambda: sqlite_engine
    yield TestClient(app), sqlite_engine


def _add_study(engine: Engine) -> int:
    with session_factory(engine)() as session:
        study = Study(
            name="wheels",
            description="",
            base_assembly="thesis-sled-type1",
            base_revision=1,
            spec={},
            settings={"end_time_s": 1.0},
            speeds_kmh=[25.0],
            created_by="test",
            created_at=datetime.now(UTC),
        )
        session.add(study)
        session.commit()
        return int(study.id)


@pytest.mark.parametrize(
    ("path", "heading", "module"),
    [
        ("/studies", "Design studies", "studies"),
        ("/validation", "Validation", "validation"),
    ],
)
def test_list_and_validation_pages_render(
    db_client: tuple[TestClient, Engine], path: str, heading: str, module: str
) -> None:
    client, _ = db_client
    response = client.get(path)
    assert response.status_code == 200
    assert f"<h1>{heading}" in response.text and f'src="/static/js/{module}.js"' in response.text
    assert "$" not in response.text.replace("$(", "")


def test_study_page_at_its_stable_url(db_client: tuple[TestClient, Engine]) -> None:
    client, engine = db_client
    study_id = _add_study(engine)
    response = client.get(f"/studies/{study_id}")
    assert response.status_code == 200
    html = response.text
    assert f'<span id="study-id">{study_id}</span>' in html
    assert f'href="/api/studies/{study_id}/comparison.csv"' in html
    assert f'href="/api/studies/{study_id}/comparison.json"' in html
    assert f'href="/validation?study={study_id}"' in html
    assert 'id="plot-curves"' in html and 'id="comparison"' in html and 'src="/static/js/study.js"' in html
    assert '<a href="/studies" aria-current="page">Studies</a>' in html and html.count('aria-current="page"') == 1


def test_studies_page_has_the_new_study_panel(db_client: tuple[TestClient, Engine]) -> None:
    client, _ = db_client
    html = client.get("/studies").text
    for part in (
        'id="new-study"',
        '<textarea id="spec-text"',
        'id="load-example"',
        'id="spec-check"',
        'id="spec-create"',
        'id="spec-confirm-wrap" hidden',
        'id="spec-error" role="alert"',
    ):
        assert part in html, part
    assert ">Load the example<" in html and ">Check<" in html and ">Create and run<" in html


def test_study_page_has_the_add_variants_panel(db_client: tuple[TestClient, Engine]) -> None:
    client, engine = db_client
    html = client.get(f"/studies/{_add_study(engine)}").text
    for part in (
        'id="extend-panel"',
        '<textarea id="extend-text"',
        'id="extend-submit"',
        ">Add and run<",
        'id="extend-confirm-wrap" hidden',
        'id="extend-error" role="alert"',
    ):
        assert part in html, part


@pytest.mark.parametrize("path", ["/studies/999", "/studies/abc", "/studies/1%3Cb%3E", "/studies/" + "9" * 20])
def test_unknown_study_is_a_friendly_404_page(db_client: tuple[TestClient, Engine], path: str) -> None:
    client, _ = db_client
    response = client.get(path)
    assert response.status_code == 404
    assert response.headers["content-type"].startswith("text/html")
    html = response.text
    assert "<h1>Not found" in html and "There is no study" in html and 'href="/studies"' in html
    assert "<b>" not in html  # the id is escaped
    assert '<nav aria-label="Main">' in html


def test_study_page_without_a_database_still_renders(tmp_path: Path) -> None:
    """The page router alone (no migrated database): the page asks the API itself and shows its own 404."""
    response = TestClient(pages_alone(tmp_path)).get("/studies/5")
    assert response.status_code == 200 and '<span id="study-id">5</span>' in response.text


def test_nav_has_studies_and_validation_in_order() -> None:
    html = pages.render_page("validation")
    nav = html.split('<nav aria-label="Main">', 1)[1].split("</nav>", 1)[0]
    hrefs = [part.split('"', 1)[0] for part in nav.split('href="')[1:]]
    assert hrefs == ["/", "/runs", "/compare", "/studies", "/validation", "/terra"]
    assert '<a href="/validation" aria-current="page">Validation</a>' in nav
