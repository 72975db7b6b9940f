"""``/api/jobs`` in-process (embedded SQLite): shapes, bad input, cancel, downloads and the SSE stream."""

from __future__ import annotations

import io
import json
import threading
from typing import Any

import pyarrow.parquet as pq
import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient
from sqlalchemy.orm import Session, sessionmaker
from telasto.api.error_answers import install_error_answers
from telasto.api.routers.jobs import get_resolver, router
from telasto.config import Settings
from telasto.errors import describe
from telasto_jobs.worker import WorkerConfig, execute_job

from .fake_runner import run as fake_run
from .rigs import fake_resolver

RUN = {"assembly": "sled", "speed_kmh": 20.0, "end_time_s": 0.3, "window_s": [0.1, 0.3]}
FAST = WorkerConfig(lease_s=5.0, heartbeat_s=0.1, publish_interval_s=0.0)


@pytest.fixture
def client(jobs_settings: Settings) -> TestClient:
    app = FastAPI()  # the jobs router alone: these tests need none of the other routers
    app.include_router(router)
    install_error_answers(app)  # the app's one handler answers the routers' refusals
    app.dependency_overrides[get_resolver] = lambda: fake_resolver
    return TestClient(app)


def parse_sse(body: str) -> list[dict[str, Any]]:
    return [json.loads(line[len("data: ") :]) for line in body.splitlines() if line.startswith("data: ")]


def test_submit_returns_202_with_the_public_shape(client: TestClient) -> None:
    response = client.post("/api/jobs", json={**RUN, "priority": 5})
    assert response.status_code == 202
    job = response.json()
    expected = {
        "id",
        "state",
        "progress",
        "sim_time_s",
        "eta_s",
        "assembly",
        "revision",
        "assembly_hash",
        "settings",
        "summary",
        "error",
        "submitted_by",
        "created_at",
        "started_at",
        "finished_at",
        "telasto_version",
        "exudyn_version",
    }
    assert expected <= job.keys()
    assert (job["state"], job["submitted_by"], job["revision"], job["priority"]) == ("queued", "local", 2, 5)
    assert job["settings"]["speed_kmh"] == 20.0 and job["created_at"].endswith(("Z", "+00:00"))
    listed = client.get("/api/jobs", params={"state": "queued"}).json()
    assert listed["total"] == 1 and listed["items"][0]["id"] == job["id"]
    assert client.get("/api/jobs", params={"state": "done"}).status_code == 422
    assert client.get(f"/api/jobs/{job['id']}").json()["id"] == job["id"]


@pytest.mark.parametrize(
    ("body", "status", "fragment"),
    [
        ({**RUN, "assembly": "ghost"}, 404, "ghost"),
        ({**RUN, "revision": 9}, 404, "revision 9"),
        ({**RUN, "speed_kmh": -3}, 422, "speed_kmh"),
        ({**RUN, "end_time_s": 0}, 422, "end_time_s"),
        ({**RUN, "window_s": [0.2, 0.9]}, 422, "window_s"),
        ({**RUN, "speed_schedule": [[0, 10]]}, 422, "exactly one"),
        ({**RUN, "solver": {"step_s": 0.5}}, 422, "solver.step_s"),
        ({**RUN, "solver": {"warm_start": {"from_rig": {}, "from_end_time_s": 6}}}, 422, "solver.warm_start"),
        ({**RUN, "priority": 1000}, 422, "priority"),
    ],
)
def test_bad_submissions_are_4xx_and_queue_nothing(
    client: TestClient, body: dict[str, Any], status: int, fragment: str
) -> None:
    response = client.post("/api/jobs", json=body)
    assert response.status_code == status
    assert fragment in describe(response.json()["detail"])
    assert client.get("/api/jobs").json()["total"] == 0


def test_cancel_and_downloads(client: TestClient, sessions: sessionmaker[Session]) -> None:
    queued = client.post("/api/jobs", json=RUN).json()
    assert client.get(f"/api/jobs/{queued['id']}/results.csv").status_code == 409
    cancelled = client.post(f"/api/jobs/{queued['id']}/cancel")
    assert cancelled.status_code == 200 and cancelled.json()["state"] == "cancelled"
    again = client.post(f"/api/jobs/{queued['id']}/cancel")
    assert again.status_code == 409 and "already cancelled" in describe(again.json()["detail"])
    assert client.post("/api/jobs/424242/cancel").status_code == 404

    job = client.post("/api/jobs", json={**RUN, "reuse": False}).json()
    execute_job(job["id"], sessions, runner=fake_run, config=FAST)
    parquet = client.get(f"/api/jobs/{job['id']}/results.parquet")
    assert parquet.status_code == 200
    table = pq.read_table(io.BytesIO(parquet.content))
    assert table.column_names == ["time_s", "sprocket_torque_nm", "sprocket_speed_kmh", "track_speed_kmh"]
    csv = client.get(f"/api/jobs/{job['id']}/results.csv")
    assert csv.headers["content-type"].startswith("text/csv") and len(csv.text.splitlines()) == 31
    assert client.get(f"/api/jobs/{job['id']}").json()["summary"]["sim_time_s"] == pytest.approx(0.3)


def test_events_stream_live_and_late_clients_catch_up(client: TestClient, sessions: sessionmaker[Session]) -> None:
    job = client.post("/api/jobs", json=RUN).json()
    worker = threading.Thread(target=execute_job, args=(job["id"], sessions, fake_run, FAST))
    worker.start()
    with client.stream("GET", f"/api/jobs/{job['id']}/events") as response:
        assert response.headers["content-type"].startswith("text/event-stream")
        live = parse_sse(response.read().decode())
    worker.join(10)
    assert [event["seq"] for event in live] == list(range(1, len(live) + 1))
    assert live[0]["data"]["state"] == "queued" and live[-1]["data"]["state"] == "succeeded"
    kinds = {event["kind"] for event in live}
    assert kinds == {"state", "progress", "samples", "poses"}
    late = parse_sse(client.get(f"/api/jobs/{job['id']}/events", params={"after": 3}).text)
    assert late == live[3:]
    assert parse_sse(client.get(f"/api/jobs/{job['id']}/events", params={"after": live[-1]["seq"]}).text) == []
    assert client.get("/api/jobs/31337/events").status_code == 404
    # The run page's catch-up (poses=latest): every event but the poses, of which only the newest.
    thin = parse_sse(client.get(f"/api/jobs/{job['id']}/events", params={"poses": "latest"}).text)
    poses = [event for event in live if event["kind"] == "poses"]
    assert len(poses) > 1, "the fake run flushes poses more than once"
    assert thin == [event for event in live if event["kind"] != "poses" or event == poses[-1]]
    bad = client.get(f"/api/jobs/{job['id']}/events", params={"poses": "some"})
    assert bad.status_code == 422 and "poses" in bad.text
