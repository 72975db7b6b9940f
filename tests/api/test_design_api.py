"""The design-library REST API on both backends: CRUD, revisions, conflicts, import/export, rig, bad input."""

from __future__ import annotations

import json
from typing import Any

import pytest
import yaml
from fastapi.testclient import TestClient
from sqlalchemy import Engine
from telasto.library.to_rig import thesis_type1_rig
from telasto.library.to_vehicle import seed_vehicle_rig


@pytest.fixture
def api(seeded_client: TestClient) -> TestClient:
    return seeded_client


def _material(name: str = "test-pair") -> dict[str, Any]:
    value = {"value": 0.5, "estimate": "test"}
    return {
        "name": name,
        "type": "material",
        "template": "friction_pair",
        "surfaces": ["a", "b"],
        "mu_static": value,
        "mu_dynamic": value,
        "stiction_velocity_m_s": value,
        "friction_velocity_m_s": value,
        "impact": {
            "stiffness_n_per_m": {"value": 1e6, "estimate": "test"},
            "exponent": value,
            "max_damping_ns_per_m": value,
            "penetration_depth_mm": value,
        },
    }


def _paths(response: Any) -> list[str]:
    """Each problem's ``loc`` as a dotted path (``specs[0].name``)."""
    return [
        "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in problem["loc"]).lstrip(".")
        for problem in response.json()["detail"]
    ]


def test_health(api: TestClient, seeded_engine: Engine) -> None:
    body = api.get("/api/health").json()
    assert body["status"] == "ok" and body["version"]
    assert body["database"] == {"sqlite": "sqlite", "postgresql": "postgresql"}[seeded_engine.dialect.name]


def test_list_with_pagination_and_filters(api: TestClient) -> None:
    page = api.get("/api/templates", params={"limit": 3, "offset": 0}).json()
    assert len(page["items"]) == 3 and page["total"] == 11
    rest = api.get("/api/templates", params={"limit": 50, "offset": 3}).json()
    names = [item["name"] for item in page["items"] + rest["items"]]
    assert names == sorted(names) and len(set(names)) == 11
    rigs = api.get("/api/templates", params={"template": "test_rig"}).json()
    assert {item["name"] for item in rigs["items"]} == {"rig-type1", "rig-type2", "rig-type3"}
    found = api.get("/api/subsystems", params={"q": "SPROCKET"}).json()
    assert [item["name"] for item in found["items"]] == ["thesis-sled-sprocket"]
    assert api.get("/api/templates", params={"limit": 0}).status_code == 422


def test_create_read_and_duplicate(api: TestClient) -> None:
    created = api.post("/api/materials", json=_material(), headers={"X-Telasto-User": "alice"})
    assert created.status_code == 201, created.text
    body = created.json()
    assert (body["revision"], body["created_by"], body["kind"]) == (1, "alice", "materials")
    assert len(body["content_hash"]) == 64
    assert api.get("/api/materials/test-pair").json()["content_hash"] == body["content_hash"]
    duplicate = api.post("/api/materials", json=_material())
    assert duplicate.status_code == 409 and _paths(duplicate) == ["name"]
    assert api.get("/api/materials/nothing-here").status_code == 404


def test_update_revisions_conflict_and_diff(api: TestClient) -> None:
    current = api.get("/api/subsystems/thesis-sled-track").json()
    spec = dict(current["spec"], parameters={"pitch_mm": {"value": 72.0, "estimate": "test"}})
    updated = api.put("/api/subsystems/thesis-sled-track", json={"base_revision": 1, "spec": spec})
    assert updated.status_code == 200 and updated.json()["revision"] == 2
    spec["parameters"] = {"pitch_mm": {"value": 73.0, "estimate": "test"}}
    stale = api.put("/api/subsystems/thesis-sled-track", json={"base_revision": 1, "spec": spec})
    assert stale.status_code == 409 and _paths(stale) == ["base_revision"]
    revisions = api.get("/api/subsystems/thesis-sled-track/revisions").json()
    assert [item["revision"] for item in revisions["items"]] == [1, 2]
    assert api.get("/api/subsystems/thesis-sled-track/revisions/1").json()["spec"]["parameters"] == {}
    diff = api.get("/api/subsystems/thesis-sled-track/diff", params={"from": 1, "to": 2}).json()
    assert diff["changes"] == [{"path": "parameters.pitch_mm", "from": None, "to": {"value": 72.0, "estimate": "test"}}]
    rig = api.get("/api/assemblies/thesis-sled-type1/rig").json()
    assert rig["track"]["pitch_m"] == pytest.approx(0.072)
    old_rig = api.get("/api/assemblies/thesis-sled-type1/rig", params={"revision": 1}).json()
    assert old_rig["track"]["pitch_m"] == pytest.approx(0.072)  # assembly rev 1 follows the latest subsystem


def test_rig_endpoint(api: TestClient) -> None:
    rig = api.get("/api/assemblies/thesis-sled-type1/rig")
    assert rig.status_code == 200
    assert rig.json() == json.loads(thesis_type1_rig().model_dump_json())
    wrong_rig = api.get("/api/assemblies/thesis-sled/rig")
    assert wrong_rig.status_code == 422 and _paths(wrong_rig) == ["test_rig"]
    assert api.get("/api/assemblies/none/rig").status_code == 404


