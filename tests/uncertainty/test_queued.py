"""Ensembles through the API and the job queue, with the linear stand-in runner (exact answers)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine
from telasto.db.session import session_factory
from telasto.errors import describe
from telasto_jobs.worker import execute_job
from testkit.app import app_on
from testkit.stand_in import FAST, linear_runner

BEARING = "subsystems.rear_suspension.parameters.wheel_bearing_torque_nm"
TARGET = 12.673
BODY = {
    "assembly": "thesis-sled-type1",
    "speeds_kmh": [10, 25],
    "samples": 4,
    "seed": 3,
    "calibrate_to": {"speed_kmh": 25, "torque_nm": TARGET},
    "end_time_s": 1.0,
    "window_s": [0.5, 1.0],
}


@pytest.fixture
def api(seeded_engine: Engine, tmp_path: Path) -> Iterator[tuple[TestClient, Engine]]:
    app = app_on(seeded_engine, queue_dir=tmp_path)
    yield TestClient(app), seeded_engine
    app.dependency_overrides.clear()


def _run(engine: Engine, report: dict[str, Any], phase: str) -> None:
    for run in report["runs"]:
        if run["phase"] == phase:
            execute_job(run["job_id"], session_factory(engine), runner=linear_runner, config=FAST)


def test_calibrated_ensemble_through_the_queue_meets_the_measurement_in_every_sample(
    api: tuple[TestClient, Engine],
) -> None:
    client, engine = api
    created = client.post("/api/ensembles", json=BODY)
    assert created.status_code == 202, created.text
    first = created.json()
    assert first["stage"] == "calibrating" and first["report"]["jobs"] == {"queued": 8}
    _run(engine, first["report"], "calibration")
    moved = client.get(f"/api/ensembles/{first['id']}").json()
    assert moved["stage"] == "running" and not moved["complete"]
    assert sum(run["phase"] == "run" for run in moved["report"]["runs"]) == 8
    assert all(entry["n_pending"] == 4 and entry["n_failed"] == 0 for entry in moved["report"]["speeds"])
    _run(engine, moved["report"], "run")
    done = client.get(f"/api/ensembles/{first['id']}").json()
    assert done["complete"]
    at10, at25 = done["report"]["speeds"]
    assert at25["p05_torque_nm"] == pytest.approx(TARGET, abs=1e-9)
    assert at25["p95_torque_nm"] == pytest.approx(TARGET, abs=1e-9)
    bearing = np.array([s["values"][BEARING] for s in done["report"]["samples_detail"]])
    expected = np.percentile(TARGET - 60 * bearing, [5, 50, 95])
    assert [at10["p05_torque_nm"], at10["median_torque_nm"], at10["p95_torque_nm"]] == pytest.approx(expected)
    assert at10["sensitivity"][0]["parameter"] == BEARING
    assert at10["sensitivity"][0]["rank_correlation"] == pytest.approx(-1.0)


def test_an_uncalibrated_ensemble_queues_every_run_at_once(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    body = {**BODY, "calibrate_to": None, "samples": 3}
    created = client.post("/api/ensembles", json=body).json()
    assert created["stage"] == "running" and created["report"]["jobs"] == {"queued": 6}
    _run(engine, created["report"], "run")
    done = client.get(f"/api/ensembles/{created['id']}").json()
    assert done["complete"] and done["report"]["speeds"][0]["n_used"] == 3


@pytest.mark.parametrize(
    ("change", "status", "words"),
    [
        ({"samples": 0}, 422, "samples"),
        ({"assembly": "no-such-sled"}, 404, "no-such-sled"),
        ({"assembly": "thesis-sled"}, 422, "assembly: ensembles run type-1 assemblies"),
        ({"speeds_kmh": [25, 25]}, 422, "listed twice"),
        ({"window_s": [0.5, 2.0]}, 422, "window_s"),
    ],
)
def test_bad_requests_are_refused_naming_the_field(
    api: tuple[TestClient, Engine], change: dict[str, Any], status: int, words: str
) -> None:
    client, _ = api
    answer = client.post("/api/ensembles", json={**BODY, **change})
    assert answer.status_code == status and words in describe(answer.json()["detail"]), answer.text
    assert client.get("/api/jobs").json()["total"] == 0  # nothing was queued


def test_an_unknown_ensemble_is_404(api: tuple[TestClient, Engine]) -> None:
    assert api[0].get("/api/ensembles/999").status_code == 404


def test_a_run_longer_than_the_server_allows_is_refused_before_anything_is_stored(
    api: tuple[TestClient, Engine], monkeypatch: pytest.MonkeyPatch
) -> None:
    from sqlalchemy import func, select
    from telasto.config import get_settings
    from telasto.db.models_uncertainty import Ensemble

    client, engine = api
    monkeypatch.setenv("TELASTO_MAX_END_TIME_S", "0.5")
    get_settings.cache_clear()
    try:
        answer = client.post("/api/ensembles", json=BODY)
    finally:
        monkeypatch.delenv("TELASTO_MAX_END_TIME_S")
        get_settings.cache_clear()
    assert answer.status_code == 422 and "end_time_s" in answer.text
    with session_factory(engine)() as session:
        assert session.execute(select(func.count()).select_from(Ensemble)).scalar_one() == 0
    assert client.get("/api/jobs").json()["total"] == 0
