"""Benchmark: the shipped example study end to end on N worker processes (default 2), in a scratch folder.

    .venv/bin/python bench/bench_study.py [--study examples/studies/thesis-sled.yaml] [--workers 2] [--loads 20]

Creates the study in a fresh embedded database (migrated and seeded like the server), starts the workers,
follows the study until it is finished and prints a table: wall time of the whole study, job counts per
state, job wall times (from the job rows), and the comparison table. Then it measures the study page's load
through the real app (``TestClient(create_app())`` on the scratch database, embedded worker and viewer off):
``GET /studies/{id}`` (the HTML) and ``GET /api/studies/{id}`` (the JSON the page renders from), ``--loads``
times each, p50 and max in ms. It takes minutes (a benchmark, no test).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "studies" / "thesis-sled.yaml"


def _configure(storage: Path) -> None:
    os.environ["TELASTO_STORAGE_DIR"] = str(storage)
    os.environ["TELASTO_DATABASE_URL"] = f"sqlite:///{storage / 'telasto.db'}"
    os.environ.pop("TELASTO_QUEUE_URL", None)
    from telasto.config import get_settings

    get_settings.cache_clear()


def _job_rows(study_id: int) -> list[Any]:
    from telasto.cli.study_cmds import _session
    from telasto.studies import service

    with _session(prepare=False) as session:
        study = service.get_study(session, study_id)
        return [job for _, job in service.run_records(session, study)]


def _seconds(job: Any) -> float | None:
    if job.started_at is None or job.finished_at is None:
        return None
    return float((job.finished_at - job.started_at).total_seconds())


def page_loads(study_id: int, loads: int) -> list[tuple[str, list[float], int]]:
    """(path, wall times in ms, bytes of the last answer) of each page-load request, ``loads`` times each."""
    from fastapi.testclient import TestClient
    from telasto.api.app import create_app
    from telasto.config import Settings

    settings = Settings(embedded_worker=False, viewer_enabled=False, prepare_database=False)
    out = []
    with TestClient(create_app(settings)) as client:
        for path in (f"/studies/{study_id}", f"/api/studies/{study_id}"):
            times, size = [], 0
            for _ in range(loads):
                start = time.perf_counter()
                response = client.get(path)
                times.append((time.perf_counter() - start) * 1000.0)
                if response.status_code != 200:
                    raise RuntimeError(f"GET {path}: HTTP {response.status_code}: {response.text[:200]}")
                size = len(response.content)
            out.append((path, times, size))
    return out


def _report_loads(results: list[tuple[str, list[float], int]]) -> None:
    rows = [("request", "loads", "p50 ms", "max ms", "answer")]
    for path, times, size in results:
        rows.append(
            (
                f"GET {path}",
                str(len(times)),
                f"{statistics.median(times):.1f}",
                f"{max(times):.1f}",
                f"{size / 1024:.1f} KiB",
            )
        )
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    print("\nstudy page load (TestClient, in process; the first load is included)")
    for row in rows:
        print(
            "  ".join(
                cell.ljust(width) if i == 0 else cell.rjust(width)
                for i, (cell, width) in enumerate(zip(row, widths, strict=True))
            )
        )


def run(study_file: Path, workers: int, poll_s: float, loads: int = 20) -> int:
    from telasto.cli.study_cmds import _session, _table, _workers, follow, load_spec_file
    from telasto.studies import service

    spec = load_spec_file(study_file)
    with _session() as session:
        study = service.create_study(session, spec, "bench")
        study_id, n_jobs, n_variants = study.id, len(study.runs), len(study.variants)
    start = time.monotonic()
    with _workers(workers):
        state = follow(study_id, poll_s)
    wall = time.monotonic() - start
    jobs = _job_rows(study_id)
    print(_table(study_id, 1.0))
    _report(spec.name, n_variants, len(spec.speeds_kmh), n_jobs, workers, wall, state, jobs)
    if loads > 0:
        _report_loads(page_loads(study_id, loads))
    return 0 if state == "finished" else 1


def _report(
    name: str,
    n_variants: int,
    n_speeds: int,
    n_jobs: int,
    workers: int,
    wall: float,
    state: str,
    jobs: list[Any],
) -> None:
    times = [t for t in (_seconds(job) for job in jobs) if t is not None]
    counts: dict[str, int] = {}
    for job in jobs:
        counts[job.state] = counts.get(job.state, 0) + 1
    sim = [float((job.summary or {}).get("sim_time_s") or 0.0) for job in jobs]
    rows = [
        ("study", name),
        ("variants x speeds = jobs", f"{n_variants} x {n_speeds} = {n_jobs}"),
        ("workers (processes)", str(workers)),
        ("final state", state),
        ("jobs per state", ", ".join(f"{k}={v}" for k, v in sorted(counts.items()))),
        ("study wall time", f"{wall:.1f} s ({wall / 60:.2f} min)"),
        ("job wall time mean / max", f"{statistics.fmean(times):.1f} / {max(times):.1f} s" if times else "-"),
        ("simulated time total", f"{sum(sim):.1f} s"),
        ("wall per simulated s (per worker)", f"{sum(times) / sum(sim):.2f}" if sum(sim) > 0 else "-"),
    ]
    width = max(len(k) for k, _ in rows)
    print("\n" + "\n".join(f"{k:<{width}}  {v}" for k, v in rows))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", type=Path, default=EXAMPLE)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--poll", type=float, default=10.0, help="seconds between progress lines")
    parser.add_argument("--storage", type=Path, help="scratch folder (default: a temporary one, removed after)")
    parser.add_argument("--loads", type=int, default=20, help="page loads measured per request (0: none)")
    args = parser.parse_args()
    if args.storage is not None:
        _configure(args.storage)
        return run(args.study, args.workers, args.poll, args.loads)
    with tempfile.TemporaryDirectory(prefix="telasto-bench-study-") as folder:
        _configure(Path(folder))
        return run(args.study, args.workers, args.poll, args.loads)


if __name__ == "__main__":
    sys.exit(main())
