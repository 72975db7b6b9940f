"""Soak benchmark: 500 short jobs through two workers while one worker is SIGKILLed every 20 s and restarted.

Team mode on private PostgreSQL and Redis servers (``tests/faults/servers.py``, loopback only). Jobs are the
test suite's fake runner (0.3 simulated s in 3 steps; ``--wall-per-step`` wall seconds each), submitted at a
steady ``--rate`` through ``telasto_jobs.interface`` as the API does. Prints lost jobs (not succeeded at the
end: goal 0), duplicated ones (more than one final event or result: goal 0), re-runs caused by the kills, and
the queue latency (submission to the first claim) and end-to-end time percentiles.

    PYTHONPATH=tests python bench/bench_soak.py [--jobs 500] [--rate 5] [--kill-every 20] [--wall-per-step 0.05]

telasto is the installed package; the test support (``tests/``: the topologies, the private servers, the fake
runner) comes from ``PYTHONPATH=tests``, as pytest's rootdir gives it to the tests.
"""

from __future__ import annotations

import argparse
import os
import platform
import signal
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path

from faults.servers import PrivatePostgres, PrivateRedis
from jobs.rigs import fake_resolver
from jobs.topology import Topology
from sqlalchemy import select
from telasto.config import Settings
from telasto.db.models_jobs import FINAL_STATES, Job, JobEvent, JobResult
from telasto.db.session import upgrade_database
from telasto_jobs import interface
from telasto_jobs.db import make_session_factory
from telasto_jobs.queue import make_queue
from telasto_jobs.schemas import JobCreate


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(q * (len(ordered) - 1))))] if ordered else float("nan")


class Killer(threading.Thread):
    """Every ``every_s``: SIGKILL the older worker and start a new one in its place."""

    def __init__(self, team: Topology, every_s: float) -> None:
        super().__init__(daemon=True)
        self.team, self.every_s, self.kills = team, every_s, 0
        self.stop_event = threading.Event()

    def run(self) -> None:
        while not self.stop_event.wait(self.every_s):
            victim = self.team.workers.pop(0)
            os.kill(victim.pid, signal.SIGKILL)
            victim.wait(10)
            self.kills += 1
            self.team.start_worker()


def submit_all(url: str, queue_url: str, jobs: int, rate: float) -> list[int]:
    sessions = make_session_factory(url)
    queue = make_queue(Settings(queue_url=queue_url))
    ids, started = [], time.monotonic()
    for index in range(jobs):
        time.sleep(max(0.0, started + index / rate - time.monotonic()))
        with sessions() as session:
            request = JobCreate(assembly="sled", speed_kmh=20.0, end_time_s=0.3, reuse=False)
            ids.append(interface.submit(session, request, "soak", queue=queue, resolver=fake_resolver).id)
    return ids


def wait_final(url: str, ids: list[int], timeout_s: float) -> None:
    sessions = make_session_factory(url)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with sessions() as session:
            open_jobs = session.execute(select(Job.id).where(Job.id.in_(ids), Job.state.not_in(FINAL_STATES))).all()
        if not open_jobs:
            return
        time.sleep(1.0)


def report(url: str, ids: list[int], kills: int, args: argparse.Namespace, wall_s: float) -> None:
    sessions = make_session_factory(url)
    with sessions() as session:
        jobs = {job.id: job for job in session.execute(select(Job).where(Job.id.in_(ids))).scalars()}
        results = Counter(session.execute(select(JobResult.job_id).where(JobResult.job_id.in_(ids))).scalars())
        first_claim: dict[int, float] = {}
        finals: Counter[int] = Counter()
        for job_id, data, created in session.execute(
            select(JobEvent.job_id, JobEvent.data, JobEvent.created_at)
            .where(JobEvent.job_id.in_(ids), JobEvent.kind == "state")
            .order_by(JobEvent.seq)
        ):
            if data.get("state") == "running" and job_id not in first_claim:
                first_claim[job_id] = (created - jobs[job_id].created_at).total_seconds()
            finals[job_id] += data.get("state") in FINAL_STATES
    lost = [i for i in ids if jobs[i].state != "succeeded" or results[i] != 1]
    duplicated = [i for i in ids if finals[i] > 1 or results[i] > 1]
    reruns = sum(1 for job in jobs.values() if job.attempts > 1)
    end_to_end = [(job.finished_at - job.created_at).total_seconds() for job in jobs.values() if job.finished_at]
    queue_latency = list(first_claim.values())
    print(
        f"\nsoak: {len(ids)} jobs at {args.rate:g}/s, 2 workers, one SIGKILLed every {args.kill_every:g} s "
        f"({kills} kills), {wall_s:.0f} s; machine: {os.cpu_count()} cores ({platform.machine()}), load avg "
        f"{os.getloadavg()[0]:.1f} (shared)"
    )
    print(
        f"lost: {len(lost)} {lost[:10]}  duplicated: {len(duplicated)} {duplicated[:10]}  "
        f"re-run after a kill: {reruns}  states: {dict(Counter(job.state for job in jobs.values()))}"
    )
    print("| s | p50 | p90 | p99 | max |\n|---|---|---|---|---|")
    for name, values in (("queue latency (submit -> first claim)", queue_latency), ("submit -> finished", end_to_end)):
        print(f"| {name} | " + " | ".join(f"{percentile(values, q):.2f}" for q in (0.5, 0.9, 0.99, 1.0)) + " |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--jobs", type=int, default=500)
    parser.add_argument("--rate", type=float, default=5.0, help="submissions per second")
    parser.add_argument("--kill-every", type=float, default=20.0)
    parser.add_argument("--wall-per-step", type=float, default=0.05)
    parser.add_argument("--timeout", type=float, default=300.0, help="longest wait for the last jobs, s")
    args = parser.parse_args()
    os.environ["TELASTO_FAKE_WALL_PER_STEP"] = str(args.wall_per_step)
    postgres, redis = PrivatePostgres(), PrivateRedis(appendonly=False)
    storage = Path(tempfile.mkdtemp(prefix="telasto-soak-"))
    team = None
    try:
        postgres.start()
        redis.start()
        upgrade_database(postgres.url)
        team = Topology(
            database_url=postgres.url,
            queue_url=f"{redis.url}?name=soak",
            storage_dir=storage,
            lease_s=2.0,
            orphan_grace_s=5.0,
        )
        team.start_worker()
        team.start_worker()
        killer = Killer(team, args.kill_every)
        started = time.monotonic()
        killer.start()
        ids = submit_all(postgres.url, team.queue_url or "", args.jobs, args.rate)
        wait_final(postgres.url, ids, args.timeout)
        killer.stop_event.set()
        killer.join(30)
        report(postgres.url, ids, killer.kills, args, time.monotonic() - started)
    finally:
        if team is not None:
            team.close()
        redis.close()
        postgres.close()


if __name__ == "__main__":
    main()
