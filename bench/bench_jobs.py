"""Queue benchmark: 200 short jobs submitted at once, run by two ``telasto worker`` processes.

Prints jobs per minute and API latencies (submit, and reads while the queue is full) for team mode
(PostgreSQL + Redis) and embedded mode (SQLite + SqliteHuey). Jobs use the test suite's fake runner (0.3
simulated s in 3 steps of 10 ms wall) so the figures measure the queue, not Exudyn. Team mode needs a log-in:
``Topology.start_api`` makes a user who is a member of the default project and an API token of theirs, and
every request here sends it (``Authorization: Bearer``; ``Topology.headers``).

    PYTHONPATH=tests .venv/bin/python bench/bench_jobs.py [--jobs 200] [--modes team,embedded]

telasto is the installed package; the test support (``tests/``: the topologies, the private servers, the fake
runner) comes from ``PYTHONPATH=tests``, as pytest's rootdir gives it to the tests.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import threading
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
from jobs.topology import Topology
from sqlalchemy import create_engine, text
from telasto.db.session import upgrade_database

POSTGRES = "postgresql+psycopg://postgres@127.0.0.1:5432/test"
RUN = {"assembly": "sled", "speed_kmh": 20.0, "end_time_s": 0.3, "reuse": False}


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(q * (len(ordered) - 1))))] * 1000.0


@contextmanager
def team_urls(storage: Path) -> Iterator[tuple[str, str | None]]:
    schema = f"telasto_bench_{uuid.uuid4().hex[:8]}"
    admin = create_engine(POSTGRES, isolation_level="AUTOCOMMIT")
    with admin.connect() as connection:
        connection.execute(text(f'CREATE SCHEMA "{schema}"'))
    try:
        yield (
            f"{POSTGRES}?options=-csearch_path%3D{schema}",
            f"redis://127.0.0.1:6379/0?name=bench{schema[-8:]}",
        )
    finally:
        with admin.connect() as connection:
            connection.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))


@contextmanager
def embedded_urls(storage: Path) -> Iterator[tuple[str, str | None]]:
    yield f"sqlite:///{storage / 'telasto.db'}", None


def read_while_busy(
    team: Topology, ids: list[int], stop: threading.Event, latencies: list[float], errors: list[BaseException]
) -> None:
    """Read a job and the job list in turn until ``stop``, recording each read's latency (or the error)."""
    with httpx.Client(base_url=team.base_url, headers=team.headers, timeout=30) as client:
        index = 0
        while not stop.is_set():
            started = time.perf_counter()
            try:
                if index % 2:
                    _checked(client.get("/api/jobs", params={"limit": 50}))
                else:
                    _checked(client.get(f"/api/jobs/{ids[index % len(ids)]}"))
            except (BenchError, httpx.HTTPError) as exc:
                errors.append(exc)
                return
            latencies.append(time.perf_counter() - started)
            index += 1
            time.sleep(0.02)


def run_mode(mode: str, n_jobs: int) -> dict[str, float]:
    storage = Path(tempfile.mkdtemp(prefix=f"telasto-bench-{mode}-"))
    urls = team_urls if mode == "team" else embedded_urls
    with urls(storage) as (database_url, queue_url):
        upgrade_database(database_url)
        team = Topology(database_url=database_url, queue_url=queue_url, storage_dir=storage, lease_s=10.0)
        try:
            team.start_api()
            team.start_worker()
            team.start_worker()
            time.sleep(8)  # let both workers finish importing before the clock starts
            return measure(team, n_jobs)
        finally:
            team.close()


class BenchError(RuntimeError):
    """The API refused a request of the benchmark (e.g. 401 without a token): the figures would be void."""


def _checked(response: httpx.Response) -> httpx.Response:
    """The response, or a ``BenchError`` naming the request, the status and the API's detail."""
    if response.status_code >= 400:
        raise BenchError(
            f"{response.request.method} {response.request.url.path}: {response.status_code} {response.text[:300]}"
        )
    return response


def succeeded(client: httpx.Client) -> int:
    return int(_checked(client.get("/api/jobs", params={"state": "succeeded", "limit": 1})).json()["total"])


def measure(team: Topology, n_jobs: int) -> dict[str, float]:
    """Submit ``n_jobs`` at once, read while they run, and time until all succeeded."""
    submit_latencies: list[float] = []
    read_latencies: list[float] = []
    started = time.perf_counter()
    with httpx.Client(base_url=team.base_url, headers=team.headers, timeout=30) as client:
        ids = []
        for _ in range(n_jobs):
            t0 = time.perf_counter()
            response = client.post("/api/jobs", json=RUN)
            submit_latencies.append(time.perf_counter() - t0)
            ids.append(int(_checked(response).json()["id"]))
        stop, errors = threading.Event(), []
        reader = threading.Thread(target=read_while_busy, args=(team, ids, stop, read_latencies, errors))
        reader.start()
        try:
            while succeeded(client) < n_jobs and not errors:
                time.sleep(0.25)
        finally:
            elapsed = time.perf_counter() - started
            stop.set()
            reader.join()
    if errors:
        raise BenchError(f"reads while busy: {errors[0]}")
    return {
        "jobs_per_min": n_jobs / elapsed * 60.0,
        "total_s": elapsed,
        "submit_p50_ms": percentile(submit_latencies, 0.5),
        "submit_p99_ms": percentile(submit_latencies, 0.99),
        "read_p50_ms": percentile(read_latencies, 0.5),
        "read_p99_ms": percentile(read_latencies, 0.99),
        "reads": float(len(read_latencies)),
        "mean_read_ms": statistics.fmean(read_latencies) * 1000.0,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=200, help="jobs submitted at once (default 200)")
    parser.add_argument(
        "--modes",
        default="team,embedded",
        help="comma-separated: team (PostgreSQL + Redis, with a user and token), embedded (SQLite); default both",
    )
    args = parser.parse_args()
    if args.jobs < 1:
        parser.error("--jobs: at least 1")
    header = f"{'mode':<9} {'jobs':>5} {'jobs/min':>9} {'total s':>8} {'submit p50/p99 ms':>18} "
    header += f"{'read p50/p99 ms':>16} {'reads':>6}"
    rows = []
    for mode in args.modes.split(","):
        if mode not in ("team", "embedded"):
            parser.error(f"--modes: '{mode}' is not team or embedded")
        try:
            figures = run_mode(mode, args.jobs)
        except BenchError as exc:
            raise SystemExit(f"bench ({mode} mode): {exc}") from exc
        rows.append(
            f"{mode:<9} {args.jobs:>5} {figures['jobs_per_min']:>9.0f} {figures['total_s']:>8.1f} "
            f"{figures['submit_p50_ms']:>8.1f} / {figures['submit_p99_ms']:<7.1f} "
            f"{figures['read_p50_ms']:>7.1f} / {figures['read_p99_ms']:<6.1f} {figures['reads']:>6.0f}"
        )
    print(header)
    print("\n".join(rows))


if __name__ == "__main__":
    main()
