"""Load benchmark: N simulated users on the pages while two workers run real simulations (team mode, loopback).

Each user loops over the library, runs, studies and run pages as the browser loads them (the HTML page, then
the API calls its script makes), thinking 0.3-0.9 s between requests (seeded), and keeps one SSE stream of a
running job open, like a run page does (the streams run in a second client process, see follow_in_process).
Two ``telasto worker`` processes run the thesis sled (real Exudyn runs) the whole time. Everything runs on
private PostgreSQL and Redis servers (``tests/faults/servers.py``) on 127.0.0.1: nothing else is touched.

``--baseline DIR`` also runs the same load against an API started from another checkout of telasto (e.g.
``git archive <commit> backend jobs``), in alternating rounds on the same servers and workers, so that a
before/after comparison shares the machine's load. Prints p50/p99 per route and errors per round.
``--processes N`` (``--baseline-processes N``) runs that code's API as N uvicorn processes on its port, as
``telasto serve --processes N`` does; ``--reads-csv FILE`` writes every read, to see when the slow ones came;
``--ramp-s S`` starts the users and their streams at seeded moments within S s (default 0: all at once).
Each read's latency is also split into the users' client's own stall and the wait on the server
(``load_waits.py``): with every user starting at once, the client is a large part of the latency. The users
and the streams are aiohttp clients, and the bench prints their CPU time: they share the cores with the
server, and httpx cost about as much CPU per read as the API itself (docs/jobs.md, Load, eighth pass).

    PYTHONPATH=tests python bench/bench_load.py [--users 20] [--seconds 30] [--rounds 2] [--baseline /tmp/base]

telasto is the installed package; the test support (``tests/``: the topologies, the private servers, the fake
runner) comes from ``PYTHONPATH=tests``, as pytest's rootdir gives it to the tests.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import csv
import multiprocessing
import os
import platform
import random
import statistics
import tempfile
import time
from collections import defaultdict
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any, NamedTuple

import aiohttp
import httpx
from faults.servers import PrivatePostgres, PrivateRedis
from jobs.topology import Topology
from load_waits import ReadTrace, client_session
from telasto.db.session import upgrade_database

REPO = Path(__file__).resolve().parents[1]

ASSEMBLY = "thesis-sled-type1"
# What an aiohttp request can raise (a refused or dropped connection, a bad answer, the 30 s timeout).
CLIENT_ERRORS = (aiohttp.ClientError, asyncio.TimeoutError)
LONG_RUN = {"assembly": ASSEMBLY, "speed_kmh": 25.0, "end_time_s": 120.0, "reuse": False}


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(q * (len(ordered) - 1))))] * 1000.0


def page_visits(job_id: int) -> list[list[tuple[str, str]]]:
    """What the browser requests per page (route label, path)."""
    return [
        [
            ("page / (library)", "/"),
            ("api auth/me", "/api/auth/me"),
            ("api assemblies", "/api/assemblies?limit=200"),
            ("api assembly", f"/api/assemblies/{ASSEMBLY}"),
            ("api revisions", f"/api/assemblies/{ASSEMBLY}/revisions"),
        ],
        [("page /runs", "/runs"), ("api jobs list", "/api/jobs?limit=100")],
        [("page /studies", "/studies"), ("api studies", "/api/studies?limit=200")],
        [("page /runs/{id}", f"/runs/{job_id}"), ("api job", f"/api/jobs/{job_id}")],
    ]


class Read(NamedTuple):
    at_s: float  # since the round's start
    latency_s: float
    route: str
    app_s: float | None  # the app's own time (Server-Timing), None without the header
    wait_s: float | None = None  # the wait on the server (load_waits.py), None when no answer was read


class Recorder:
    def __init__(self) -> None:
        self.latencies: dict[str, list[float]] = defaultdict(list)
        self.errors: dict[str, int] = defaultdict(int)
        self.failures: dict[str, int] = defaultdict(int)  # errors by kind (timeouts, status codes)
        self.opened = time.monotonic()  # the round's start: reads are also kept by their time since it
        self.timed_reads: list[Read] = []  # every read, by its time since the round's start
        self.server_s: list[float] = []  # the app's own time of each read (its Server-Timing header), s
        self.api_cpu_s = 0.0  # the API process's CPU time over the round (reads and streams), s
        self.users_cpu_s = 0.0  # the load generator's: the users' client (this process) and the streams'
        self.streams_cpu_s = 0.0


def server_time_s(answer: aiohttp.ClientResponse) -> float | None:
    """The app's time to the answer (``Server-Timing: app;dur=<ms>``, api/server_timing.py), or None (a
    baseline without the header)."""
    for part in answer.headers.get("server-timing", "").split(","):
        name, _, duration = part.strip().partition(";dur=")
        if name == "app" and duration:
            return float(duration) / 1e3
    return None


def arrivals(users: int, ramp_s: float, seed: int) -> list[float]:
    """When each user starts, s after the round's start (seeded): spread over ``ramp_s``, as users who arrive one
    by one; 0: all at the same instant (the worst case, every user's first page and stream together)."""
    rng = random.Random(seed * 7919 + 1)
    return [rng.uniform(0.0, ramp_s) if ramp_s > 0 else 0.0 for _ in range(users)]


async def browse(
    client: aiohttp.ClientSession,
    rng: random.Random,
    job_ids: list[int],
    until: float,
    rec: Recorder,
    delay_s: float,
) -> None:
    await asyncio.sleep(delay_s)
    while time.monotonic() < until:
        for label, path in rng.choice(page_visits(rng.choice(job_ids))):
            started = time.monotonic()
            server = None
            trace = ReadTrace()
            try:
                async with client.get(path, trace_request_ctx=trace) as answer:
                    await answer.read()
                    trace.read()
                ok = answer.status == 200
                if (server := server_time_s(answer)) is not None:
                    rec.server_s.append(server)
                if not ok:
                    rec.failures[f"{label}: {answer.status}"] += 1
            except CLIENT_ERRORS as exc:
                ok = False
                rec.failures[f"{label}: {type(exc).__name__}"] += 1
            rec.latencies[label].append(time.monotonic() - started)
            read = Read(started - rec.opened, time.monotonic() - started, label, server, trace.server_wait_s())
            rec.timed_reads.append(read)
            rec.errors[label] += 0 if ok else 1
        await asyncio.sleep(rng.uniform(0.3, 0.9))


# Every event's data line follows the line end of its ``event:`` line (api/live_events.py ``sse_frame``).
EVENT_MARK = b"\ndata: "


async def follow(client: aiohttp.ClientSession, job_id: int, until: float, rec: Recorder, delay_s: float) -> None:
    """One SSE stream held open (from ``delay_s``, its user's arrival); its time to the first event is recorded,
    and every event counted.

    The events are counted in the raw bytes, not parsed. Why: the bench's clients share the 2 cores with the
    server, and a catch-up is megabytes per stream; decoding and splitting them into lines in Python made the
    streams' process one of the busiest on the machine in a round's first second (a browser parses them in
    its own process, on its own machine)."""
    await asyncio.sleep(delay_s)
    started = time.monotonic()
    try:
        url = f"/api/jobs/{job_id}/events?poses=latest"  # as the run page asks (run.js)
        async with client.get(url, timeout=aiohttp.ClientTimeout(total=None, sock_read=30)) as stream:
            tail, first = b"", True
            async for chunk in stream.content.iter_any():
                joined = tail + chunk
                seen = joined.count(EVENT_MARK)  # a mark split between two chunks is found in the joined bytes
                tail = joined[1 - len(EVENT_MARK) :]  # too short to hold a whole mark: none is counted twice
                if seen and first:
                    rec.latencies["sse first event"].append(time.monotonic() - started)
                    first = False
                rec.latencies["sse events (count)"].extend([0.0] * seen)
                if time.monotonic() > until:
                    return
    except CLIENT_ERRORS as exc:
        rec.errors["sse first event"] += 1
        rec.failures[f"sse: {type(exc).__name__}"] += 1


async def follow_all(
    base_url: str, headers: dict[str, str], job_ids: list[int], delays: list[float], seconds: float
) -> Recorder:
    rec = Recorder()
    until = time.monotonic() + seconds
    rec.opened = time.monotonic()
    async with client_session(base_url, headers, len(delays) + 4) as client:
        await asyncio.gather(
            *(follow(client, job_ids[user % len(job_ids)], until, rec, delay) for user, delay in enumerate(delays))
        )
    return rec


def follow_in_process(
    base_url: str, headers: dict[str, str], job_ids: list[int], delays: list[float], seconds: float
) -> tuple[dict[str, list[float]], dict[str, int], dict[str, int], float]:
    """The users' SSE streams, in a process of their own (latencies, errors, failures as plain dicts, and the
    process's CPU time over them, s).

    Why a process: in the users' process the streams' catch-up (megabytes of pose frames per stream when it
    opens) kept its one event loop busy, and the page timers then counted that client-side parsing as the
    server's latency. Each browser tab has its own; the server gets the same requests either way."""
    cpu_before = time.process_time()
    rec = asyncio.run(follow_all(base_url, headers, job_ids, delays, seconds))
    return dict(rec.latencies), dict(rec.errors), dict(rec.failures), time.process_time() - cpu_before


async def load_round(
    team: Topology,
    users: int,
    seconds: float,
    job_ids: list[int],
    seed: int,
    streams: ProcessPoolExecutor,
    ramp_s: float = 0.0,
) -> Recorder:
    rec = Recorder()
    delays = arrivals(users, ramp_s, seed)
    cpu_before = time.process_time()
    following = asyncio.get_running_loop().run_in_executor(
        streams, follow_in_process, team.base_url, team.headers, job_ids, delays, seconds
    )
    until = time.monotonic() + seconds
    async with client_session(team.base_url, team.headers, users + 4) as client:
        tasks = [
            browse(client, random.Random(seed * 1000 + user), job_ids, until, rec, delays[user])
            for user in range(users)
        ]
        await asyncio.gather(*tasks)
    rec.users_cpu_s = time.process_time() - cpu_before
    latencies, errors, failures, rec.streams_cpu_s = await following
    for name, values in latencies.items():
        rec.latencies[name].extend(values)
    for name, count in errors.items():
        rec.errors[name] += count
    for name, count in failures.items():
        rec.failures[name] += count
    return rec


def by_time(rounds: list[tuple[Recorder, list[int]]], bin_s: float = 5.0, waits: bool = False) -> str:
    """p50 / p99 ms of the reads started in each ``bin_s`` of the rounds (pooled over the rounds): their
    latency, or (``waits``) their wait on the server."""
    bins: dict[int, list[float]] = defaultdict(list)
    for rec, _ in rounds:
        for read in rec.timed_reads:
            value = read.wait_s if waits else read.latency_s
            if value is not None:
                bins[int(read.at_s // bin_s)].append(value)
    return ", ".join(
        f"{k * bin_s:g}-{(k + 1) * bin_s:g} s {percentile(v, 0.5):.0f}/{percentile(v, 0.99):.0f} ms (n {len(v)})"
        for k, v in sorted(bins.items())
    )


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process so far (Linux ``/proc/<pid>/stat``), s."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def api_cpu_seconds(pid: int) -> float:
    """CPU time so far of the API: its process and, with several (uvicorn's ``--workers``), its children, s."""
    children = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
    return cpu_seconds(pid) + sum(cpu_seconds(int(child)) for child in children)


def running_jobs(team: Topology) -> list[int]:
    answer = httpx.get(f"{team.base_url}/api/jobs", params={"state": "running"}, headers=team.headers, timeout=60)
    return [int(item["id"]) for item in answer.json()["items"]]


def wait_for_progress(team: Topology, workers: int, timeout_s: float = 600.0) -> None:
    """Until ``workers`` jobs are running with progress > 0: the simulations have started (model built, kernels
    compiled) and stream events. Measuring before that counts the workers' start-up (no CPU load yet, no events:
    every stream times out) as the load."""
    team.start_api()
    try:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            answer = httpx.get(
                f"{team.base_url}/api/jobs", params={"state": "running"}, headers=team.headers, timeout=60
            )
            if sum(1 for item in answer.json()["items"] if item["progress"] > 0) >= workers:
                return
            time.sleep(1.0)
        raise RuntimeError(f"the workers did not start simulating in {timeout_s:g} s")
    finally:
        team.stop_api()


def busy_sampler(team: Topology, samples: list[int], stop: asyncio.Event) -> Any:
    async def sample() -> None:
        async with httpx.AsyncClient(base_url=team.base_url, headers=team.headers, timeout=30) as client:
            while not stop.is_set():
                try:
                    answer = await client.get("/api/jobs", params={"state": "running", "limit": 10})
                    samples.append(len(answer.json()["items"]))
                except (httpx.HTTPError, ValueError, KeyError):
                    samples.append(-1)  # the API did not answer in 30 s: counted as not known busy
                await asyncio.sleep(1.0)

    return sample()


async def measured_round(
    team: Topology, args: argparse.Namespace, seed: int, streams: ProcessPoolExecutor
) -> tuple[Recorder, list[int]]:
    samples: list[int] = []
    stop = asyncio.Event()
    sampler = asyncio.create_task(busy_sampler(team, samples, stop))
    assert team.api is not None
    cpu_before = api_cpu_seconds(team.api.pid)
    rec = await load_round(team, args.users, args.seconds, running_jobs(team) or [1], seed, streams, ramp_s=args.ramp_s)
    rec.api_cpu_s = api_cpu_seconds(team.api.pid) - cpu_before
    stop.set()
    await sampler
    return rec, samples


def print_table(results: dict[str, list[tuple[Recorder, list[int]]]], args: argparse.Namespace) -> None:
    names = list(results)
    routes = sorted({label for rounds in results.values() for rec, _ in rounds for label in rec.latencies})
    print(
        f"\n{args.users} users, {args.seconds:g} s x {args.rounds} round(s) per code; machine: "
        f"{os.cpu_count()} cores ({platform.processor() or platform.machine()}), load avg "
        f"{os.getloadavg()[0]:.1f} at the end (shared)"
    )
    header = "| route | " + " | ".join(f"{name} n | {name} p50 ms | {name} p99 ms | {name} errors" for name in names)
    print(header + " |")
    print("|---" * (1 + 4 * len(names)) + "|")
    for route in routes:
        cells = []
        for name in names:
            values = [v for rec, _ in results[name] for v in rec.latencies.get(route, [])]
            errors = sum(rec.errors.get(route, 0) for rec, _ in results[name])
            if route.endswith("(count)") or not values:
                cells += [str(len(values)), "", "", str(errors)]
            else:
                cells += [
                    str(len(values)),
                    f"{percentile(values, 0.5):.1f}",
                    f"{percentile(values, 0.99):.1f}",
                    str(errors),
                ]
        print(f"| {route} | " + " | ".join(cells) + " |")
    for name in names:
        samples = [s for _, samples in results[name] for s in samples]
        busy = statistics.mean(1.0 if s >= 2 else 0.0 for s in samples) if samples else 0.0
        # the streams' labels start with "sse "; a substring test also dropped "api assemblies" and "api assembly"
        reads = [
            v for rec, _ in results[name] for r, vs in rec.latencies.items() if not r.startswith("sse ") for v in vs
        ]
        failures: dict[str, int] = defaultdict(int)
        for rec, _ in results[name]:
            for kind, count in rec.failures.items():
                failures[kind] += count
        print(f"{name} failures: {dict(failures) or 'none'}")
        print(
            f"{name}: all reads p50 {percentile(reads, 0.5):.1f} ms, p99 {percentile(reads, 0.99):.1f} ms "
            f"({len(reads)} requests); both workers running in {busy:.0%} of {len(samples)} samples"
        )
        print(f"{name}: reads by time since the round's start (when the streams open): " + by_time(results[name]))
        waits = [read.wait_s for rec, _ in results[name] for read in rec.timed_reads if read.wait_s is not None]
        if waits:  # the rest of the latency is the users' client itself (load_waits.py)
            print(
                f"{name}: the reads' wait on the server (request begun to answer read, aiohttp trace) p50 "
                f"{percentile(waits, 0.5):.1f} ms, p99 {percentile(waits, 0.99):.1f} ms ({len(waits)} reads); "
                "by time: " + by_time(results[name], waits=True)
            )
        cpu_s = sum(rec.api_cpu_s for rec, _ in results[name])
        users_s = sum(rec.users_cpu_s for rec, _ in results[name])
        streams_s = sum(rec.streams_cpu_s for rec, _ in results[name])
        print(f"{name}: the load generator's CPU time: users {users_s:.1f} s, streams {streams_s:.1f} s")
        events = sum(len(rec.latencies.get("sse events (count)", [])) for rec, _ in results[name])
        # CPU per read hardly depends on how loaded the machine is (unlike the latencies): a before/after
        # figure that holds on a busy machine too; the streams' CPU is in it (their events are counted)
        print(
            f"{name}: the API's CPU time {cpu_s:.1f} s over the rounds: {cpu_s / max(len(reads), 1) * 1e3:.2f} ms "
            f"per read ({len(reads)} reads, {events} stream events)"
        )
        server = [v for rec, _ in results[name] for v in rec.server_s]
        if server:  # the rest of a read's latency was spent outside the app: socket, event loop, client
            print(
                f"{name}: the app's own time of the reads (Server-Timing) p50 {percentile(server, 0.5):.1f} ms, "
                f"p99 {percentile(server, 0.99):.1f} ms ({len(server)} reads)"
            )


def write_reads(results: dict[str, list[tuple[Recorder, list[int]]]], path: Path) -> None:
    """Every read as a CSV row (``--reads-csv``): to find when the slow ones came, and whether together.

    ``monotonic_s`` is the machine's ``CLOCK_MONOTONIC`` (shared by every process on Linux), so the rows line
    up with times another process logs with ``time.monotonic()`` (a profiler, a probe in the API)."""
    with path.open("w", encoding="utf-8", newline="") as out:
        rows = csv.writer(out)
        rows.writerow(["code", "round", "at_s", "monotonic_s", "latency_ms", "app_ms", "wait_ms", "route"])
        for name, rounds in results.items():
            for index, (rec, _) in enumerate(rounds):
                for read in rec.timed_reads:
                    app_ms = "" if read.app_s is None else f"{read.app_s * 1e3:.2f}"
                    wait_ms = "" if read.wait_s is None else f"{read.wait_s * 1e3:.2f}"
                    at = f"{read.at_s:.4f}", f"{rec.opened + read.at_s:.4f}"
                    rows.writerow([name, index, *at, f"{read.latency_s * 1e3:.2f}", app_ms, wait_ms, read.route])


def worker_tasks(team: Topology) -> list[int]:
    """Every thread of the worker processes and of their children (Linux: niceness is per thread)."""
    parents = {worker.pid for worker in team.workers}
    pids = set(parents)
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            if ppid in parents:
                pids.add(int(entry.name))
    return [int(task.name) for pid in pids for task in Path(f"/proc/{pid}/task").glob("[0-9]*")]


def set_worker_niceness(team: Topology, niceness: int) -> None:
    """The workers run this checkout's code, shared by both codes' rounds; a baseline whose workers do not
    lower their priority (before ``Settings.worker_nice``) gets its rounds with the workers back at that
    niceness, so the pairing compares what each code would run."""
    for task in worker_tasks(team):
        with contextlib.suppress(ProcessLookupError, PermissionError):  # a thread that ended meanwhile
            os.setpriority(os.PRIO_PROCESS, task, niceness)


async def run_rounds(team: Topology, codes: dict[str, Path], args: argparse.Namespace) -> dict[str, Any]:
    results: dict[str, list[tuple[Recorder, list[int]]]] = {name: [] for name in codes}
    own_niceness = os.getpriority(os.PRIO_PROCESS, team.workers[0].pid)  # what this checkout's workers chose
    print(f"workers: nice {own_niceness} (current), {args.baseline_worker_nice} (baseline rounds)", flush=True)
    for round_index in range(args.rounds):
        # ABBA: the codes' order turns every round. Why: the runs' history grows while the bench runs, and a
        # page opened later catches up on more events, so the code always measured second paid more
        order = list(codes.items()) if round_index % 2 == 0 else list(reversed(codes.items()))
        for name, root in order:
            set_worker_niceness(team, own_niceness if name == "current" else args.baseline_worker_nice)
            team.code_root = root
            team.api_processes = args.processes if name == "current" else args.baseline_processes
            team.start_api()
            try:
                with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as streams:
                    streams.submit(int).result()  # the streams' process is up (imports done) before the clock runs
                    warm_up = min(args.users, 4), 3.0, running_jobs(team) or [1]
                    await load_round(team, *warm_up, seed=99, streams=streams)
                    results[name].append(await measured_round(team, args, round_index, streams))
            finally:
                team.stop_api()
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--users", type=int, default=20)
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--baseline", type=Path, help="another checkout's root (with backend/ and jobs/)")
    parser.add_argument(
        "--baseline-worker-nice",
        type=int,
        default=0,
        help="the workers' niceness in the baseline's rounds (default 0: before worker_nice)",
    )
    parser.add_argument(
        "--ramp-s",
        type=float,
        default=0.0,
        help="users and their streams start at seeded moments within this many s (default 0: all at once)",
    )
    parser.add_argument("--reads-csv", type=Path, help="also write every read (its time, latency, route) here")
    parser.add_argument("--processes", type=int, default=1, help="this checkout's API processes (telasto serve)")
    parser.add_argument("--baseline-processes", type=int, default=1, help="the baseline API's processes")
    args = parser.parse_args()
    codes = {"current": REPO} if args.baseline is None else {"baseline": args.baseline, "current": REPO}
    postgres, redis = PrivatePostgres(), PrivateRedis(appendonly=False)
    storage = Path(tempfile.mkdtemp(prefix="telasto-load-"))
    try:
        postgres.start()
        redis.start()
        upgrade_database(postgres.url)
        team = Topology(
            database_url=postgres.url,
            queue_url=f"{redis.url}?name=load",
            storage_dir=storage,
            lease_s=10.0,
            runner=None,
        )
        team.start_api()  # seeds the library; submits the long runs
        for _ in range(4):
            httpx.post(f"{team.base_url}/api/jobs", json=LONG_RUN, headers=team.headers, timeout=30).raise_for_status()
        team.stop_api()
        team.start_worker()
        team.start_worker()
        wait_for_progress(team, workers=2)
        results = asyncio.run(run_rounds(team, codes, args))
        print_table(results, args)
        if args.reads_csv:
            write_reads(results, args.reads_csv)
    finally:
        if "team" in locals():
            team.close()
        redis.close()
        postgres.close()


if __name__ == "__main__":
    main()
