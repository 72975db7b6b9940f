"""``telasto simulate``: run an assembly (type 1 rig, or the full vehicle for type 2/3) at one or more speeds
and print a JSON summary (the full vehicle adds its outputs, docs/vehicle.md; ``--terrain``, ``--towing-force``).

The assembly is resolved through the design library (database of the settings); without a usable database
the seeded thesis sled ``thesis-sled-type1`` still resolves from the seed files. ``--out`` writes the time
series (Parquet, or CSV by the file extension; a sweep adds ``_<speed>kmh`` to the name)."""

from __future__ import annotations

import argparse
import contextlib
import json
from pathlib import Path
from typing import Any

from telasto.cli.errors import CliError
from telasto.cli.options import SPEED_HELP, WINDOW_HELP, add_json, parse_speeds, parse_window
from telasto.cli.progress import ProgressView

THESIS_ASSEMBLY = "thesis-sled-type1"
SUMMARY_KEYS = (
    "status",
    "mean_torque_nm",
    "torque_spread_nm",
    "mean_speed_kmh",
    "power_w",
    "sim_time_s",
    "wall_time_s",
    "cpu_time_s",
    "build_cpu_s",
    "steps",
    "step_s",
    "diverged_at_s",
    "cause",
    "max_path_deviation_mm",
    "notes",
    "loss_budget",
)
VEHICLE_ASSEMBLIES = ("thesis-sled", "thesis-sled-snow")  # seeded type-2/-3 assemblies (no database needed)
VEHICLE_KEYS = (  # docs/vehicle.md
    "kind",
    "track_speed_kmh",
    "slip",
    "flat_slip",
    "motion_resistance_n",
    "drawbar_pull_n",
    "towing_force_n",
    "ground_thrust_n",
    "ground_resistance_n",
    "ground_normal_n",
    "weight_n",
    "pitch_deg",
    "front_travel_mm",
    "f_spring_compression_mm",
    "r_spring_compression_mm",
    "max_sinkage_mm",
    "front_normal_n",
    "front_resistance_n",
    "contact_length_mm",
    "belly_drag_n",
    "belly_normal_n",
    "belly_contact_mm",
    "max_rear_bump_stop_n",
    "max_front_stop_n",
    "aero_drag_n",
    "ski_friction_n",
    "window_s",
    "window_steady",
    "steady_reason",
    "torque_drift_nm",
    "torque_subwindow_spread_nm",
    "speed_drift_kmh",
    "steady_torque_limit_nm",
    "steady_speed_limit_kmh",
)


def register(sub: Any) -> None:  # sub: argparse._SubParsersAction
    p = sub.add_parser("simulate", help="simulate the type-1 rig (track in the air) of an assembly")
    p.add_argument("--assembly", required=True, help="assembly name, e.g. thesis-sled-type1")
    p.add_argument("--revision", type=int, default=None, help="assembly revision (default: latest)")
    p.add_argument("--speed-kmh", required=True, help=SPEED_HELP)
    p.add_argument(
        "--end-time",
        type=float,
        default=None,
        help="simulated time in s (default 9; full vehicle: launch + settling + window, docs/vehicle.md)",
    )
    p.add_argument("--window", default=None, help=WINDOW_HELP + " (default 6,9 or the last third)")
    p.add_argument("--step", type=float, default=None, help="integration step in s (default: from the rig)")
    p.add_argument("--integrator", choices=("VelocityVerlet", "RK44"), default="VelocityVerlet", help="time integrator")
    p.add_argument(
        "--connection-law",
        choices=("isotropic", "linear", "polynomial"),
        default="isotropic",
        help="segment connection (isotropic: fastest, the default; polynomial: the Table 1 reference)",
    )
    p.add_argument("--terrain", default=None, help="full vehicle: run on this terrain subsystem instead")
    p.add_argument("--towing-force", type=float, default=0.0, help="full vehicle: towing force in N")
    p.add_argument("--road-file", default=None, help="full vehicle on a hard road: an Adams road .rdf")
    p.add_argument("--out", default=None, help="write the time series to FILE (.parquet or .csv)")
    add_json(p)
    p.set_defaults(func=cmd_simulate)


def window_or_default(text: str | None, end_time_s: float) -> tuple[float, float]:
    """``--window A,B``, else 6..9 s (the thesis window) or the last third of a shorter run."""
    window = parse_window(text)
    if window is not None:
        return window
    return (6.0, 9.0) if end_time_s >= 9.0 else (end_time_s * 2.0 / 3.0, end_time_s)


