"""Issue 20, item 1: PostgreSQL and Redis faults under jobs queued and running on two real worker processes.

Team mode for real (a uvicorn API, two ``telasto worker`` processes, the fake runner), on a private PostgreSQL
cluster and a private Redis (``servers.py``) that the tests stop and restart. After each fault every job ends
exactly once with its result (``checks.assert_each_ended_once``), the workers and the API carry on without a
restart, and while the database is away the API answers 503 naming the database, within the request timeout.
"""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import pytest
from jobs.topology import Topology
from sqlalchemy import select
from sqlalchemy.orm import Session, sessionmaker
from telasto.config import Settings
from telasto.db.models_jobs import Job
from telasto.errors import describe
from telasto_jobs.db import make_session_factory
from telasto_jobs.queue import make_queue

from .checks import HTTP_TIMEOUT_S, all_final, assert_each_ended_once, get_json, states, submit, wait_until
from .servers import PrivatePostgres, PrivateRedis

LEASE_S = 10.0  # longer than every outage below: running jobs ride through them without being requeued
ORPHAN_GRACE_S = 3.0  # a queued job whose message the broker lost is re-sent after this


@pytest.fixture(scope="module")
def team(private_postgres: PrivatePostgres, private_redis: PrivateRedis, fault_storage: Path) -> Iterator[Topology]:
    topology = Topology(
        database_url=private_postgres.url,
        queue_url=f"{private_redis.url}?name=faults",
        storage_dir=fault_storage,
        lease_s=LEASE_S,
        orphan_grace_s=ORPHAN_GRACE_S,
    )
    try:
        topology.start_api()
        topology.start_worker()
        topology.start_worker()
        yield topology
    finally:
        topology.close()


@pytest.fixture(scope="module")
def sessions(private_postgres: PrivatePostgres) -> sessionmaker[Session]:
    return make_session_factory(private_postgres.url)


def pending_messages(team: Topology) -> int:
    return make_queue(Settings(queue_url=team.queue_url)).pending_count()


def resent(sessions: sessionmaker[Session], ids: list[int]) -> set[int]:
    """Jobs whose message a reaper had to send again (``enqueued_at`` moved past the submission)."""
    with sessions() as session:
        rows = session.execute(select(Job.id, Job.created_at, Job.enqueued_at).where(Job.id.in_(ids))).all()
    return {job_id for job_id, created, enqueued in rows if enqueued > created}


def wait_for_running(team: Topology, sessions: sessionmaker[Session], ids: list[int], count: int = 1) -> None:
    try:
        wait_until(lambda: list(states(sessions, ids).values()).count("running") >= count, 60, "jobs to run")
    except AssertionError as exc:
        raise AssertionError(f"{exc}: {states(sessions, ids)}, {pending_messages(team)} messages pending") from exc


@contextmanager
def workers_paused(team: Topology) -> Iterator[None]:
    """SIGSTOP both workers (shorter than a lease), so the broker's queue can be counted without consumers."""
    for worker in team.workers:
        os.kill(worker.pid, signal.SIGSTOP)
    try:
        yield
    finally:
        for worker in team.workers:
            os.kill(worker.pid, signal.SIGCONT)


class StreamFollower(threading.Thread):
    """Follows one job's SSE stream to its end, across the faults."""

    def __init__(self, team: Topology, job_id: int) -> None:
        super().__init__(daemon=True)
        self.url = f"{team.base_url}/api/jobs/{job_id}/events"
        self.headers = team.headers
        self.events: list[dict[str, Any]] = []
        self.failure: str | None = None
        self.first_event = threading.Event()

    def run(self) -> None:
        try:
            with httpx.stream("GET", self.url, headers=self.headers, timeout=90) as response:
                self.failure = None if response.status_code == 200 else f"status {response.status_code}"
                for line in response.iter_lines():
                    if line.startswith("data: "):
                        self.events.append(json.loads(line[6:]))
                        self.first_event.set()
        except Exception as exc:  # reported by the test, not lost in the thread
            self.failure = f"{type(exc).__name__}: {exc}"


