"""The studies, measurements and validation API through the real app (SQLite and PostgreSQL)."""

from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from fastapi.testclient import TestClient
from sqlalchemy import Engine
from telasto.db.session import session_factory
from telasto.errors import describe
from telasto.library.seed import ensure_seeded
from telasto_jobs import interface
from testkit.stand_in import run_jobs
from testkit.studies import study_api, study_body

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "studies" / "thesis-sled.yaml"
SMALL = study_body("api-small", [{"name": "big-sprocket", "changes": {"sprocket.teeth": 9}}])


@pytest.fixture
def api(engine: Engine, tmp_path: Path) -> Iterator[tuple[TestClient, Engine]]:
    with session_factory(engine)() as session:
        ensure_seeded(session)
    with study_api(engine, tmp_path) as client_and_engine:
        yield client_and_engine


def _jobs(view: dict[str, Any]) -> list[int]:
    return [job for variant in view["variants"] for job in variant["jobs"].values()]


def test_study_lifecycle(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    created = client.post("/api/studies", json=SMALL, headers={"X-Telasto-User": "bob"})
    assert created.status_code == 201, created.text
    view = created.json()
    assert view["progress"]["total"] == 4 and view["url"] == f"/studies/{view['id']}"
    assert view["created_by"] == "bob" and [v["name"] for v in view["variants"]] == [
        "baseline",
        "big-sprocket",
    ]
    run_jobs(session_factory(engine), _jobs(view))
    shown = client.get(f"/api/studies/{view['id']}").json()
    assert shown["progress"]["state"] == "finished"
    rows = {(r["variant"], r["speed_kmh"]): r for r in shown["comparison"]["rows"]}
    assert rows[("big-sprocket", 25.0)]["torque_change_pct"] > 5.0
    assert len(shown["comparison"]["curves"]) == 2
    listed = client.get("/api/studies").json()
    assert listed["total"] == 1 and listed["items"][0]["progress"]["state"] == "finished"
    text = client.get(f"/api/studies/{view['id']}/comparison.csv").text
    table = list(csv.DictReader(io.StringIO(text)))
    assert len(table) == 4 and {r["variant"] for r in table} == {"baseline", "big-sprocket"}
    assert client.get(f"/api/studies/{view['id']}/comparison.json").json()["baseline"] == "baseline"
    assert client.get(f"/api/studies/{view['id']}/comparison.xml").status_code == 422  # fmt: csv or json
    extended = client.post(f"/api/studies/{view['id']}/variants", json={"speeds_kmh": [40]})
    assert extended.status_code == 202 and extended.json()["progress"]["total"] == 6
    cancelled = client.post(f"/api/studies/{view['id']}/cancel").json()
    assert cancelled["progress"]["state"] == "cancelled" and cancelled["progress"]["counts"]["cancelled"] == 2


@pytest.mark.parametrize(
    ("body", "status", "fragment"),
    [
        (
            {**SMALL, "variants": [{"name": "v", "changes": {"sprocket.spokes": 5}}]},
            422,
            "variant 'v': sprocket.spokes",
        ),
        (
            {**SMALL, "variants": [{"name": "v", "changes": {"sprocket.teeth": 2}}]},
            422,
            "below the minimum 3",
        ),
        ({**SMALL, "base": {"assembly": "nope"}}, 404, "nope"),
        ({**SMALL, "max_jobs": 2}, 422, "limit of 2"),
        ({**SMALL, "speeds_kmh": []}, 422, "speeds_kmh"),
    ],
)
def test_bad_study_is_refused_and_nothing_queued(
    api: tuple[TestClient, Engine], body: dict[str, Any], status: int, fragment: str
) -> None:
    client, engine = api
    response = client.post("/api/studies", json=body)
    assert response.status_code == status and fragment in str(response.json()["detail"])
    with session_factory(engine)() as session:
        assert interface.list_jobs(session)[1] == 0
    assert client.get("/api/studies").json()["total"] == 0
    assert client.get("/api/studies/99").status_code == 404


def test_example_study_is_accepted(api: tuple[TestClient, Engine]) -> None:
    client, _ = api
    response = client.post("/api/studies", json=yaml.safe_load(EXAMPLE.read_text()))
    assert response.status_code == 201, response.text
    view = response.json()
    assert view["n_variants"] == 8 and view["progress"]["total"] == 24
    assert client.get("/api/materials/steel-clip-on-ptfe-uhmwpe").status_code == 200


def test_a_full_vehicle_study_is_accepted_and_its_wrap_checked(api: tuple[TestClient, Engine]) -> None:
    """A type-2 base (thesis-sled): variants resolve into vehicle rigs whose track system must wrap; a rear idler
    too big for the tensioner's travel is refused before anything is queued (the same check as for type 1)."""
    client, engine = api
    softer = {"name": "softer-front", "changes": {"front_suspension.ski_bump_travel_mm": 200.0}}
    vehicle = {**SMALL, "name": "vehicle", "base": {"assembly": "thesis-sled"}, "speeds_kmh": [20]}
    vehicle["variants"] = [softer]
    created = client.post("/api/studies", json=vehicle)
    assert created.status_code == 201, created.text
    assert created.json()["progress"]["total"] == 2
    huge = {"name": "huge-idler", "changes": {"rear_suspension.r_wheel_radius_mm": 160.0}}
    too_big = {**vehicle, "name": "vehicle-bad", "variants": [huge]}
    refused = client.post("/api/studies", json=too_big)
    assert refused.status_code == 422 and "huge-idler" in str(refused.json()["detail"])
    assert "cannot be wrapped" in str(refused.json()["detail"])
    with session_factory(engine)() as session:
        assert interface.list_jobs(session)[1] == 2  # only the accepted study's runs


MEASURED = "time_s,speed_kmh,torque_nm\n" + "".join(f"{t / 10},{25.0},{4.0 + (t % 2) * 0.4}\n" for t in range(100))


def test_measurement_upload_list_and_validation(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    params = {"name": "bench-25", "sensor_side": "engine", "gear_ratio": "2.9", "efficiency": "0.95"}
    uploaded = client.post("/api/measurements", params=params, content=MEASURED, headers={"Content-Type": "text/csv"})
    assert uploaded.status_code == 201, uploaded.text
    measurement = uploaded.json()
    assert measurement["n_samples"] == 100 and measurement["sensor_side"] == "engine"
    fetched = client.get(f"/api/measurements/{measurement['id']}", params={"series": True}).json()
    assert fetched["series"]["sprocket_torque_nm"][0] == pytest.approx(2.9 * 4.0 * 0.95)
    assert client.get("/api/measurements").json()["total"] == 1
    study = client.post("/api/studies", json=SMALL).json()
    run_jobs(session_factory(engine), _jobs(study))
    body = {"measurement_id": measurement["id"], "study_id": study["id"], "windows_s": [[2.0, 8.0]]}
    result = client.post("/api/validation", json=body)
    assert result.status_code == 200, result.text
    runs = result.json()["runs"]
    measured = result.json()["measured"][0]["mean_torque_nm"]
    assert measured == pytest.approx(2.9 * 4.2 * 0.95, rel=0.01)
    assert len(runs) == 4 and all(r["variant"] in ("baseline", "big-sprocket") for r in runs)
    first = runs[0]
    assert first["error_pct"] == pytest.approx(100 * (first["simulated_torque_nm"] - measured) / measured)


@pytest.mark.parametrize(
    ("content", "params", "fragment"),
    [
        ("time_s,speed_kmh\n0,1\n", {}, "line 1: missing column(s) torque_nm"),
        ("time_s,speed_kmh,torque_nm\n0,1,2\n1,x,2\n", {}, "line 3: speed_kmh 'x' is not a number"),
        ("time_s,speed_kmh,torque_nm\n0,1,2\n1,1,2\n", {"sensor_side": "engine"}, "gear_ratio"),
        ("time_s,speed_kmh,torque_nm\n0,1,2\n1,1,2\n", {"sensor_side": "wheel"}, "sensor_side"),
        ("time_s,speed_kmh,torque_nm\n0,1,2\n1,1,2\n", {"gear_ratio": "two"}, "query.gear_ratio: Input should"),
    ],
)
def test_bad_measurement_is_refused(
    api: tuple[TestClient, Engine], content: str, params: dict[str, str], fragment: str
) -> None:
    client, _ = api
    response = client.post("/api/measurements", params=params, content=content, headers={"Content-Type": "text/csv"})
    assert response.status_code == 422 and fragment in describe(response.json()["detail"])
    assert client.get("/api/measurements").json()["total"] == 0


def test_validation_needs_runs(api: tuple[TestClient, Engine]) -> None:
    client, _ = api
    assert client.post("/api/validation", json={"measurement_id": 1}).status_code == 422
    assert client.post("/api/validation", json={"measurement_id": 7, "job_ids": [1]}).status_code == 404