def make_settings(args: argparse.Namespace, speed_kmh: float, rig: Any = None) -> Any:
    """The run's settings; a full vehicle without ``--end-time`` and ``--window`` gets its steady default
    (``telasto.sim.vehicle.drive.default_timing``)."""
    from pydantic import ValidationError

    from telasto.sim_contract.settings import SimSettings

    end_time = 9.0 if args.end_time is None else args.end_time
    window = window_or_default(args.window, end_time)
    if rig is not None and args.end_time is None and args.window is None and hasattr(rig, "launch"):
        from telasto.sim.vehicle.drive import default_timing
        from telasto.sim.vehicle.recorder import SETTLE_S

        end_time, window = default_timing(rig, speed_kmh, SETTLE_S)
    try:
        return SimSettings(
            speed_kmh=speed_kmh,
            end_time_s=end_time,
            window_s=window,
            step_s=args.step,
            integrator=args.integrator,
            connection_law=args.connection_law,
        )
    except ValidationError as exc:
        first = exc.errors()[0]
        field = ".".join(str(x) for x in first["loc"]) or ("window_s" if "window_s" in first["msg"] else "settings")
        option = {
            "speed_kmh": "--speed-kmh",
            "end_time_s": "--end-time",
            "window_s": "--window",
            "step_s": "--step",
        }.get(field.split(".")[0], field)
        raise CliError(f"{option}: {first['msg']}") from exc


def resolve_rig(
    assembly: str,
    revision: int | None,
    terrain: str | None = None,
    towing_n: float = 0.0,
    road: str | None = None,
) -> Any:
    """The rig of an assembly revision (Type1Rig, or VehicleRig for type 2/3) through the library database,
    else from the seed files (the seeded thesis assemblies)."""
    if terrain is not None or towing_n or road is not None:
        return _vehicle_options(resolve_rig(assembly, revision), terrain, towing_n, road)
    load_rig: Any = None
    with contextlib.suppress(ImportError):
        from telasto.library.service import load_rig
    if load_rig is not None:
        try:
            return _rig_from_database(load_rig, assembly, revision)
        except _DatabaseUnavailableError:
            if assembly != THESIS_ASSEMBLY:
                raise CliError(f"--assembly {assembly}: the design database is not available") from None
    if assembly == THESIS_ASSEMBLY and revision in (None, 1):
        from telasto.library.to_rig import thesis_type1_rig

        return thesis_type1_rig()
    if assembly in VEHICLE_ASSEMBLIES and revision in (None, 1):
        from telasto.library.to_vehicle import seed_vehicle_rig

        return seed_vehicle_rig(assembly)
    raise CliError(f"--assembly {assembly}: unknown assembly (without a database only {THESIS_ASSEMBLY})")


class _DatabaseUnavailableError(Exception):
    pass


def _vehicle_options(rig: Any, terrain: str | None, towing_n: float, road: str | None) -> Any:
    """Apply ``--terrain`` (from the seed library), ``--towing-force`` and ``--road-file`` to a vehicle rig."""
    from telasto.library.resolve import ResolutionError
    from telasto.library.seed_files import load_seed_library
    from telasto.library.to_vehicle import road_from_file, vehicle_with_terrain
    from telasto.sim_contract.vehicle_rig import VehicleRig

    if not isinstance(rig, VehicleRig):
        raise CliError("--terrain/--towing-force/--road-file: only for a full-vehicle (type 2/3) assembly")
    if towing_n < 0:
        raise CliError("--towing-force: must be >= 0 N")
    try:
        rig = rig if terrain is None else vehicle_with_terrain(rig, load_seed_library(), terrain)
    except ResolutionError as exc:
        raise CliError(f"--terrain {terrain}: {exc.reason}") from exc
    if road is not None:
        try:
            rig = road_from_file(rig, road)
        except (OSError, ValueError) as exc:  # TeimOrbitError and ResolutionError are ValueErrors
            raise CliError(f"--road-file {road}: {exc}") from exc
    return rig.model_copy(update={"towing_force_n": towing_n})