def assert_database_outage_answers(team: Topology, job_id: int, seconds: float) -> None:
    """For ``seconds``: reads, a submit and the health check all answer 503 naming the database, promptly."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        for method, path in (
            ("GET", "/api/jobs"),
            ("GET", f"/api/jobs/{job_id}"),
            ("POST", "/api/jobs"),
            ("GET", "/api/health"),
            ("GET", "/api/assemblies"),
        ):
            asked = time.monotonic()
            body = {"assembly": "sled", "speed_kmh": 20.0, "end_time_s": 0.3} if method == "POST" else None
            answer = httpx.request(
                method, f"{team.base_url}{path}", json=body, headers=team.headers, timeout=HTTP_TIMEOUT_S
            )
            assert answer.status_code == 503, f"{method} {path}: {answer.status_code} {answer.text}"
            expected = "database: unreachable" if "health" in path else "database: unavailable"
            assert describe(answer.json()["detail"]).startswith(expected)
            assert time.monotonic() - asked < 6.0, f"{method} {path} took {time.monotonic() - asked:.1f} s"
        time.sleep(0.3)


def test_postgres_restarts_under_running_jobs(
    team: Topology, private_postgres: PrivatePostgres, sessions: sessionmaker[Session]
) -> None:
    ids = [submit(team, assembly="slow", end_time_s=3.0) for _ in range(2)] + [submit(team) for _ in range(8)]
    wait_for_running(team, sessions, ids, count=2)
    follower = StreamFollower(team, ids[0])
    follower.start()
    assert follower.first_event.wait(20), f"the stream did not start: {follower.failure}"
    for mode in ("fast", "immediate"):  # a clean restart, then one like a crash
        private_postgres.stop(mode)
        assert_database_outage_answers(team, ids[0], seconds=3.0)
        private_postgres.start()
        wait_until(lambda: get_json(team, "/api/jobs?limit=1").status_code == 200, 30, "the API to reconnect")
    later = [submit(team) for _ in range(4)]  # the workers reconnected by themselves
    wait_until(lambda: all_final(sessions, ids + later), 90, "every job to end")
    assert_each_ended_once(sessions, ids + later)
    follower.join(30)
    assert follower.failure is None, follower.failure
    seqs = [event["seq"] for event in follower.events]
    assert seqs == list(range(1, len(seqs) + 1)) and follower.events[-1]["data"]["state"] == "succeeded"
    assert all(worker.poll() is None for worker in team.workers), "a worker died of the outage"


def test_redis_restart_without_persistence_loses_messages_not_jobs(
    team: Topology, private_redis: PrivateRedis, sessions: sessionmaker[Session]
) -> None:
    assert not private_redis.appendonly
    ids = [submit(team, assembly="slow", end_time_s=4.0) for _ in range(2)] + [submit(team) for _ in range(10)]
    wait_for_running(team, sessions, ids, count=2)
    with workers_paused(team):
        assert pending_messages(team) >= 5
        private_redis.stop()
        private_redis.start()
        assert pending_messages(team) == 0  # the messages are gone with the restart
    wait_until(lambda: all_final(sessions, ids), 60, "every job to end")
    assert_each_ended_once(sessions, ids)
    assert len(resent(sessions, ids)) >= 5, "the reapers should have re-sent the lost messages"


def test_redis_restart_with_persistence_keeps_the_queue(
    team: Topology, private_redis: PrivateRedis, sessions: sessionmaker[Session]
) -> None:
    private_redis.stop()  # the queue is idle: switch the same server to append-only persistence
    private_redis.appendonly = True
    private_redis.start()
    ids = [submit(team, assembly="slow", end_time_s=4.0) for _ in range(2)] + [submit(team) for _ in range(10)]
    wait_for_running(team, sessions, ids, count=2)
    with workers_paused(team):
        before = pending_messages(team)
        private_redis.stop()
        private_redis.start()
        assert pending_messages(team) == before >= 5
    wait_until(lambda: all_final(sessions, ids), 60, "every job to end")
    assert_each_ended_once(sessions, ids)


def test_redis_away_for_thirty_seconds(
    team: Topology, private_redis: PrivateRedis, sessions: sessionmaker[Session]
) -> None:
    assert private_redis.appendonly
    ids = [submit(team, assembly="slow", end_time_s=4.0) for _ in range(2)] + [submit(team) for _ in range(6)]
    wait_for_running(team, sessions, ids, count=2)
    running = [job_id for job_id, state in states(sessions, ids).items() if state == "running"]
    private_redis.stop()
    stopped = time.monotonic()
    during = [submit(team) for _ in range(3)]  # stored and answered 202; their messages cannot be sent yet
    assert get_json(team, "/api/jobs?limit=5").status_code == 200  # reads need no broker
    wait_until(lambda: all_final(sessions, running), 25, "the running jobs to finish without the broker")
    assert set(states(sessions, during).values()) == {"queued"}
    time.sleep(max(0.0, 30.0 - (time.monotonic() - stopped)))
    private_redis.start()
    wait_until(lambda: all_final(sessions, ids + during), 60, "every job to end")
    assert_each_ended_once(sessions, ids + during)
    assert set(during) <= resent(sessions, during), "the jobs submitted during the outage are re-sent"
    assert all(worker.poll() is None for worker in team.workers), "a worker died of the outage"
