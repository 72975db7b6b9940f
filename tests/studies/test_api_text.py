"""Study specs as YAML or JSON text, the check endpoint, the confirm answer and the shipped examples endpoint."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from fastapi.testclient import TestClient
from sqlalchemy import Engine
from telasto.api.routers.study_examples import get_examples_dir
from telasto.db.session import session_factory
from telasto.errors import describe
from telasto.studies.spec import StudySpec
from telasto.studies.spec_text import SpecTextError, field_line, parse_model
from telasto_jobs import interface

from .test_api import EXAMPLE, SMALL, api

__all__ = ["api"]

YAML_HEADERS = {"Content-Type": "application/yaml"}
SMALL_YAML = yaml.safe_dump(SMALL, sort_keys=False)


def _jobs_queued(engine: Engine) -> int:
    with session_factory(engine)() as session:
        return int(interface.list_jobs(session)[1])


def test_yaml_body_creates_a_study(api: tuple[TestClient, Engine]) -> None:
    client, _ = api
    response = client.post("/api/studies", content=SMALL_YAML, headers=YAML_HEADERS)
    assert response.status_code == 201, response.text
    assert response.json()["progress"]["total"] == 4
    extended = client.post(
        f"/api/studies/{response.json()['id']}/variants",
        headers=YAML_HEADERS,
        content="variants:\n  - name: teeth9\n    changes: {sprocket.teeth: 9}\n",
    )
    assert extended.status_code == 202, extended.text
    assert extended.json()["progress"]["total"] == 6


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("name: x\nbase: {assembly: thesis-sled-type1\nspeeds_kmh: [10]\n", "line 3"),
        (
            "name: x\nbase:\n  assembly: thesis-sled-type1\nspeeds_kmh: [10]\nsettings:\n  end_time_s: -1\n",
            "settings.end_time_s (line 6)",
        ),
        ("- just\n- a list\n", "expected a mapping"),
        ("", "empty"),
    ],
)
def test_bad_yaml_is_refused_naming_the_line(api: tuple[TestClient, Engine], text: str, fragment: str) -> None:
    client, engine = api
    response = client.post("/api/studies", content=text, headers=YAML_HEADERS)
    assert response.status_code == 422 and fragment in describe(response.json()["detail"]), response.text
    assert _jobs_queued(engine) == 0


def test_bad_json_names_the_line(api: tuple[TestClient, Engine]) -> None:
    client, _ = api
    response = client.post(
        "/api/studies", content='{"name": "x",\n "base": }', headers={"Content-Type": "application/json"}
    )
    assert response.status_code == 422 and "line 2: not valid JSON" in describe(response.json()["detail"])


def test_check_counts_jobs_and_stores_nothing(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    checked = client.post("/api/studies/check", content=EXAMPLE.read_text(), headers=YAML_HEADERS)
    assert checked.status_code == 200, checked.text
    body = checked.json()
    assert (body["n_variants"], body["n_jobs"], body["confirm_required"]) == (8, 24, False)
    assert body["library_new"] == ["steel-clip-on-ptfe-uhmwpe"]
    assert _jobs_queued(engine) == 0 and client.get("/api/studies").json()["total"] == 0
    assert client.get("/api/materials/steel-clip-on-ptfe-uhmwpe").status_code == 404
    big = client.post("/api/studies/check", json={**SMALL, "max_jobs": 2}).json()
    assert big["n_jobs"] == 4 and big["confirm_required"] is True
    bad = client.post(
        "/api/studies/check", json={**SMALL, "variants": [{"name": "v", "changes": {"sprocket.spokes": 5}}]}
    )
    assert bad.status_code == 422 and "variant 'v': sprocket.spokes" in describe(bad.json()["detail"])


def test_too_many_jobs_asks_for_confirmation(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    refused = client.post("/api/studies", json={**SMALL, "max_jobs": 2})
    assert refused.status_code == 422
    detail = refused.json()["detail"][0]
    assert detail["type"] == "confirm_required" and (detail["ctx"]["n_jobs"], detail["ctx"]["max_jobs"]) == (4, 2)
    assert "limit of 2" in detail["msg"] and _jobs_queued(engine) == 0
    confirmed = client.post("/api/studies", json={**SMALL, "max_jobs": 2, "confirm": True})
    assert confirmed.status_code == 201
    limited = SMALL_YAML + "max_jobs: 2\n"
    asked = client.post("/api/studies", content=limited, headers=YAML_HEADERS).json()["detail"][0]
    assert asked["type"] == "confirm_required"
    by_query = client.post("/api/studies?confirm=true", content=limited, headers=YAML_HEADERS)
    assert by_query.status_code == 201, by_query.text


def test_examples_are_listed_and_served(api: tuple[TestClient, Engine]) -> None:
    client, _ = api
    listing = client.get("/api/studies/examples").json()
    names = [item["name"] for item in listing["items"]]
    assert names == ["thesis-sled"] and listing["items"][0]["file"] == "thesis-sled.yaml"
    assert listing["items"][0]["description"].startswith("thesis-sled: sprockets")
    for name in ("thesis-sled", "thesis-sled.yaml"):
        text = client.get(f"/api/studies/examples/{name}")
        assert text.status_code == 200 and text.text == EXAMPLE.read_text()
        assert text.headers["content-type"].startswith("application/yaml")


@pytest.mark.parametrize(
    "name",
    [
        "nope",
        "..%2F..%2Fpyproject.toml",
        "%2E%2E%2Fthesis-sled.yaml",
        "synthetic-engine-side-25kmh.csv",
        "%2E%2E",
        "%2Fetc%2Fpasswd",
    ],
)
def test_example_names_outside_the_folder_are_refused(api: tuple[TestClient, Engine], name: str) -> None:
    client, _ = api
    response = client.get(f"/api/studies/examples/{name}")
    assert response.status_code in (404, 422)
    assert "[tool" not in response.text and "root:" not in response.text


def test_examples_folder_missing_lists_nothing(api: tuple[TestClient, Engine], tmp_path: Path) -> None:
    client, _ = api
    client.app.dependency_overrides[get_examples_dir] = lambda: tmp_path / "none"  # type: ignore[attr-defined]
    assert client.get("/api/studies/examples").json() == {"items": [], "total": 0}
    assert client.get("/api/studies/examples/thesis-sled").status_code == 404


def test_field_line_finds_nested_nodes() -> None:
    text = EXAMPLE.read_text()
    line = field_line(text, ["grid", 1, "options", 1, "changes"])
    assert line is not None and "rear_suspension.r_wheel_radius_mm" in text.splitlines()[line - 1]
    with pytest.raises(SpecTextError, match=r"grid\.0\.axis \(line 5\)"):
        parse_model("name: x\nbase: {assembly: a}\nspeeds_kmh: [10]\ngrid:\n  - axis: 'bad name'\n", StudySpec)