def test_vehicle_rig_endpoint(api: TestClient) -> None:
    """A type-2 assembly's full-vehicle rig (what a job runs and the 3D view draws); type 1 is a 422."""
    rig = api.get("/api/assemblies/thesis-sled/vehicle-rig")
    assert rig.status_code == 200, rig.text
    assert rig.json() == json.loads(seed_vehicle_rig("thesis-sled").model_dump_json())
    wrong = api.get("/api/assemblies/thesis-sled-type1/vehicle-rig")
    assert wrong.status_code == 422 and _paths(wrong) == ["test_rig"]
    assert api.get("/api/assemblies/none/vehicle-rig").status_code == 404


def test_delete_only_when_unreferenced(api: TestClient) -> None:
    referenced = api.delete("/api/materials/rubber-on-asphalt")
    assert referenced.status_code == 409 and "hard-road" in referenced.text
    assert api.post("/api/materials", json=_material()).status_code == 201
    assert api.delete("/api/materials/test-pair").status_code == 204
    assert api.get("/api/materials/test-pair").status_code == 404


def test_export_import_round_trip(api: TestClient) -> None:
    exported = api.get("/api/assemblies/thesis-sled-type1/export", params={"format": "yaml"})
    assert exported.status_code == 200 and exported.headers["content-type"].startswith("application/yaml")
    bundle = yaml.safe_load(exported.text)
    kinds = [spec["type"] for spec in bundle["specs"]]
    assert kinds == sorted(kinds, key=["material", "template", "subsystem", "assembly"].index)
    assert kinds.count("subsystem") == 5 and kinds[-1] == "assembly"
    again = api.post("/api/import", content=exported.text, headers={"content-type": "application/yaml"})
    assert again.status_code == 200, again.text
    items = again.json()["items"]
    assert {item["status"] for item in items} == {"unchanged"}
    for item in items:
        stored = api.get(f"/api/{item['kind']}/{item['name']}").json()
        assert stored["content_hash"] == item["content_hash"]
    as_json = api.get("/api/assemblies/thesis-sled-type1/export", params={"format": "json"}).json()
    as_json["specs"][-1]["description"] = "changed"
    revised = api.post("/api/import", content=json.dumps(as_json)).json()["items"]
    assert [item["status"] for item in revised if item["kind"] == "assemblies"] == ["revised"]


@pytest.mark.parametrize(
    ("mutate", "path"),
    [
        (lambda s: s["hardpoints"]["hpl_f_wheel"].update(x_mm=float("nan")), "hardpoints.hpl_f_wheel.x_mm"),
        (lambda s: s["parts"]["f_arm"].update(mass_kg=-2.0), "parts.f_arm.mass_kg"),
        (lambda s: s.update(template="hovercraft"), "template"),
        (lambda s: s["hardpoints"]["hpl_f_wheel"].pop("source"), "hardpoints.hpl_f_wheel"),
        (
            lambda s: s["contacts"]["rails_track"].update(material="unobtainium"),
            "contacts.rails_track.material",
        ),
    ],
)
def test_bad_template_is_422_with_path(api: TestClient, mutate: Any, path: str) -> None:
    spec = api.get("/api/templates/thesis-rear-suspension").json()["spec"]
    spec["name"] = "broken"
    mutate(spec)
    response = api.post("/api/templates", content=json.dumps(spec), headers={"content-type": "application/json"})
    assert response.status_code == 422, response.text
    assert path in _paths(response)
    assert api.get("/api/templates/broken").status_code == 404


def test_bad_subsystems_and_assemblies(api: TestClient) -> None:
    zero_radius = {
        "name": "bad-wheels",
        "type": "subsystem",
        "template": "rear_suspension",
        "based_on": "thesis-rear-suspension",
        "parameters": {"f_wheel_radius_mm": {"value": 0, "estimate": "zero"}},
    }
    response = api.post("/api/subsystems", json=zero_radius)
    assert response.status_code == 422 and _paths(response) == ["parameters.f_wheel_radius_mm"]
    missing = dict(zero_radius, based_on="no-such-template", parameters={})
    response = api.post("/api/subsystems", json=missing)
    assert response.status_code == 422 and _paths(response) == ["based_on"]
    no_motor = api.get("/api/assemblies/thesis-sled-type1").json()["spec"]
    no_motor["name"] = "no-motor"
    del no_motor["subsystems"]["motor"]
    response = api.post("/api/assemblies", json=no_motor)
    assert response.status_code == 422 and _paths(response) == ["mounts.drive"]
    assert "not resolved" in response.text


def test_malformed_and_oversized_bodies(api: TestClient) -> None:
    response = api.post("/api/materials", content=b"{not json", headers={"content-type": "application/json"})
    assert response.status_code == 422
    response = api.post("/api/import", content=b"a: [unclosed")
    assert response.status_code == 422 and _paths(response) == ["body"]
    response = api.post("/api/import", content=b"x" * 2_100_000)
    assert response.status_code == 413
    response = api.post("/api/import", content=json.dumps([_material("ok-one"), _material("")]))
    assert response.status_code == 422 and _paths(response)[0].startswith("specs[1].name")
    assert api.get("/api/materials/ok-one").status_code == 404  # nothing half-written
