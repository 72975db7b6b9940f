"""Hostile documents against every route that reads YAML or JSON, on a real event loop (uvicorn in a thread):
each is refused with 413/422 naming the limit, nothing is stored, and ``/api/health`` answers within 1 s
throughout."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

from .conftest import Served
from .hostile import HOSTILE, LIMIT_OF, flat_json, health_polled

YAML = "application/yaml"
JSON = "application/json"
# (route, content type, the hostile documents it is sent): YAML readers get all, JSON-only routes the JSON ones
ROUTES = [
    ("/api/studies", YAML, ("alias_bomb", "deep_yaml", "deep_json", "flat_json")),
    ("/api/studies/check", YAML, ("alias_bomb", "deep_yaml", "deep_json", "flat_json")),
    ("/api/studies/1/variants", YAML, ("alias_bomb", "deep_yaml")),
    ("/api/import", YAML, ("alias_bomb", "deep_yaml", "deep_json", "flat_json")),
    ("/api/import", JSON, ("deep_json", "flat_json")),
    ("/api/studies", JSON, ("deep_json", "flat_json")),
    ("/api/jobs", JSON, ("deep_json", "flat_json")),
    ("/api/measurements", JSON, ("deep_json", "flat_json")),
    ("/api/assemblies", JSON, ("deep_json", "flat_json")),
    ("/api/jobs", "", ("deep_json", "flat_json")),  # no content type: FastAPI reads the body as JSON
]
CASES = [(route, media, name) for route, media, names in ROUTES for name in names]


def _assert_refused(response: httpx.Response, name: str) -> None:
    expected = 413 if LIMIT_OF[name] == "max_nodes" else 422
    assert response.status_code == expected, response.text[:300]
    problem = response.json()["detail"][0]
    assert problem["loc"] == ["body"] and problem["type"] == f"document_limit.{LIMIT_OF[name]}"
    assert LIMIT_OF[name] in problem["msg"]


def _stored(client: httpx.Client) -> tuple[int, int, int]:
    jobs, studies = client.get("/api/jobs").json()["total"], client.get("/api/studies").json()["total"]
    return jobs, studies, len(client.get("/api/assemblies").json()["items"])


def test_hostile_documents_are_refused_while_health_answers(served: Served) -> None:
    with served.client() as client, served.client() as health_client:
        before = _stored(client)
        with health_polled(lambda: health_client.get("/api/health", timeout=5).status_code) as poller:
            for route, media, name in CASES:
                headers = {"content-type": media} if media else {}
                _assert_refused(client.post(route, content=HOSTILE[name], headers=headers), name)
        assert _stored(client) == before  # nothing half-written
    assert not poller.failures and len(poller.latencies_s) >= 3
    assert poller.worst_s < 1.0, f"/api/health took {poller.worst_s:.2f} s"


@pytest.mark.parametrize(
    ("route", "media"),
    [("/api/studies/check", YAML), ("/api/import", YAML), ("/api/import", JSON), ("/api/jobs", JSON)],
)
def test_the_time_budget_refuses_a_slow_document_and_health_still_answers(
    serve_with: Any, route: str, media: str
) -> None:
    """A document within the node limit that takes longer than the budget to read: 422 naming the budget."""
    text = flat_json(90_000)  # under the 100 000 nodes; reading it takes longer than 1 ms
    with serve_with(document_time_budget_s=0.001) as served, served.client() as client:
        with health_polled(lambda: client.get("/api/health", timeout=5).status_code) as poller:
            response = client.post(route, content=text, headers={"content-type": media})
        assert response.status_code == 422, response.text[:300]
        assert response.json()["detail"][0]["type"] == "document_limit.time_budget_s"
    assert not poller.failures and poller.worst_s < 1.0


def test_an_ordinary_study_is_still_checked(served: Served) -> None:
    spec = "name: s\nbase: &base {assembly: thesis-sled-type1}\nspeeds_kmh: [20]\n"
    with served.client() as client:
        response = client.post("/api/studies/check", content=spec, headers={"content-type": YAML})
    assert response.status_code == 200, response.text[:300]
