"""The access rules of every route: what each role gets (the matrix ``test_access_matrix`` checks).

A rule names the route's kind of access and how to call it in the team-mode world (``world.World``):
``public`` (anyone, no log-in), ``self`` (any logged-in user, about themselves or nothing of a project),
``read`` / ``write`` / ``run`` / ``manage`` (an action in project p1), ``page`` / ``page_item`` (HTML: a
log-in redirect for the anonymous). Every route of the app needs a rule: a new route without one fails.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .world import KINDS, RUN, World

P1 = {"project": "p1"}
Call = tuple[str, dict[str, Any]]  # url, request keyword arguments


@dataclass(frozen=True)
class Rule:
    access: str
    ok: int  # the status of a role that may do it
    call: Callable[[World, str], Call] = field(default=lambda w, r: ("", {}))


def expected(rule: Rule, role: str) -> int:
    """The status ``role`` must get under ``rule``."""
    if rule.access == "public":
        return rule.ok
    if role in ("anonymous", "revoked"):
        return 303 if rule.access.startswith("page") else 401
    if rule.access in ("self", "page"):
        return rule.ok
    if role == "outsider":
        return 404  # another project's items do not exist for a non-member
    needs = {
        "read": ("owner", "member", "viewer"),
        "page_item": ("owner", "member", "viewer"),
        "write": ("owner", "member"),
        "run": ("owner", "member"),
        "manage": ("owner",),
    }[rule.access]
    return rule.ok if role in needs else 403


def _fixed(url: str, **kwargs: Any) -> Callable[[World, str], Call]:
    return lambda world, role: (url, kwargs)


def _library_rules(kind: str) -> dict[tuple[str, str], Rule]:
    base = f"/api/{kind}"
    item = f"{base}/{{name}}"

    def name(world: World) -> str:
        return world.name(kind)

    def put(world: World, role: str) -> Call:
        spec = world.spec_copy(kind, name(world))
        spec["description"] = f"edited by {role} {uuid.uuid4().hex[:6]}"
        latest = world.client("owner").get(f"{base}/{name(world)}", params=P1).json()["revision"]
        return f"{base}/{name(world)}", {"params": P1, "json": {"base_revision": latest, "spec": spec}}

    return {
        ("GET", base): Rule("read", 200, lambda w, r: (base, {"params": {**P1, "q": "p1-"}})),
        ("POST", base): Rule("write", 201, lambda w, r: (base, {"params": P1, "json": w.spec_copy(kind)})),
        ("GET", item): Rule("read", 200, lambda w, r: (f"{base}/{name(w)}", {"params": P1})),
        ("PUT", item): Rule("write", 200, put),
        ("DELETE", item): Rule("write", 204, lambda w, r: (f"{base}/{w.new_item(kind)}", {"params": P1})),
        ("GET", f"{item}/export"): Rule("read", 200, lambda w, r: (f"{base}/{name(w)}/export", {"params": P1})),
        ("GET", f"{item}/revisions"): Rule("read", 200, lambda w, r: (f"{base}/{name(w)}/revisions", {"params": P1})),
        ("GET", f"{item}/revisions/{{revision}}"): Rule(
            "read", 200, lambda w, r: (f"{base}/{name(w)}/revisions/1", {"params": P1})
        ),
        ("GET", f"{item}/diff"): Rule(
            "read", 200, lambda w, r: (f"{base}/{name(w)}/diff", {"params": {**P1, "from": 1, "to": 1}})
        ),
    }


def _job_rules() -> dict[tuple[str, str], Rule]:
    job = "/api/jobs/{job_id}"

    def on_job(suffix: str) -> Callable[[World, str], Call]:
        return lambda w, r: (f"/api/jobs/{w.job_id}{suffix}", {})

    return {
        ("POST", "/api/jobs"): Rule(
            "run", 202, lambda w, r: ("/api/jobs", {"params": P1, "json": {**RUN, "assembly": w.name("assemblies")}})
        ),
        ("GET", "/api/jobs"): Rule("read", 200, lambda w, r: ("/api/jobs", {"params": P1})),
        ("GET", job): Rule("read", 200, on_job("")),
        ("POST", f"{job}/cancel"): Rule("run", 200, lambda w, r: (f"/api/jobs/{w.new_job()}/cancel", {})),
        ("GET", f"{job}/results.csv"): Rule("read", 200, on_job("/results.csv")),
        ("GET", f"{job}/results.parquet"): Rule("read", 200, on_job("/results.parquet")),
        ("GET", f"{job}/poses.parquet"): Rule("read", 200, on_job("/poses.parquet")),
        ("GET", f"{job}/rig"): Rule("read", 200, on_job("/rig")),
        ("GET", f"{job}/events"): Rule("read", 200, on_job("/events")),
    }


STUDY = {
    "name": "matrix",
    "base": {"assembly": "p1-assemblies"},
    "speeds_kmh": [20],
    "settings": {"end_time_s": 1.0, "window_s": [0.5, 1.0]},
}


def ENSEMBLE(world: World) -> dict[str, Any]:  # noqa: N802 (a constant-like body)
    """The smallest ensemble of the p1 assembly: one sample, one short speed (queued, never run here)."""
    return {
        "assembly": world.name("assemblies"),
        "speeds_kmh": [25],
        "samples": 1,
        "end_time_s": 1.0,
        "window_s": [0.5, 1.0],
    }


def _new_ensemble(world: World) -> int:
    response = world.client("owner").post("/api/ensembles", params=P1, json=ENSEMBLE(world))
    assert response.status_code == 202, response.text
    return int(response.json()["id"])


def _study_rules() -> dict[tuple[str, str], Rule]:
    study = "/api/studies/{study_id:int}"
    return {
        ("POST", "/api/studies"): Rule("run", 201, _fixed("/api/studies", params=P1, json=STUDY)),
        ("POST", "/api/studies/check"): Rule("read", 200, _fixed("/api/studies/check", params=P1, json=STUDY)),
        ("GET", "/api/studies"): Rule("read", 200, _fixed("/api/studies", params=P1)),
        ("GET", study): Rule("read", 200, lambda w, r: (f"/api/studies/{w.study_id}", {})),
        ("POST", f"{study}/cancel"): Rule("run", 200, lambda w, r: (f"/api/studies/{w.new_study()}/cancel", {})),
        ("POST", f"{study}/variants"): Rule(
            "run", 202, lambda w, r: (f"/api/studies/{w.new_study()}/variants", {"json": {"speeds_kmh": [30]}})
        ),
        ("GET", f"{study}/comparison.{{fmt}}"): Rule(
            "read", 200, lambda w, r: (f"/api/studies/{w.study_id}/comparison.csv", {})
        ),
        ("GET", f"{study}/robust"): Rule("read", 200, lambda w, r: (f"/api/studies/{w.study_id}/robust", {})),
        ("GET", "/api/studies/axes"): Rule(
            "read", 200, lambda w, r: ("/api/studies/axes", {"params": {**P1, "assembly": w.name("assemblies")}})
        ),
        ("POST", "/api/ensembles"): Rule(
            "run", 202, lambda w, r: ("/api/ensembles", {"params": P1, "json": ENSEMBLE(w)})
        ),
        ("GET", "/api/ensembles/{ensemble_id}"): Rule(
            "read", 200, lambda w, r: (f"/api/ensembles/{_new_ensemble(w)}", {})
        ),
        ("GET", "/api/studies/examples"): Rule("self", 200, _fixed("/api/studies/examples")),
        ("GET", "/api/studies/examples/{name}"): Rule("self", 200, _fixed("/api/studies/examples/thesis-sled")),
        # measured data is shared by every logged-in user (not project-scoped; docs/CONTRACTS.md)
        ("POST", "/api/measurements"): Rule("self", 422, _fixed("/api/measurements", content=b"nonsense")),
        ("GET", "/api/measurements"): Rule("self", 200, _fixed("/api/measurements")),
        ("GET", "/api/measurements/{measurement_id}"): Rule("self", 404, _fixed("/api/measurements/999")),
        ("POST", "/api/validation"): Rule("self", 422, _fixed("/api/validation", json={})),
    }


def _team_rules() -> dict[tuple[str, str], Rule]:
    members = "/api/projects/{name}/members/{user}"
    return {
        ("GET", "/api/auth/me"): Rule("self", 200, _fixed("/api/auth/me")),
        ("GET", "/api/tokens"): Rule("self", 200, _fixed("/api/tokens")),
        ("POST", "/api/tokens"): Rule("self", 201, _fixed("/api/tokens", json={"label": "matrix"})),
        ("DELETE", "/api/tokens/{token_id}"): Rule("self", 200, lambda w, r: (f"/api/tokens/{w.own_token_id(r)}", {})),
        ("GET", "/api/projects"): Rule("self", 200, _fixed("/api/projects")),
        ("POST", "/api/projects"): Rule(
            "self", 201, lambda w, r: ("/api/projects", {"json": {"name": uuid.uuid4().hex[:12]}})
        ),
        ("GET", "/api/projects/{name}"): Rule("read", 200, _fixed("/api/projects/p1")),
        ("PUT", members): Rule(
            "manage", 200, lambda w, r: (f"/api/projects/p1/members/{w.new_user()}", {"json": {"role": "viewer"}})
        ),
        ("DELETE", members): Rule("manage", 204, lambda w, r: (f"/api/projects/p1/members/{w.new_member()}", {})),
        ("GET", "/api/audit/{project_name}"): Rule("manage", 200, _fixed("/api/audit/p1")),
    }


def _other_rules() -> dict[tuple[str, str], Rule]:
    terra = {
        ("POST", f"/api/terra/{p}"): Rule("self", 422, _fixed(f"/api/terra/{p}", json={})) for p in ("track", "curve")
    }
    pages = {
        ("GET", p): Rule("page", 200, _fixed(p))
        for p in ("/", "/runs", "/compare", "/studies", "/validation", "/terra")
    }
    return {
        **terra,
        **pages,
        ("POST", "/api/terra/import"): Rule(
            "self", 400, _fixed("/api/terra/import", content=b"x", headers={"content-type": "text/plain"})
        ),
        ("GET", "/api/terra/soils"): Rule("self", 200, _fixed("/api/terra/soils")),
        ("GET", "/api/terra/soils/{name}"): Rule("self", 404, _fixed("/api/terra/soils/no-such-soil")),
        ("GET", "/api/assemblies/{name}/rig"): Rule(
            "read", 200, _fixed("/api/assemblies/p1-assemblies/rig", params=P1)
        ),
        ("GET", "/api/assemblies/{name}/vehicle-rig"): Rule(  # p1-assemblies is a type-1 assembly: 422
            "read", 422, _fixed("/api/assemblies/p1-assemblies/vehicle-rig", params=P1)
        ),
        ("POST", "/api/import"): Rule(
            "write", 200, lambda w, r: ("/api/import", {"params": P1, "json": w.spec_copy("materials")})
        ),
        ("GET", "/runs/{job_id}"): Rule("page_item", 200, lambda w, r: (f"/runs/{w.job_id}", {})),
        ("GET", "/studies/{study_id}"): Rule("page_item", 200, lambda w, r: (f"/studies/{w.study_id}", {})),
        ("GET", "/ensembles/{ensemble_id}"): Rule(
            "page_item", 200, lambda w, r: (f"/ensembles/{_new_ensemble(w)}", {})
        ),
        ("GET", "/viewer"): Rule("page", 307, _fixed("/viewer")),
        ("GET", "/viewer/{path:path}"): Rule("page_item", 307, lambda w, r: (f"/viewer/job/{w.job_id}/", {})),
        ("GET", "/api/health"): Rule("public", 200, _fixed("/api/health")),
        ("GET", "/login"): Rule("public", 200, _fixed("/login")),
        ("POST", "/api/auth/login"): Rule("public", 422, _fixed("/api/auth/login", json={})),
        ("POST", "/api/auth/logout"): Rule("public", 204, _fixed("/api/auth/logout")),
        ("GET", "/static/{path:path}"): Rule("public", 200, _fixed("/static/css/app.css")),
        # FastAPI's own schema and docs pages: public (a description of the API, no data)
        ("GET", "/openapi.json"): Rule("public", 200, _fixed("/openapi.json")),
        ("GET", "/docs"): Rule("public", 200, _fixed("/docs")),
        ("GET", "/docs/oauth2-redirect"): Rule("public", 200, _fixed("/docs/oauth2-redirect")),
        ("GET", "/redoc"): Rule("public", 200, _fixed("/redoc")),
        # the viewer's websocket is checked in test_access_matrix.test_viewer_socket_needs_access
        ("WS", "/viewer/{path:path}"): Rule("public", 0),
    }


RULES: dict[tuple[str, str], Rule] = {
    **{key: rule for kind in KINDS for key, rule in _library_rules(kind).items()},
    **_job_rules(),
    **_study_rules(),
    **_team_rules(),
    **_other_rules(),
}
