"""Each role x each route of the app: the status it gets (rules in ``rules.py``), on SQLite and PostgreSQL.

The route list comes from the app itself, so a route added without a rule fails ``test_every_route_has_a_rule``.
"""

from __future__ import annotations

import pytest
from fastapi.routing import iter_route_contexts
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from .rules import RULES, expected
from .world import ROLES, World, team_app


def route_keys(app: object) -> set[tuple[str, str]]:
    """(method, path) of every route the app serves (``WS`` for websockets; HEAD twins left out)."""
    keys = set()
    for context in iter_route_contexts(app.routes):  # type: ignore[attr-defined]
        methods = getattr(context.route, "methods", None) or {"WS"}
        keys |= {(method, context.path) for method in methods if method != "HEAD"}
    return keys


def test_every_route_has_a_rule(tmp_path: object, sqlite_engine: object) -> None:
    app = team_app(sqlite_engine, tmp_path)  # type: ignore[arg-type]
    routes = route_keys(app)
    assert sorted(routes - RULES.keys()) == [], "routes without an access rule (add them to tests/auth/rules.py)"
    assert sorted(RULES.keys() - routes) == [], "rules of routes that no longer exist"


@pytest.mark.parametrize("role", ROLES)
def test_access_matrix(world: World, role: str) -> None:
    """Every route, called as ``role``: the expected status (all mismatches reported at once)."""
    client = world.client(role)
    wrong = []
    for (method, _path), rule in sorted(RULES.items()):
        if method == "WS":
            continue
        url, kwargs = rule.call(world, role)
        response = client.request(method, url, **kwargs)
        want = expected(rule, role)
        if response.status_code != want:
            wrong.append(f"{method} {url}: {response.status_code} (want {want}) {response.text[:160]}")
        if want == 303:
            assert response.headers["location"].startswith("/login?next="), url
    assert wrong == [], f"{role}:\n" + "\n".join(wrong)


def test_viewer_socket_needs_access(world: World) -> None:
    """The 3D-view websocket relay closes at once for the anonymous and for another project's job."""
    for role in ("anonymous", "revoked", "outsider"):
        with (
            pytest.raises(WebSocketDisconnect) as closed,
            world.client(role).websocket_connect(f"/viewer/job/{world.job_id}") as socket,
        ):
            socket.receive_text()
        assert closed.value.code == 1008, role


def test_outsider_sees_nothing_of_the_project_in_lists_search_and_streams(world: World) -> None:
    """Without naming the project, lists and searches of a non-member show none of p1's items."""
    outsider: TestClient = world.client("outsider")
    for kind in ("templates", "subsystems", "assemblies", "materials"):
        names = [item["name"] for item in outsider.get(f"/api/{kind}", params={"q": "p1"}).json()["items"]]
        assert names == [], kind
        assert outsider.get(f"/api/{kind}/{world.name(kind)}").status_code == 404
    assert outsider.get("/api/jobs").json()["total"] == 0
    assert outsider.get("/api/studies").json()["total"] == 0
    assert outsider.get(f"/api/jobs/{world.job_id}/events").status_code == 404
    body = {"measurement_id": 1, "job_ids": [world.job_id]}
    assert outsider.post("/api/validation", json=body).status_code == 404
    member = world.client("member")
    assert member.get("/api/jobs").json()["total"] >= 1  # the same lists do show them to a member
    assert [i["name"] for i in member.get("/api/materials", params={"project": "p1", "q": "p1"}).json()["items"]] == [
        "p1-materials"
    ]
