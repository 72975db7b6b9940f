"""``telasto worker``, ``telasto run``, ``telasto jobs`` and ``telasto cancel``: the job queue from a shell.

``run``, ``jobs`` and ``cancel`` work through a ``Backend`` (``telasto.cli.backends``): the local database and
queue, or a server's API when one is configured; both answer with the API's job JSON, printed the same way.
``worker`` always runs here, on the settings' database and queue.
"""

from __future__ import annotations

import argparse
import logging
import sys
import time
from datetime import datetime
from typing import Any

from telasto.cli.backends import Backend, only_local, select_backend
from telasto.cli.errors import CliError
from telasto.cli.options import SPEED_HELP, WINDOW_HELP, add_json, parse_speeds, parse_window, print_json
from telasto.cli.progress import ProgressView
from telasto.config import get_settings

FINAL_STATES = ("succeeded", "failed", "diverged", "cancelled")
HINT_AFTER_S = 5.0
POLL_S = 0.25


def register(sub: Any) -> None:  # sub: argparse._SubParsersAction
    _register_worker(sub)
    _register_run(sub)
    jobs = sub.add_parser("jobs", help="list simulation jobs, newest first")
    jobs.add_argument("--state", help="only this state: queued, running, succeeded, failed, diverged, cancelled")
    jobs.add_argument("--assembly", help="only jobs of this assembly")
    jobs.add_argument("--user", help="only jobs submitted by this user")
    jobs.add_argument("--limit", type=int, default=30, help="at most this many jobs (default 30)")
    add_json(jobs)
    jobs.set_defaults(func=cmd_jobs)
    cancel = sub.add_parser("cancel", help="cancel a queued or running job")
    cancel.add_argument("job_id", type=int, metavar="ID", help="the job's id (see `telasto jobs`)")
    add_json(cancel)
    cancel.set_defaults(func=cmd_cancel)


def _register_worker(sub: Any) -> None:
    from telasto.cli import worker_health

    worker = sub.add_parser("worker", help="run simulation jobs from the queue (one per machine, or more)")
    worker.add_argument("--concurrency", type=int, default=None, help="jobs at once (default from settings)")
    worker.add_argument("--lease-seconds", type=float, default=10.0, help="a silent worker loses its job after")
    worker.add_argument("--reaper-interval", type=float, default=2.0, help="seconds between reaper rounds")
    worker.add_argument(
        "--orphan-grace", type=float, default=30.0, help="re-send a queued job's lost message after (s)"
    )
    worker.add_argument("--runner", help="module:function replacing the simulation (tests, plugins)")
    worker_health.add_options(worker)
    worker.set_defaults(func=cmd_worker)


def _register_run(sub: Any) -> None:
    run = sub.add_parser("run", help="submit simulation jobs and follow them with a progress bar")
    run.add_argument("--assembly", required=True, help="assembly name, e.g. thesis-sled-type1")
    run.add_argument("--revision", type=int, help="assembly revision (default: latest)")
    speed = run.add_mutually_exclusive_group(required=True)
    speed.add_argument("--speed-kmh", help=SPEED_HELP)
    speed.add_argument("--schedule", help="speed schedule 't:v,t:v,...' (s and km/h)")
    run.add_argument("--end-time", type=float, required=True, help="simulated seconds")
    run.add_argument("--window", help=WINDOW_HELP)
    run.add_argument(
        "--solver", action="append", default=[], metavar="KEY=VALUE", help="extra SimSettings field (repeatable)"
    )
    run.add_argument("--priority", type=int, default=0, help="higher runs first (default 0)")
    run.add_argument("--no-reuse", action="store_true", help="run again even if an identical run exists")
    run.add_argument("--detach", action="store_true", help="print the job id and return at once")
    run.add_argument("--inline", action="store_true", help="run the job in this process (no worker needed)")
    add_json(run)
    run.set_defaults(func=cmd_run)


def cmd_worker(args: argparse.Namespace) -> int:
    from telasto_jobs.interface import WorkerOptions, load_callable, lower_priority, run_worker

    from telasto.cli import worker_health
    from telasto.jobs_glue import simulate_runner

    if args.health:
        return worker_health.check(args.heartbeat_file, args.max_age)
    settings = get_settings()
    concurrency = args.concurrency or settings.worker_concurrency
    if not 1 <= concurrency <= 64:
        raise CliError(f"--concurrency: must be between 1 and 64, got {concurrency}")
    if args.lease_seconds < 1 or args.reaper_interval <= 0 or args.orphan_grace <= 0:
        raise CliError("--lease-seconds must be >= 1, --reaper-interval and --orphan-grace > 0")
    try:
        runner = load_callable(args.runner) if args.runner else simulate_runner
    except (ValueError, ImportError) as exc:
        raise CliError(f"--runner: {exc}") from exc
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(levelname)s %(message)s")
    lower_priority(settings.worker_nice)
    options = WorkerOptions(
        concurrency=concurrency,
        lease_s=args.lease_seconds,
        reaper_interval_s=args.reaper_interval,
        orphan_grace_s=args.orphan_grace,
    )
    with worker_health.Heartbeat(settings, args.heartbeat_file):
        run_worker(settings, options, runner)
    return 0


