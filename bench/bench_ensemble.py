"""Benchmark: the shipped example study with ``uncertainty`` (issue 17.7) on N worker processes, in a scratch folder.

    .venv/bin/python bench/bench_ensemble.py [--samples 16] [--variants K] [--speeds 10,25,50] [--workers 2]
        [--calibrate-to 25:12.673] [--warm 1.0:1.5]

Creates the example study (examples/studies/thesis-sled.yaml) with ``uncertainty: {samples, seed}`` in a fresh
embedded database, optionally cut to its first K variants (the baseline always included) and fewer speeds,
starts the workers, waits until every job (the nominal runs and every ensemble's) is final, and prints the
machine, the job counts, the wall time and the mean job wall / CPU time. The last line is the time the full
example (8 variants x 3 speeds x (16 + 1) runs) needs on the same workers at the measured mean job wall time:
a projection from this run's jobs, labelled so. Then the robust comparison: per variant and speed the median
paired power change (%), its 90 % interval and P(cheaper), and the ranking by power. With ``--calibrate-to``
each baseline sample's tension is first fitted to that point and every variant reuses it (two more runs per
sample; the loop moves the study on once the fits are in, as a read of ``/robust`` does). It takes minutes
(a benchmark, no test).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "studies" / "thesis-sled.yaml"
FULL_RUNS = 8 * 3 * (16 + 1)  # the whole example with 16 samples: nominal runs + ensemble runs


def _configure(storage: Path) -> None:
    os.environ["TELASTO_STORAGE_DIR"] = str(storage)
    os.environ["TELASTO_DATABASE_URL"] = f"sqlite:///{storage / 'telasto.db'}"
    os.environ.pop("TELASTO_QUEUE_URL", None)
    from telasto.config import get_settings

    get_settings.cache_clear()


def _spec(args: argparse.Namespace) -> Any:
    from telasto.cli.study_cmds import load_spec_file
    from telasto.studies.spec import UncertaintySpec

    spec = load_spec_file(EXAMPLE, confirm=True)
    target = None
    if args.calibrate_to:
        speed, torque = (float(v) for v in args.calibrate_to.split(":"))
        target = {"speed_kmh": speed, "torque_nm": torque}
    warm = None
    if args.warm:  # sample runs from the variant's nominal steady state: settle, then average (s)
        settle, average = (float(v) for v in args.warm.split(":"))
        warm = {"settle_s": settle, "average_s": average}
    uncertainty = UncertaintySpec.model_validate(
        {"samples": args.samples, "seed": args.seed, "calibrate_to": target, "warm_start": warm}
    )
    update: dict[str, Any] = {"uncertainty": uncertainty, "confirm": True}
    if args.speeds:
        update["speeds_kmh"] = [float(v) for v in args.speeds.split(",")]
    spec = spec.model_copy(update=update)
    if args.variants is not None:  # keep the first K grid variants: cut the grid's axes to their first options
        from telasto.studies.service import _expand

        chosen = [v for v in _expand(spec.variants, spec.grid, include_baseline=False)][: args.variants]
        explicit = [{"name": v.name.replace(",", "+"), "changes": dict(v.changes)} for v in chosen]
        spec = spec.model_validate({**spec.model_dump(), "grid": [], "variants": explicit})
    return spec


def _jobs() -> list[Any]:
    from sqlalchemy import select
    from telasto.cli.study_cmds import _session
    from telasto.db.models_jobs import Job

    with _session(prepare=False) as session:
        return list(session.execute(select(Job)).scalars())


def run(args: argparse.Namespace) -> int:
    from telasto.cli.study_cmds import _session, _workers
    from telasto.studies import service

    spec = _spec(args)
    with _session() as session:
        study = service.create_study(session, spec, "bench")
        study_id = study.id
    start = time.monotonic()
    with _workers(args.workers):
        while _advance(study_id) or any(job.state in ("queued", "running") for job in _jobs()):
            time.sleep(args.poll)
            done = sum(job.state not in ("queued", "running") for job in _jobs())
            print(f"{time.monotonic() - start:7.0f} s  {done} jobs final", file=sys.stderr)
    wall = time.monotonic() - start
    _report(study_id, args, wall, _jobs())
    _robust(study_id)
    return 0


def _advance(study_id: int) -> bool:
    """Move a calibrated study on once its fits are in; True while an ensemble still waits for them."""
    from telasto.cli.study_cmds import _session
    from telasto.db.models_studies import Study
    from telasto.db.models_uncertainty import Ensemble
    from telasto.uncertainty.study import advance_study

    with _session(prepare=False) as session:
        study = session.get(Study, study_id)
        advance_study(session, study, "bench")
        stages = [e.stage for e in session.query(Ensemble).filter(Ensemble.study_id == study_id)]
    return any(stage != "running" for stage in stages)


def _robust(study_id: int) -> None:
    """The robust comparison: a row per variant and speed, then the ranking by power."""
    from telasto.cli.study_cmds import _session
    from telasto.db.models_studies import Study
    from telasto.uncertainty.study import robust_comparison

    with _session(prepare=False) as session:
        robust = robust_comparison(session, session.get(Study, study_id))
    print(f"robust comparison (samples {robust.get('samples')}, calibrate_to {robust.get('calibrate_to')}):")
    heads = ("median %", "p05 %", "p95 %", "P(cheaper)")
    print(f"  {'variant':<28} {'km/h':>5} " + " ".join(f"{h:>10}" for h in heads) + " pairs  verdict")
    for e in robust["changes"]:
        cells = [e.get(k) for k in ("median_change_pct", "p05_change_pct", "p95_change_pct")]
        shown = [f"{'-' if v is None else f'{v:+.2f}':>10}" for v in cells]
        p_cheaper = e.get("p_cheaper")
        shown.append(f"{'-' if p_cheaper is None else f'{p_cheaper:.2f}':>10}")
        print(f"  {e['variant']:<28} {e['speed_kmh']:>5g} {' '.join(shown)} {e['n_pairs']:>5}  {e['verdict']}")
    print("ranking by power (mean over speeds of the median paired change):")
    for place, r in enumerate(robust["ranking"], 1):
        print(f"  {place}. {r['variant']:<28} {r['mean_median_power_change_pct']:+.2f} % ({r['speeds']} speeds)")


def _split_cpu(study_id: int, ran: list[Any]) -> tuple[list[float], list[float], list[float]]:
    """CPU s of the nominal jobs, of the sample jobs (own run) and of the warm sources the sample jobs ran."""
    from telasto.cli.study_cmds import _session
    from telasto.db.models_uncertainty import Ensemble

    with _session(prepare=False) as session:
        ensembles = session.query(Ensemble).filter(Ensemble.study_id == study_id)
        sample_ids = {run["job_id"] for ensemble in ensembles for run in ensemble.runs}
    nominal, samples, sources = [], [], []
    for job in ran:
        summary = job.summary or {}
        (samples if job.id in sample_ids else nominal).append(float(summary.get("cpu_time_s") or 0.0))
        if float(summary.get("warm_source_cpu_s") or 0.0) > 0.5:  # a source run, not a kept state's load
            sources.append(float(summary["warm_source_cpu_s"]))
    return nominal, samples, sources


def _report(study_id: int, args: argparse.Namespace, wall: float, jobs: list[Any]) -> None:
    counts: dict[str, int] = {}
    for job in jobs:
        counts[job.state] = counts.get(job.state, 0) + 1
    ran = [j for j in jobs if j.started_at is not None and j.finished_at is not None and not j.reused_from]
    walls = [float((j.finished_at - j.started_at).total_seconds()) for j in ran]
    nominal, samples, sources = _split_cpu(study_id, ran)
    mean_wall = statistics.fmean(walls) if walls else float("nan")
    c_nom, c_smp = (statistics.fmean(v) if v else float("nan") for v in (nominal, samples))
    c_src = statistics.fmean(sources) if sources else 0.0
    n_nom, n_smp = 8 * 3, 8 * 3 * 16  # the full example: nominal runs, sample runs (+ one source per variant x speed)
    full_cpu = n_nom * c_nom + n_smp * c_smp + (n_nom * c_src if args.warm else 0.0)
    total_cpu = sum(nominal) + sum(samples) + sum(sources)
    rows = [
        ("machine", f"{platform.node()} {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()}"),
        (
            "study",
            f"{study_id}: samples {args.samples}, variants {args.variants or 'all'}, "
            f"speeds {args.speeds or 'example'}, warm {args.warm or 'no (from rest)'}",
        ),
        ("workers (processes)", str(args.workers)),
        ("jobs per state", ", ".join(f"{k}={v}" for k, v in sorted(counts.items()))),
        ("wall time", f"{wall:.0f} s ({wall / 60:.1f} min)"),
        ("job wall mean", f"{mean_wall:.1f} s"),
        (
            "CPU: nominal / sample / warm source",
            f"{c_nom:.2f} s x {len(nominal)} / {c_smp:.2f} s x {len(samples)} / "
            f"{c_src:.2f} s x {len(sources)}; total {total_cpu:.0f} s",
        ),
        (
            "projection: full example, 16 samples",
            f"{FULL_RUNS} runs x {mean_wall:.1f} s / {args.workers} workers = "
            f"{FULL_RUNS * mean_wall / args.workers / 60:.1f} min (at this run's job wall time)",
        ),
        (
            "projection on idle cores (CPU bound)",
            f"({n_nom} x {c_nom:.2f} + {n_smp} x {c_smp:.2f}"
            + (f" + {n_nom} x {c_src:.2f}" if args.warm else "")
            + f") CPU s / {args.workers} = {full_cpu / args.workers / 60:.1f} min",
        ),
    ]
    width = max(len(k) for k, _ in rows)
    print("\n".join(f"{k:<{width}}  {v}" for k, v in rows))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=16)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--variants", type=int, default=None, help="first K variants only (default: all)")
    parser.add_argument("--speeds", default=None, help="e.g. 25 (default: the example's)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--poll", type=float, default=10.0)
    parser.add_argument("--calibrate-to", default=None, help="SPEED:TORQUE, e.g. 25:12.673 (per-sample fits)")
    parser.add_argument("--warm", default=None, help="SETTLE:AVERAGE s, e.g. 1.0:1.5 (warm-started samples)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="telasto-bench-ensemble-") as folder:
        _configure(Path(folder))
        return run(args)


if __name__ == "__main__":
    sys.exit(main())
