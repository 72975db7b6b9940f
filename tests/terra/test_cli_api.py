"""CLI, REST API and library give the same numbers; bad input is a clear error, never a traceback."""

from __future__ import annotations

import io
import json
from typing import Any

import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient
from telasto.api.error_answers import install_error_answers
from telasto.api.routers import terra as terra_router
from telasto.cli import main
from telasto.terra.models import CurveCase, TrackCase
from telasto.terra.performance import slip_curve, track_performance

CASE: dict[str, Any] = {
    "width_m": 0.4,
    "contact_length_m": 2.0,
    "load_n": 1962.0,
    "slip": 0.0125,
    "soil": {
        "n": 1.44,
        "kc": 10550.0,
        "kphi": 66080.0,
        "cohesion_pa": 6000.0,
        "friction_angle_deg": 20.7,
        "shear_modulus_k_m": 0.003,
    },
    "grouser_height_m": 0.03,
    "grouser_spacing_m": 0.0762,
    "soil_unit_weight_n_m3": 2000.0,
}
REQUIRED_KEYS = {
    "pressure_pa",
    "sinkage_m",
    "compaction_resistance_n",
    "tractive_effort_n",
    "drawbar_pull_n",
    "shear_displacement_max_m",
    "shear_stress_rear_pa",
    "grouser_force_per_width_n_per_m",
    "bulldozing_length_limit_m",
}


@pytest.fixture()
def client() -> TestClient:
    # Only the terra router: it needs no database, whatever the full app's start-up does.
    app = FastAPI()
    app.include_router(terra_router.router)
    install_error_answers(app)  # the app's one handler answers the router's refusals
    return TestClient(app)


def run_cli(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], argv: list[str], stdin: str = ""
) -> tuple[int, str, str]:
    monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_api_and_library_agree(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], client: TestClient
) -> None:
    library = track_performance(TrackCase.model_validate(CASE)).model_dump()
    code, out, _ = run_cli(monkeypatch, capsys, ["terra", "track", "--json"], json.dumps(CASE))
    assert code == 0
    from_cli = json.loads(out)
    response = client.post("/api/terra/track", json=CASE)
    assert response.status_code == 200
    assert set(from_cli) >= REQUIRED_KEYS
    assert from_cli == library == response.json()


def test_case_file_and_curve(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], client: TestClient, tmp_path
) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "case.json"
    path.write_text(json.dumps(CASE), encoding="utf-8")
    code, out, _ = run_cli(monkeypatch, capsys, ["terra", "curve", "--json", "--case", str(path), "--points", "6"])
    assert code == 0
    library = slip_curve(CurveCase.model_validate({**CASE, "slip_points": 6})).model_dump()
    response = client.post("/api/terra/curve", json={**CASE, "slip_points": 6})
    assert json.loads(out) == library == response.json()
    assert library["slip"] == pytest.approx([0.0, 0.2, 0.4, 0.6, 0.8, 1.0])


@pytest.mark.parametrize(
    ("stdin", "message"),
    [
        (json.dumps({**CASE, "width_m": -0.4}), "width_m: Input should be greater than 0"),
        (json.dumps({**CASE, "soil": {**CASE["soil"], "n": 0}}), "soil.n: Input should be greater than 0"),
        (json.dumps({k: v for k, v in CASE.items() if k != "soil"}), "soil: Field required"),
        (json.dumps({**CASE, "slip": 2}), "slip: Input should be less than or equal to 1"),
        ('{"width_m": ', "stdin: invalid JSON at line 1"),
        ("[1, 2]", "the case must be a JSON object"),
        (json.dumps({**CASE, "soil": {**CASE["soil"], "kc": -1e6}}), "cannot carry any load"),
    ],
)
def test_cli_bad_input_is_exit_2_with_a_message(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], stdin: str, message: str
) -> None:
    code, out, err = run_cli(monkeypatch, capsys, ["terra", "track", "--json"], stdin)
    assert code == 2
    assert err.startswith("telasto: error: ")
    assert message in err
    assert "Traceback" not in err and out == ""


def test_cli_missing_case_file(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(monkeypatch, capsys, ["terra", "track", "--case", "/nonexistent/case.json"])
    assert code == 2 and "--case: cannot read /nonexistent/case.json" in err


def test_cli_soils_and_import(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path) -> None:  # type: ignore[no-untyped-def]
    code, out, _ = run_cli(monkeypatch, capsys, ["terra", "soils", "--json"])
    assert code == 0 and "swedish-snow" in {entry["name"] for entry in json.loads(out)}
    code, out, _ = run_cli(monkeypatch, capsys, ["terra", "soils", "swedish-snow"])
    assert json.loads(out)["parameters"]["kphi"] == 66080.0
    bad = tmp_path / "bad.spf"
    bad.write_text("[MDI_HEADER]\nFILE_TYPE = 'spf'\n= 2000.0\n", encoding="utf-8")
    code, _, err = run_cli(monkeypatch, capsys, ["terra", "import", str(bad)])
    assert code == 2 and "line 3: '= 2000.0' has no key before '='" in err


def test_api_bad_input_is_422_naming_the_key(client: TestClient) -> None:
    response = client.post("/api/terra/track", json={**CASE, "soil": {**CASE["soil"], "friction_angle_deg": 95}})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["body", "soil", "friction_angle_deg"]
    response = client.post("/api/terra/track", json={**CASE, "max_sinkage_m": 0.01})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["body", "max_sinkage_m"]
    assert "cannot carry" in response.json()["detail"][0]["msg"]
    response = client.post("/api/terra/curve", json={**CASE, "slip_points": 1})
    assert response.status_code == 422 and response.json()["detail"][0]["loc"] == ["body", "slip_points"]


def test_api_soils_and_import(client: TestClient) -> None:
    listing = client.get("/api/terra/soils").json()
    assert listing["total"] == len(listing["items"]) >= 2
    assert client.get("/api/terra/soils/swedish-snow").json()["parameters"]["n"] == 1.44
    assert client.get("/api/terra/soils/slush").status_code == 404
    from importlib import resources

    text = resources.files("telasto.terra").joinpath("examples", "hard_soil.spf").read_text(encoding="utf-8")
    response = client.post("/api/terra/import", content=text, headers={"content-type": "text/plain"})
    assert response.status_code == 200
    assert response.json()["hard_soil"]["dynamic_friction"] == 0.7
    response = client.post("/api/terra/import", content="[A]\nX = 1\nX = 2\n", headers={"content-type": "text/plain"})
    assert response.status_code == 400
    refused = response.json()["detail"][0]
    assert refused["ctx"] == {"line": 3} and refused["msg"] == "X repeated in [A] (first on line 2)"


def test_the_router_is_mounted_in_the_app() -> None:
    from telasto.api.app import create_app

    paths = set(create_app().openapi()["paths"])  # constructing the app runs no start-up (lifespan)
    assert {
        "/api/terra/track",
        "/api/terra/curve",
        "/api/terra/soils",
        "/api/terra/soils/{name}",
        "/api/terra/import",
    } <= paths
