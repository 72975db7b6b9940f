"""``telasto predict``: a calibrated ensemble of the type-1 rig (docs/uncertainty.md).

Draws ``--samples`` Latin hypercube samples of the assembly's ranged estimates, optionally re-fits each
sample's static track tension to ``--calibrate-to SPEED:TORQUE_NM``, runs every sample at every speed (here,
``--workers`` processes) and prints per speed the median and 5th/95th percentiles of torque and power and the
inputs that drive the power most. The assembly resolves through the design database of the settings; without
a usable one the seeded assemblies resolve from the seed files.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from telasto.cli.errors import CliError
from telasto.cli.options import parse_speeds
from telasto.cli.sim_cmds import window_or_default

MAX_SAMPLES = 1000


def register(sub: Any) -> None:  # sub: argparse._SubParsersAction
    p = sub.add_parser("predict", help="ensemble prediction with its uncertainty (type-1 rig)")
    p.add_argument("--assembly", required=True, help="assembly name, e.g. thesis-sled-type1")
    p.add_argument("--revision", type=int, default=None, help="assembly revision (default: latest)")
    p.add_argument("--speed-kmh", required=True, help="track speeds in km/h: 10,25,50,80")
    p.add_argument("--samples", type=int, required=True, help=f"ensemble size (1..{MAX_SAMPLES})")
    p.add_argument("--seed", type=int, default=0, help="sampling seed (same seed, same numbers)")
    p.add_argument("--calibrate-to", default=None, help="SPEED:TORQUE_NM, e.g. 25:12.673 (thesis 7.5.1)")
    p.add_argument("--end-time", type=float, default=9.0, help="simulated time per run in s (default 9)")
    p.add_argument("--window", default=None, help="averaging window A,B in s (default 6,9 or the last third)")
    p.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    p.add_argument("--include-unsteady", action="store_true", help="let unsteady windows into the bands")
    p.add_argument("--json", action="store_true", help="print JSON (the default output format)")
    p.set_defaults(func=cmd_predict)


def parse_calibration(text: str | None) -> Any:
    """``SPEED:TORQUE_NM`` -> ``Calibration`` (None when not given); CliError naming the option."""
    if text is None:
        return None
    from telasto.uncertainty.predict import Calibration

    parts = text.split(":")
    try:
        speed, torque = (float(parts[0]), float(parts[1])) if len(parts) == 2 else (math.nan, math.nan)
    except ValueError:
        speed = torque = math.nan
    if not (math.isfinite(speed) and math.isfinite(torque)) or speed <= 0 or torque <= 0:
        raise CliError(f"--calibrate-to: expected SPEED:TORQUE_NM with both > 0, e.g. 25:12.673, got {text!r}")
    return Calibration(speed_kmh=speed, torque_nm=torque)


def resolve_design(assembly: str, revision: int | None) -> tuple[Any, Any]:
    """(spec source, resolved assembly) from the database, else the seed files; CliError naming --assembly."""
    from telasto.library.resolve import ResolutionError, resolve_assembly
    from telasto.library.seed_files import load_seed_library

    source: Any = _database_source()
    if source is None:
        source = load_seed_library()
    try:
        return source, resolve_assembly(source, assembly, revision)
    except ResolutionError as exc:
        raise CliError(f"--assembly {assembly}: {exc}") from exc


def _database_source() -> Any:
    try:
        from telasto.config import get_settings
        from telasto.db.session import make_engine, session_factory, upgrade_database
        from telasto.library.seed import ensure_seeded
        from telasto.library.service import DatabaseSource

        url = get_settings().resolved_database_url
        upgrade_database(url)
        engine = make_engine(url)
        ensure_seeded(engine)
        return DatabaseSource(session_factory(engine)())
    except Exception:  # no usable database: the seed files
        return None


def _check(args: argparse.Namespace, speeds: list[float]) -> Any:
    from pydantic import ValidationError

    from telasto.uncertainty.predict import RunPlan

    if not 1 <= args.samples <= MAX_SAMPLES:
        raise CliError(f"--samples: must be 1..{MAX_SAMPLES}, got {args.samples}")
    if args.workers < 1:
        raise CliError(f"--workers: must be >= 1, got {args.workers}")
    plan = RunPlan(end_time_s=args.end_time, window_s=window_or_default(args.window, args.end_time))
    try:
        for speed in speeds:
            plan.settings(speed)
    except ValidationError as exc:
        first = exc.errors()[0]
        raise CliError(f"--speed-kmh/--end-time/--window: {first['msg']}") from exc
    return plan


def cmd_predict(args: argparse.Namespace) -> int:
    from telasto.uncertainty.predict import build_tasks, run_tasks
    from telasto.uncertainty.report import ensemble_report

    speeds = parse_speeds(args.speed_kmh)
    plan = _check(args, speeds)
    calibration = parse_calibration(args.calibrate_to)
    source, resolved = resolve_design(args.assembly, args.revision)
    if resolved.rig != "type1":
        raise CliError(f"--assembly {args.assembly}: predict runs type-1 assemblies; this one is {resolved.rig}")
    dims, matrix, tasks = build_tasks(source, resolved, speeds, args.samples, args.seed, plan, calibration)
    done = [0]

    def progress(outcome: Any) -> None:
        done[0] += 1
        print(f"sample {outcome.index}: done ({done[0]}/{len(tasks)})", file=sys.stderr)

    outcomes = run_tasks(tasks, workers=args.workers, on_done=progress)
    header = {
        "assembly": args.assembly,
        "revision": resolved.revision,
        "samples": args.samples,
        "seed": args.seed,
        "calibrate_to": None
        if calibration is None
        else {"speed_kmh": calibration.speed_kmh, "torque_nm": calibration.torque_nm},
        "end_time_s": plan.end_time_s,
        "window_s": list(plan.window_s),
    }
    report = ensemble_report(header, dims, matrix, outcomes, speeds, include_unsteady=args.include_unsteady)
    print(json.dumps(report, indent=2, default=float))
    return 0
