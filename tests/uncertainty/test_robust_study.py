"""A study with ``uncertainty``: every variant on the baseline's samples, judged pair by pair (issue 17.3)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine
from testkit.studies import run_queued, study_api, study_body

STUDY = study_body(
    "robust-small",
    [
        {"name": "big-sprocket", "changes": {"sprocket.teeth": 9}},
        {"name": "low-tension", "changes": {"rear_suspension.track_tension_n": 120.0}},
    ],
    uncertainty={"samples": 4, "seed": 7},
)


@pytest.fixture
def api(seeded_sqlite_engine: Engine, tmp_path: Path) -> Iterator[tuple[TestClient, Engine]]:
    with study_api(seeded_sqlite_engine, tmp_path) as client_and_engine:
        yield client_and_engine


def _entry(robust: dict[str, Any], variant: str, speed: float) -> dict[str, Any]:
    return next(e for e in robust["changes"] if e["variant"] == variant and e["speed_kmh"] == speed)


def test_paired_power_changes_and_the_ranking_by_power(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    created = client.post("/api/studies", json=STUDY)
    assert created.status_code == 201, created.text
    study_id = created.json()["id"]
    assert not client.get(f"/api/studies/{study_id}/robust").json()["complete"]
    run_queued(engine)
    robust = client.get(f"/api/studies/{study_id}/robust").json()
    assert robust["complete"] and robust["samples"] == 4
    big = _entry(robust, "big-sprocket", 25.0)
    # same torque, lower sprocket speed (9 teeth: the effective radius grows ~12 %): the same power change in
    # every sample, the stand-in's r_8 / r_9 - 1 (-10.6 %: the radii of the two resolved rigs)
    exact = big["median_change_pct"]
    assert -12.0 < exact < -9.0
    assert big["p05_change_pct"] == pytest.approx(exact, abs=1e-9)
    assert big["p95_change_pct"] == pytest.approx(exact, abs=1e-9)
    assert big["p_cheaper"] == 1.0 and big["verdict"] == "cheaper" and big["n_pairs"] == 4
    # the variant holds its own 120 N where the baseline samples the calibrated tension's span (~570-595 N)
    lower = _entry(robust, "low-tension", 10.0)
    assert lower["verdict"] == "cheaper" and lower["p_cheaper"] == 1.0 and lower["p95_change_w"] < 0
    assert len(lower["drivers"]) == 5  # 4 samples rank nothing reliably; the ranking is tested on analytic cases
    assert [r["variant"] for r in robust["ranking"]][0] in ("big-sprocket", "low-tension")
    assert robust["ranking"][0]["mean_median_power_change_pct"] <= robust["ranking"][1]["mean_median_power_change_pct"]
    assert all("median_power_w" in b for b in robust["baseline_band"])


def test_an_identical_variant_is_exactly_equal_neither_cheaper_nor_dearer(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    body = {**STUDY, "name": "robust-same", "variants": [{"name": "same", "changes": {"sprocket.teeth": 8}}]}
    created = client.post("/api/studies", json=body)
    assert created.status_code == 201, created.text
    run_queued(engine)
    robust = client.get(f"/api/studies/{created.json()['id']}/robust").json()
    for speed in (10.0, 25.0):
        same = _entry(robust, "same", speed)  # the base's own tooth count: the baseline design itself
        assert (same["median_change_w"], same["p05_change_w"], same["p95_change_w"]) == (0.0, 0.0, 0.0)
        assert same["p_cheaper"] == 0.0 and same["p_dearer"] == 0.0 and same["verdict"] == "equal"


def test_a_study_without_uncertainty_has_no_robust_comparison(api: tuple[TestClient, Engine]) -> None:
    client, _ = api
    body = {key: value for key, value in STUDY.items() if key != "uncertainty"}
    created = client.post("/api/studies", json={**body, "name": "plain"}).json()
    assert client.get(f"/api/studies/{created['id']}/robust").json()["changes"] == []
    assert client.get("/api/studies/9999/robust").status_code == 404
