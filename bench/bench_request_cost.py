"""The API's own CPU time per request, by route: one request at a time, so nothing waits for anything else.

Why beside ``bench_load.py``: on a shared 2-core machine a load test's latencies move by 2-5x with whatever
else runs, and its before/after figures drown in that. The CPU time a request costs the API process hardly
moves: it is what a server's capacity is made of. Requests go one at a time (the answer read before the next
is sent) to an API in team mode (token look-up, PostgreSQL) on private PostgreSQL and Redis servers
(``tests/faults/servers.py``); the API's CPU (``/proc/<pid>/stat``) is read before and after each route's
requests. ``--baseline DIR`` runs the same against another checkout's API (e.g. ``git archive <commit>
backend jobs``), its rounds alternating with this checkout's (ABBA), and prints the ratio per route.

    PYTHONPATH=tests python bench/bench_request_cost.py [--requests 300] [--rounds 2] [--baseline /tmp/base]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
from pathlib import Path

import httpx
from faults.servers import PrivatePostgres, PrivateRedis
from jobs.topology import Topology
from telasto.db.session import upgrade_database

REPO = Path(__file__).resolve().parents[1]
ASSEMBLY = "thesis-sled-type1"
ROUTES = [  # (label, path): what the pages ask for (bench_load.page_visits), and a stream's catch-up
    ("page / (library)", "/"),
    ("api auth/me", "/api/auth/me"),
    ("api assemblies", "/api/assemblies?limit=200"),
    ("api assembly", f"/api/assemblies/{ASSEMBLY}"),
    ("api revisions", f"/api/assemblies/{ASSEMBLY}/revisions"),
    ("api jobs list", "/api/jobs?limit=100"),
    ("api studies", "/api/studies?limit=200"),
    ("page /runs/{id}", "/runs/{job}"),
    ("api job", "/api/jobs/{job}"),
]


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process so far (Linux), s."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def measure(team: Topology, job_id: int, requests: int) -> dict[str, float]:
    """CPU ms per request of each route (after 20 unmeasured requests: imports, caches, pool)."""
    assert team.api is not None
    costs: dict[str, float] = {}
    with httpx.Client(base_url=team.base_url, headers=team.headers, timeout=30) as client:
        for label, path in ROUTES:
            url = path.format(job=job_id)
            for _ in range(20):
                client.get(url).raise_for_status()
            before = cpu_seconds(team.api.pid)
            for _ in range(requests):
                client.get(url).raise_for_status()
            costs[label] = (cpu_seconds(team.api.pid) - before) / requests * 1e3
    return costs


def print_table(results: dict[str, list[dict[str, float]]], args: argparse.Namespace) -> None:
    names = list(results)
    print(
        f"\n{args.requests} requests per route x {args.rounds} round(s), one at a time; machine: {os.cpu_count()} "
        f"cores ({platform.processor() or platform.machine()}), load avg {os.getloadavg()[0]:.1f} at the end"
    )
    ratio = len(names) == 2
    print("| route | " + " | ".join(f"{n} CPU ms/request (rounds)" for n in names) + (" | ratio |" if ratio else " |"))
    print("|---" * (1 + len(names) + ratio) + "|")
    for label, _ in [*ROUTES, ("mean of the routes", "")]:
        means = []
        cells = []
        for name in names:
            if label == "mean of the routes":
                values = [statistics.mean(r.values()) for r in results[name]]
            else:
                values = [r[label] for r in results[name]]
            means.append(statistics.mean(values))
            cells.append(f"{means[-1]:.2f} ({', '.join(f'{v:.2f}' for v in values)})")
        tail = f" | {means[1] / means[0]:.2f}" if ratio else ""
        print(f"| {label} | " + " | ".join(cells) + tail + " |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--requests", type=int, default=300, help="measured requests per route and round")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--baseline", type=Path, help="another checkout's root (with backend/ and jobs/)")
    args = parser.parse_args()
    codes = {"current": REPO} if args.baseline is None else {"baseline": args.baseline, "current": REPO}
    postgres, redis = PrivatePostgres(), PrivateRedis(appendonly=False)
    storage = Path(tempfile.mkdtemp(prefix="telasto-cost-"))
    results: dict[str, list[dict[str, float]]] = {name: [] for name in codes}
    try:
        postgres.start()
        redis.start()
        upgrade_database(postgres.url)
        team = Topology(postgres.url, f"{redis.url}?name=cost", storage, runner=None)
        team.start_api()  # seeds the library; one queued job for the run routes (no worker: it stays queued)
        run = {"assembly": ASSEMBLY, "speed_kmh": 25.0, "end_time_s": 1.0, "reuse": False}
        job_id = int(httpx.post(f"{team.base_url}/api/jobs", json=run, headers=team.headers, timeout=30).json()["id"])
        team.stop_api()
        for round_index in range(args.rounds):
            order = list(codes.items()) if round_index % 2 == 0 else list(reversed(codes.items()))
            for name, root in order:  # ABBA: neither code always runs first
                team.code_root = root
                team.start_api()
                try:
                    results[name].append(measure(team, job_id, args.requests))
                finally:
                    team.stop_api()
        print_table(results, args)
    finally:
        redis.close()
        postgres.close()


if __name__ == "__main__":
    main()
