"""Per-sample calibration inside a robust study: variants reuse their baseline sample's fitted tension (17.3).

Known answers from the stand-in (``testkit.stand_in.linear_runner``:
T = 100 b v/25 + 0.07 F mu/0.15). The baseline's fit
gives 0.07 F_i mu_i / 0.15 = T* - 100 b_i (T* the measured 12.673 Nm at 25 km/h). A variant with the PTFE
rail (mu 0.09) on the same F_i changes the torque by (T* - 100 b_i)(0.09 / mu_i - 1) at every speed; had it
fitted its own tension it would change nothing at 25 km/h, had it kept the nominal tension the change would
not follow b_i and mu_i this way. A variant holding 120 N keeps 120 N in every sample.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from fastapi.testclient import TestClient
from sqlalchemy import Engine, select
from telasto.db.models_jobs import Job
from telasto.db.models_uncertainty import Ensemble
from telasto.db.session import session_factory
from telasto.errors import describe
from testkit.studies import run_queued, study_api, study_body

TARGET = 12.673
BEARING = "subsystems.rear_suspension.parameters.wheel_bearing_torque_nm"
RAIL_MU = "materials.steel-clip-on-uhmwpe.mu_dynamic"
TENSION = "subsystems.rear_suspension.parameters.track_tension_n"
PTFE = "steel-clip-on-ptfe-uhmwpe"
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "studies" / "thesis-sled.yaml"
STUDY = study_body(
    "robust-calibrated",
    [
        {"name": "ptfe", "changes": {"rear_suspension.contacts.rails_track": PTFE}},
        {"name": "low-tension", "changes": {"rear_suspension.track_tension_n": 120.0}},
        {"name": "big-sprocket", "changes": {"sprocket.teeth": 9}},
    ],
    uncertainty={"samples": 4, "seed": 5, "calibrate_to": {"speed_kmh": 25, "torque_nm": TARGET}},
)


@pytest.fixture
def api(seeded_engine: Engine, tmp_path: Path) -> Iterator[tuple[TestClient, Engine]]:
    with study_api(seeded_engine, tmp_path) as client_and_engine:
        yield client_and_engine


def _study() -> dict[str, Any]:
    library = yaml.safe_load(EXAMPLE.read_text())["library"]
    return {**STUDY, "library": [spec for spec in library if spec["name"] == PTFE]}


def _baseline_values(engine: Engine, study_id: int) -> tuple[np.ndarray, np.ndarray, list[str]]:
    with session_factory(engine)() as session:
        base = session.execute(
            select(Ensemble).where(Ensemble.study_id == study_id, Ensemble.variant == "baseline")
        ).scalar_one()
        names = [d["name"] for d in base.dimensions]
        matrix = np.asarray(base.matrix, dtype=float)
    return matrix[:, names.index(BEARING)], matrix[:, names.index(RAIL_MU)], names


def _entry(robust: dict[str, Any], variant: str, speed: float) -> dict[str, Any]:
    return next(e for e in robust["changes"] if e["variant"] == variant and e["speed_kmh"] == speed)


def _assert_band(entry: dict[str, Any], relative: np.ndarray) -> None:
    expected = 100 * np.percentile(relative, [5, 50, 95])
    got = [entry["p05_change_pct"], entry["median_change_pct"], entry["p95_change_pct"]]
    assert got == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_variants_reuse_the_baseline_samples_fitted_tension(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    created = client.post("/api/studies", json=_study())
    assert created.status_code == 201, created.text
    study_id = created.json()["id"]
    first = client.get(f"/api/studies/{study_id}/robust").json()
    assert first["stages"] == {
        "baseline": "calibrating",
        "ptfe": "waiting",
        "low-tension": "waiting",
        "big-sprocket": "waiting",
    }
    assert run_queued(engine) == 4 * 2 + 4 * 2  # the nominal runs and two calibration runs per sample
    with session_factory(engine)() as session:
        base_id = session.execute(
            select(Ensemble.id).where(Ensemble.study_id == study_id, Ensemble.variant == "baseline")
        ).scalar_one()
    # the fits are in: a read of the baseline's ensemble moves the whole study on (not the baseline alone)
    assert client.get(f"/api/ensembles/{base_id}").status_code == 200
    assert run_queued(engine) == 4 * 4 * 2
    robust = client.get(f"/api/studies/{study_id}/robust").json()
    assert robust["complete"] and set(robust["stages"].values()) == {"running"}
    bearing, mu, names = _baseline_values(engine, study_id)
    assert TENSION not in names  # fitted, not sampled
    assert robust["fitted_tension_n"] == pytest.approx((TARGET - 100 * bearing) * 0.15 / (0.07 * mu))
    at25 = next(b for b in robust["baseline_band"] if b["speed_kmh"] == 25.0)
    assert at25["p05_torque_nm"] == pytest.approx(TARGET, abs=1e-9)
    assert at25["p95_torque_nm"] == pytest.approx(TARGET, abs=1e-9)
    rail = TARGET - 100 * bearing  # the rail term of every calibrated baseline sample
    _assert_band(_entry(robust, "ptfe", 25.0), rail * (0.09 / mu - 1) / TARGET)
    _assert_band(_entry(robust, "ptfe", 10.0), rail * (0.09 / mu - 1) / (TARGET - 60 * bearing))
    _assert_band(_entry(robust, "low-tension", 25.0), (100 * bearing + 0.07 * 120 * mu / 0.15) / TARGET - 1)
    big = _entry(robust, "big-sprocket", 10.0)
    assert big["p05_change_pct"] == pytest.approx(big["p95_change_pct"], abs=1e-9) and big["verdict"] == "cheaper"


@pytest.mark.parametrize(
    ("calibrate_to", "field"),
    [
        ({"speed_kmh": 25, "torque_nm": -1.0}, "uncertainty.calibrate_to.torque_nm"),
        ({"speed_kmh": 0, "torque_nm": TARGET}, "uncertainty.calibrate_to.speed_kmh"),
        ({"speed_kmh": 25}, "uncertainty.calibrate_to.torque_nm"),
        ({"speed_kmh": 25, "torque_nm": TARGET, "tolerance": 1}, "uncertainty.calibrate_to.tolerance"),
    ],
)
def test_a_bad_calibration_point_is_refused_naming_the_field(
    api: tuple[TestClient, Engine], calibrate_to: dict[str, Any], field: str
) -> None:
    client, _ = api
    body = {**_study(), "uncertainty": {"samples": 4, "seed": 5, "calibrate_to": calibrate_to}}
    answer = client.post("/api/studies", json=body)
    assert answer.status_code == 422 and field in describe(answer.json()["detail"]), answer.text
    assert client.get("/api/jobs").json()["total"] == 0  # nothing was queued


def test_warm_started_sample_runs_continue_from_their_own_variants_nominal_rig(api: tuple[TestClient, Engine]) -> None:
    client, engine = api
    body = {
        **STUDY,
        "name": "robust-warm",
        "variants": [STUDY["variants"][2]],  # type: ignore[index]
        "uncertainty": {"samples": 2, "seed": 1, "warm_start": {"settle_s": 0.5, "average_s": 0.25}},
    }
    created = client.post("/api/studies", json=body)
    assert created.status_code == 201, created.text
    study_id = created.json()["id"]
    with session_factory(engine)() as session:
        ensembles = session.execute(select(Ensemble).where(Ensemble.study_id == study_id)).scalars().all()
        teeth = {}
        for ensemble in ensembles:
            jobs = [session.get(Job, run["job_id"]) for run in ensemble.runs]
            assert len(jobs) == 2 * 2
            for job in jobs:
                assert job.settings["end_time_s"] == pytest.approx(1.75)
                assert job.settings["window_s"] == pytest.approx([1.5, 1.75])
                assert job.settings["warm_start"]["from_end_time_s"] == 1.0  # the study's own run length
            teeth[ensemble.variant] = {job.settings["warm_start"]["from_rig"]["sprocket"]["teeth"] for job in jobs}
        nominal = (
            session.execute(select(Job).where(Job.id.not_in([run["job_id"] for e in ensembles for run in e.runs])))
            .scalars()
            .all()
        )
        assert nominal and all("warm_start" not in job.settings for job in nominal)  # from rest, as before
    assert teeth == {"baseline": {8}, "big-sprocket": {9}}  # each variant starts from its own steady state
    run_queued(engine)
    assert client.get(f"/api/studies/{study_id}/robust").json()["complete"]
