"""Embedded mode end to end (SQLite, SqliteHuey, a worker subprocess), the CLI, the migration, storage."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from sqlalchemy import inspect
from sqlalchemy.orm import Session, sessionmaker
from telasto.cli import main
from telasto.config import Settings, get_settings
from telasto.db.models_jobs import Job, JobEvent, JobResult
from telasto.db.session import make_engine, upgrade_database
from telasto_jobs import embedded, interface
from telasto_jobs.db import make_session_factory
from telasto_jobs.queue import JobQueue, split_queue_url
from telasto_jobs.schemas import JobCreate
from telasto_jobs.storage import LocalResultStore, encode_poses, read_table

from .rigs import fake_resolver
from .topology import FAKE_RUNNER, REPO, child_pythonpath


@pytest.fixture
def migrated(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Settings:
    """A fresh embedded set-up built the way ``telasto serve`` builds it: Alembic migrations and the seed."""
    from telasto.library.seed import ensure_seeded

    url = f"sqlite:///{tmp_path / 'telasto.db'}"
    monkeypatch.setenv("TELASTO_STORAGE_DIR", str(tmp_path))
    monkeypatch.setenv("TELASTO_DATABASE_URL", url)
    monkeypatch.delenv("TELASTO_QUEUE_URL", raising=False)
    get_settings.cache_clear()
    upgrade_database(url)
    engine = make_engine(url)
    ensure_seeded(engine)
    engine.dispose()
    return get_settings()


def test_the_migration_builds_the_tables_the_models_describe(migrated: Settings) -> None:
    inspector = inspect(make_engine(migrated.resolved_database_url))
    for model in (Job, JobEvent, JobResult):
        table = model.__table__
        assert {c["name"] for c in inspector.get_columns(table.name)} == set(table.columns.keys())


def test_embedded_worker_subprocess_runs_jobs(
    jobs_settings: Settings, sessions: sessionmaker[Session], queue: JobQueue, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PYTHONPATH", child_pythonpath())
    settings = jobs_settings.model_copy(update={"embedded_worker": True})
    handle = embedded.start(settings, worker_args=("--runner", FAKE_RUNNER, "--lease-seconds", "2"))
    try:
        with sessions() as session:
            request = JobCreate(assembly="sled", speed_kmh=15.0, end_time_s=0.3)
            job_id = interface.submit(session, request, "local", queue=queue, resolver=fake_resolver).id
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            with sessions() as session:
                if interface.get(session, job_id).state == "succeeded":
                    break
            time.sleep(0.1)
        with sessions() as session:
            assert interface.get(session, job_id).state == "succeeded"
    finally:
        handle.stop()
    assert handle.worker is not None and handle.worker.poll() is not None and not handle.reaper.is_alive()


def test_cli_reports_bad_input_as_errors(migrated: Settings, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["jobs", "--state", "bogus"]) == 2
    assert "telasto: error: state: must be one of" in capsys.readouterr().err
    assert main(["cancel", "999"]) == 2
    assert "job 999 does not exist" in capsys.readouterr().err
    assert main(["run", "--assembly", "thesis-sled-type1", "--speed-kmh", "-4", "--end-time", "0.3"]) == 2
    assert "speed_kmh" in capsys.readouterr().err
    assert main(["run", "--assembly", "ghost", "--speed-kmh", "20", "--end-time", "0.3"]) == 2
    assert "ghost" in capsys.readouterr().err
    assert main(["worker", "--runner", "no_such_module:run"]) == 2
    assert "--runner" in capsys.readouterr().err


def test_cli_runs_the_real_simulation_inline(migrated: Settings, capsys: pytest.CaptureFixture[str]) -> None:
    """``telasto run --inline`` on the seeded thesis sled: library -> job -> Exudyn -> stored results."""
    status = main(["run", "--assembly", "thesis-sled-type1", "--speed-kmh", "20", "--end-time", "0.05", "--inline"])
    out = capsys.readouterr().out
    sessions = make_session_factory(migrated.resolved_database_url)
    with sessions() as session:
        job = interface.get(session, 1)
        assert job.state in ("succeeded", "diverged"), job.error  # the solver decides; the queue records it
        assert status == (0 if job.state == "succeeded" else 1) and f"job 1 {job.state}" in out
        series = read_table(interface.result_bytes(session, 1))
        assert series.column_names[0] == "time_s" and job.summary is not None
        assert job.assembly_hash and job.exudyn_version == "1.13.6"
    assert main(["jobs"]) == 0 and "thesis-sled-type1" in capsys.readouterr().out
    assert main(["cancel", "1"]) == 2 and "already" in capsys.readouterr().err


def test_result_store_writes_atomically_and_poses_round_trip(tmp_path: Path) -> None:
    store = LocalResultStore(tmp_path / "results")
    poses = np.arange(2 * 4 * 3, dtype=float).reshape(2, 4, 3)
    store.put(7, "poses", encode_poses([0.0, 1 / 30], poses))
    assert sorted(p.name for p in (tmp_path / "results").iterdir()) == ["7.poses.parquet"]
    table = read_table(store.get(7, "poses") or b"")
    assert table.num_rows == 8 and table.column("segment").to_pylist() == [0, 1, 2, 3] * 2
    back = np.stack([table.column(c).to_numpy() for c in ("x_m", "z_m", "angle_rad")], axis=1).reshape(2, 4, 3)
    assert np.array_equal(back, poses)
    assert read_table(encode_poses([], np.zeros((0, 4, 3)))).num_rows == 0
    assert store.get(8, "series") is None


def test_queue_url_names_a_queue() -> None:
    assert split_queue_url("redis://h:6379/3?name=q1") == ("redis://h:6379/3", "q1")
    assert split_queue_url("redis://h:6379/0") == ("redis://h:6379/0", "telasto")


def test_serve_embedded_runs_a_library_job_with_exudyn(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """What ``telasto serve`` does: the app's start-up migrates, seeds and starts the embedded worker."""
    from fastapi.testclient import TestClient
    from telasto.api.app import create_app

    for key in ("TELASTO_QUEUE_URL", "TELASTO_DATABASE_URL"):
        monkeypatch.delenv(key, raising=False)
    settings = Settings(storage_dir=tmp_path, embedded_worker=True, viewer_enabled=False)
    with TestClient(create_app(settings)) as client:
        body = {"assembly": "thesis-sled-type1", "speed_kmh": 20.0, "end_time_s": 0.05}
        submitted = client.post("/api/jobs", json=body)
        assert submitted.status_code == 202, submitted.text
        # the stream ends with the final state, so this returns once the job is done
        events = client.get(f"/api/jobs/{submitted.json()['id']}/events").text
        final = client.get(f"/api/jobs/{submitted.json()['id']}").json()
        assert final["state"] in ("succeeded", "diverged"), final["error"]
        assert f'"state": "{final["state"]}"' in events.splitlines()[-2]
        assert client.get(f"/api/jobs/{final['id']}/results.parquet").status_code == 200
    assert (tmp_path / "queue.db").exists() and (tmp_path / "results").is_dir()


