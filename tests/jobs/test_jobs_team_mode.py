"""Team mode for real: uvicorn API + two ``telasto worker`` processes on PostgreSQL and Redis (no Docker).

50 jobs finish exactly once; a SIGKILLed worker's job completes elsewhere; a cancel stops a running job within
2 s; the queue survives an API restart; the SSE stream works across processes.
"""

from __future__ import annotations

import json
import os
import signal
import time
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from sqlalchemy import func, select
from sqlalchemy.orm import Session, sessionmaker
from telasto.db.models_jobs import Job, JobEvent, JobResult
from telasto.errors import describe
from telasto_jobs.db import make_session_factory

from .topology import Topology

pytestmark = [pytest.mark.postgres, pytest.mark.redis]

RUN = {"assembly": "sled", "speed_kmh": 20.0, "end_time_s": 0.3, "reuse": False}


@pytest.fixture(scope="module")
def topology(postgres_url: str, redis_queue_url: str, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Topology]:
    storage: Path = tmp_path_factory.mktemp("team")
    team = Topology(database_url=postgres_url, queue_url=redis_queue_url, storage_dir=storage)
    try:
        team.start_api()
        team.start_worker()
        team.start_worker()
        yield team
    finally:
        team.close()


@pytest.fixture(scope="module")
def sessions(postgres_url: str) -> sessionmaker[Session]:
    return make_session_factory(postgres_url)


def submit(team: Topology, **fields: Any) -> dict[str, Any]:
    response = httpx.post(f"{team.base_url}/api/jobs", json={**RUN, **fields}, headers=team.headers, timeout=10)
    assert response.status_code == 202, response.text
    return dict(response.json())


def job(team: Topology, job_id: int) -> dict[str, Any]:
    return dict(httpx.get(f"{team.base_url}/api/jobs/{job_id}", headers=team.headers, timeout=10).json())


def wait_until(condition: Any, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def running_owners(sessions: sessionmaker[Session], job_id: int) -> list[str]:
    with sessions() as session:
        rows = session.execute(
            select(JobEvent.data).where(JobEvent.job_id == job_id, JobEvent.kind == "state").order_by(JobEvent.seq)
        ).scalars()
        return [data["worker"] for data in rows if data["state"] == "running"]


def test_fifty_jobs_over_two_workers_each_finish_exactly_once(
    topology: Topology, sessions: sessionmaker[Session]
) -> None:
    ids = [submit(topology)["id"] for _ in range(50)]
    wait_until(lambda: all(job(topology, i)["state"] == "succeeded" for i in ids[-5:]), 90, "the last jobs")
    wait_until(lambda: all(job(topology, i)["state"] == "succeeded" for i in ids), 30, "all 50 jobs")
    with sessions() as session:
        attempts = session.execute(select(Job.attempts).where(Job.id.in_(ids))).scalars().all()
        finals = session.execute(
            select(JobEvent.job_id, func.count())
            .where(JobEvent.job_id.in_(ids), JobEvent.kind == "state")
            .group_by(JobEvent.job_id)
        ).all()
        results = session.execute(select(func.count()).where(JobResult.job_id.in_(ids))).scalar_one()
    assert set(attempts) == {1} and results == 50
    assert {count for _, count in finals} == {3}  # queued, running, succeeded: one run per job
    processes = Counter(running_owners(sessions, i)[0].split(":")[1] for i in ids)
    assert len(processes) == 2, f"both workers should have worked: {processes}"


def test_a_sigkilled_workers_job_completes_on_the_other(topology: Topology, sessions: sessionmaker[Session]) -> None:
    victim_job = submit(topology, assembly="slow", end_time_s=2.5)["id"]
    wait_until(lambda: job(topology, victim_job)["progress"] > 0.1, 20, "the slow job to run")
    pid = int(running_owners(sessions, victim_job)[0].split(":")[1])
    killed = next(worker for worker in topology.workers if worker.pid == pid)
    os.kill(pid, signal.SIGKILL)
    killed.wait(5)
    topology.workers.remove(killed)
    wait_until(lambda: job(topology, victim_job)["state"] == "succeeded", 30, "the job to finish elsewhere")
    owners = running_owners(sessions, victim_job)
    assert len(owners) == 2 and owners[1].split(":")[1] != str(pid)
    assert job(topology, victim_job)["attempts"] == 2
    topology.start_worker()  # back to two workers for the next tests


def test_cancel_stops_a_running_job_within_two_seconds(topology: Topology) -> None:
    long_job = submit(topology, assembly="slow", end_time_s=30.0)["id"]
    wait_until(lambda: job(topology, long_job)["progress"] > 0, 20, "the job to run")
    asked = time.monotonic()
    response = httpx.post(f"{topology.base_url}/api/jobs/{long_job}/cancel", headers=topology.headers, timeout=10)
    assert response.status_code == 200 and response.json()["cancel_requested"]
    wait_until(lambda: job(topology, long_job)["state"] == "cancelled", 2.0, "the cancel")
    assert time.monotonic() - asked < 2.0


def test_events_stream_across_processes(topology: Topology) -> None:
    streamed = submit(topology, assembly="slow", end_time_s=0.5)["id"]
    with httpx.stream(
        "GET", f"{topology.base_url}/api/jobs/{streamed}/events", headers=topology.headers, timeout=30
    ) as response:
        events = [json.loads(line[6:]) for line in response.iter_lines() if line.startswith("data: ")]
    assert [event["seq"] for event in events] == list(range(1, len(events) + 1))
    assert events[-1]["data"]["state"] == "succeeded"
    assert sum(len(event["data"]["time_s"]) for event in events if event["kind"] == "samples") == 50


def test_the_queue_survives_an_api_restart(topology: Topology) -> None:
    topology.stop_workers()
    ids = [submit(topology)["id"] for _ in range(5)]
    topology.stop_api()
    topology.start_api()
    assert {job(topology, i)["state"] for i in ids} == {"queued"}
    topology.start_worker()
    topology.start_worker()
    wait_until(lambda: all(job(topology, i)["state"] == "succeeded" for i in ids), 60, "the queued jobs")


def test_a_library_assembly_is_resolved_and_recorded(topology: Topology, sessions: sessionmaker[Session]) -> None:
    from telasto.library import service

    submitted = submit(topology, assembly="thesis-sled-type1", reuse=True)
    with sessions() as session:
        stored = service.get_revision(session, "assemblies", "thesis-sled-type1")
    assert (submitted["revision"], submitted["assembly_hash"]) == (stored.revision, stored.content_hash)
    wait_until(lambda: job(topology, submitted["id"])["state"] == "succeeded", 30, "the thesis job")
    again = submit(topology, assembly="thesis-sled-type1", reuse=True)
    assert (again["state"], again["reused_from"]) == ("succeeded", submitted["id"])
    missing = httpx.post(
        f"{topology.base_url}/api/jobs", json={**RUN, "assembly": "no-such-sled"}, headers=topology.headers, timeout=10
    )
    assert missing.status_code == 404 and "no-such-sled" in describe(missing.json()["detail"])