def _parse_schedule(text: str) -> list[tuple[float, float]]:
    try:
        return [(float(t), float(v)) for t, v in (point.split(":") for point in text.split(","))]
    except ValueError as exc:
        raise CliError(f"--schedule: expected 't:v,t:v,...' with numbers, got {text!r}") from exc


def _parse_solver(pairs: list[str]) -> dict[str, Any] | None:
    import yaml

    from telasto.safe_docs import DocumentLimitError, load_yaml

    solver: dict[str, Any] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise CliError(f"--solver: expected KEY=VALUE, got {pair!r}")
        try:
            solver[key] = load_yaml(value)
        except (yaml.YAMLError, DocumentLimitError) as exc:
            raise CliError(f"--solver {key}: not a YAML value: {str(exc).splitlines()[0]}") from exc
    return solver or None


def _job_requests(args: argparse.Namespace) -> list[dict[str, Any]]:
    """One validated run request per speed (or one for the schedule), as the API's JSON body."""
    from pydantic import ValidationError
    from telasto_jobs.interface import JobCreate

    fields: dict[str, Any] = dict(
        assembly=args.assembly,
        revision=args.revision,
        end_time_s=args.end_time,
        priority=args.priority,
        window_s=parse_window(args.window),
        solver=_parse_solver(args.solver),
        reuse=not args.no_reuse,
        speed_schedule=_parse_schedule(args.schedule) if args.schedule else None,
    )
    speeds: list[float | None] = list(parse_speeds(args.speed_kmh)) if args.speed_kmh else [None]
    try:
        return [JobCreate(**fields, speed_kmh=speed).model_dump(mode="json") for speed in speeds]
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(part) for part in first["loc"]) or "job"
        raise CliError(f"{where}: {first['msg']}") from exc


def cmd_run(args: argparse.Namespace) -> int:
    backend = select_backend()
    if args.inline:
        only_local(backend, "--inline")
    requests = _job_requests(args)
    jobs = [backend.submit_job(request) for request in requests]
    for job in jobs:
        reused = f" (reused result of job {job['reused_from']})" if job.get("reused_from") else ""
        print(f"job {job['id']}: {job['state']}{reused}", file=sys.stderr if args.json else sys.stdout, flush=True)
    if not args.detach:
        try:
            jobs = [_follow(backend, job["id"], args.inline, args.json) for job in jobs]
        except KeyboardInterrupt:
            ids = " ".join(str(job["id"]) for job in jobs)
            print(f"\nstopped following; the job(s) go on (telasto cancel {ids})", file=sys.stderr)
            return 130
    if args.json:
        print_json(jobs[0] if len(jobs) == 1 else jobs)
    return 0 if args.detach or all(job["state"] == "succeeded" for job in jobs) else 1


def _status(job: dict[str, Any]) -> str:
    eta = f"eta {job['eta_s']:5.1f} s" if job.get("eta_s") is not None else "eta   ?  "
    return f"{job['state']:<9} t={job['sim_time_s']:7.3f} s  {eta}"


def _follow(backend: Backend, job_id: int, inline: bool, quiet: bool) -> dict[str, Any]:
    """Show the job's progress until it is final; print its outcome (unless ``quiet``); its last JSON."""
    if inline:
        backend.run_inline(job_id)
    started, hinted = time.monotonic(), False
    with ProgressView(f"job {job_id}") as view:
        while True:
            job = backend.get_job(job_id)
            view.update(float(job["progress"]), _status(job))
            if job["state"] in FINAL_STATES:
                break
            if job["state"] == "queued" and not hinted and time.monotonic() - started > HINT_AFTER_S:
                hinted = True
                sys.stderr.write(
                    f"still queued: is a worker running for {backend.where}? "
                    "(`telasto worker`, `telasto serve`, or --inline)\n"
                )
            time.sleep(POLL_S)
    if not quiet:
        print(_outcome(job))
    return job


def _outcome(job: dict[str, Any]) -> str:
    if job["state"] != "succeeded":
        return f"job {job['id']} {job['state']}: {job['error']}"
    summary = job.get("summary") or {}
    return f"job {job['id']} succeeded: " + ", ".join(f"{key}={value}" for key, value in summary.items())


def _created(text: str) -> str:
    return datetime.fromisoformat(text.replace("Z", "+00:00")).strftime("%Y-%m-%d %H:%M:%S")


def cmd_jobs(args: argparse.Namespace) -> int:
    page = select_backend().list_jobs(args.state, args.assembly, args.user, args.limit)
    if args.json:
        print_json(page)
        return 0
    print(f"{'id':>6}  {'state':<9}  {'progress':>8}  {'assembly':<24}  {'rev':>3}  {'user':<10}  created")
    for job in page["items"]:
        print(
            f"{job['id']:>6}  {job['state']:<9}  {job['progress']:>8.1%}  {job['assembly'][:24]:<24}  "
            f"{job['revision']:>3}  {job['submitted_by'][:10]:<10}  {_created(job['created_at'])}"
        )
    print(f"{len(page['items'])} of {page['total']} job(s)")
    return 0


def cmd_cancel(args: argparse.Namespace) -> int:
    job = select_backend().cancel_job(args.job_id)
    if args.json:
        print_json(job)
        return 0
    status = "cancelled" if job["state"] == "cancelled" else "cancel requested (the worker stops within ~1 s)"
    print(f"job {job['id']}: {status}")
    return 0