def _rig_from_database(load_rig: Any, assembly: str, revision: int | None) -> Any:
    from telasto.config import get_settings

    try:
        from telasto.db.session import make_engine, session_factory, upgrade_database
        from telasto.library.seed import ensure_seeded

        url = get_settings().resolved_database_url
        upgrade_database(url)
        engine = make_engine(url)
        ensure_seeded(engine)
        session = session_factory(engine)()
    except Exception as exc:  # no usable database: fall back to the seed files
        raise _DatabaseUnavailableError(str(exc)) from exc
    try:
        return load_rig(session, assembly, revision, vehicle=True)
    except Exception as exc:  # library errors (not found, invalid) are the user's
        detail = getattr(exc, "problems", None)
        text = "; ".join(p.get("msg", "") for p in detail) if detail else str(exc)
        raise CliError(
            f"--assembly {assembly}" + (f" --revision {revision}" if revision else "") + f": {text}"
        ) from exc
    finally:
        session.close()


def write_series(path: Path, series: dict[str, Any]) -> None:
    """Write the time series as Parquet (default) or CSV (``.csv``)."""
    import pyarrow as pa

    table = pa.table({key: pa.array(list(map(float, values))) for key, values in series.items()})
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".csv":
        import pyarrow.csv as pacsv

        pacsv.write_csv(table, str(path))
    else:
        import pyarrow.parquet as pq

        pq.write_table(table, str(path))


def _out_path(base: str, speed: float, sweep: bool) -> Path:
    path = Path(base)
    return path.with_name(f"{path.stem}_{speed:g}kmh{path.suffix}") if sweep else path


def run_one(rig: Any, args: argparse.Namespace, speed: float, sweep: bool) -> dict[str, Any]:
    from telasto.sim.run import simulate
    from telasto.sim.vehicle.ground import NoBearingError
    from telasto.sim.vehicle.placement import VehicleStartError
    from telasto.sim.vehicle.run import simulate_vehicle
    from telasto.sim.wrapper import WrapError
    from telasto.sim_contract.vehicle_rig import VehicleRig

    settings = make_settings(args, speed, rig)
    vehicle = isinstance(rig, VehicleRig)
    run = simulate_vehicle if vehicle else simulate
    try:
        with ProgressView(f"simulate {speed:g} km/h") as view:
            result = run(rig, settings, on_progress=lambda e: view.update(e.fraction, f"t={e.sim_time_s:6.2f} s"))
    except WrapError as exc:
        raise CliError(f"--assembly {args.assembly}: the track cannot be wrapped: {exc}") from exc
    except (NoBearingError, VehicleStartError) as exc:
        raise CliError(f"--assembly {args.assembly}: {exc}") from exc
    summary = {key: result.summary.get(key) for key in SUMMARY_KEYS + (VEHICLE_KEYS if vehicle else ())}
    summary["speed_kmh"] = speed
    if args.out:
        path = _out_path(args.out, speed, sweep)
        write_series(path, result.series)
        summary["out"] = str(path)
    return summary


def summary_table(summaries: list[dict[str, Any]]) -> str:
    """The summaries as a terminal table (``--json`` prints every key)."""

    def num(value: Any, spec: str) -> str:
        return "-" if value is None else format(value, spec)

    lines = [f"{'v km/h':>7} {'status':>10} {'T Nm':>9} {'+-':>7} {'P W':>8} {'steps':>7} {'wall s':>7}  cause"]
    for s in summaries:
        lines.append(
            f"{s['speed_kmh']:>7g} {s['status']:>10} {num(s['mean_torque_nm'], '9.3f')} "
            f"{num(s['torque_spread_nm'], '7.3f')} {num(s['power_w'], '8.1f')} {num(s['steps'], '7d')} "
            f"{num(s['wall_time_s'], '7.1f')}  {s.get('cause') or ''}".rstrip()
        )
    return "\n".join(lines)


def cmd_simulate(args: argparse.Namespace) -> int:
    speeds = parse_speeds(args.speed_kmh)
    for speed in speeds:
        make_settings(args, speed)  # reject bad settings before any simulation
    if args.out and Path(args.out).suffix.lower() not in (".parquet", ".csv"):
        raise CliError(f"--out {args.out}: use a .parquet or .csv file name")
    rig = resolve_rig(args.assembly, args.revision, args.terrain, args.towing_force, args.road_file)
    summaries = [run_one(rig, args, speed, len(speeds) > 1) for speed in speeds]
    if args.json:
        print(json.dumps(summaries if len(speeds) > 1 else summaries[0], indent=None))
    else:
        print(summary_table(summaries))
    return 0 if all(s["status"] == "succeeded" for s in summaries) else 1