def test_higher_priority_is_dequeued_first(queue: JobQueue) -> None:
    for job_id, priority in ((1, 0), (2, 5), (3, -2), (4, 5)):
        queue.enqueue(job_id, priority)
    order = [queue.huey.dequeue().args[0] for _ in range(4)]  # type: ignore[union-attr]
    assert order == [2, 4, 1, 3]


@pytest.mark.redis
def test_team_queue_honours_priority_too(tmp_path: Path) -> None:
    from uuid import uuid4

    from telasto_jobs.queue import make_queue

    url = f"redis://127.0.0.1:6379/0?name=telastoprio{uuid4().hex[:8]}"
    queue = make_queue(Settings(storage_dir=tmp_path, queue_url=url))
    try:
        for job_id, priority in ((1, 0), (2, 5), (3, -2), (4, 5)):
            queue.enqueue(job_id, priority)
        assert queue.pending_count() == 4
        assert [queue.huey.dequeue().args[0] for _ in range(4)] == [2, 4, 1, 3]  # type: ignore[union-attr]
    finally:
        queue.flush()


def test_concurrency_two_runs_jobs_side_by_side_in_two_processes(
    jobs_settings: Settings, sessions: sessionmaker[Session], queue: JobQueue
) -> None:
    import signal
    import subprocess
    import sys

    with sessions() as session:
        request = JobCreate(assembly="slow", speed_kmh=20.0, end_time_s=1.0, reuse=False)
        ids = [interface.submit(session, request, "local", queue=queue, resolver=fake_resolver).id for _ in range(4)]
    command = [sys.executable, "-m", "telasto_jobs", "worker", "--concurrency", "2", "--runner", FAKE_RUNNER]
    env = {**embedded.worker_environment(jobs_settings), "PYTHONPATH": child_pythonpath()}
    worker = subprocess.Popen(command, cwd=REPO, env=env)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            with sessions() as session:
                if all(interface.get(session, i).state == "succeeded" for i in ids):
                    break
            time.sleep(0.1)
        with sessions() as session:
            runs = [e for i in ids for e in interface.events_after(session, i, 0) if e.data.get("state") == "running"]
    finally:
        worker.send_signal(signal.SIGTERM)
        worker.wait(20)
    assert len(runs) == 4
    assert len({run.data["worker"].split(":")[1] for run in runs}) == 2  # two worker processes shared the jobs
