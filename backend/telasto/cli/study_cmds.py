"""``telasto study run|list|show|cancel|export`` and ``telasto measured import|list``.

The study commands go through a ``Backend`` (``telasto.cli.backends``): a configured server's API, else the
database of the configured storage (``TELASTO_*`` settings), like the server does; the jobs are run by
whatever workers serve the queue (``telasto serve`` / ``telasto worker``), or (locally) by ``--workers N``
worker processes that ``study run`` starts for the duration of the study. ``measured`` works locally.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from telasto.cli.backends import Backend, only_local, select_backend
from telasto.cli.errors import CliError
from telasto.cli.local_backend import LocalBackend
from telasto.cli.options import WINDOW_HELP, add_json, parse_window, print_json
from telasto.cli.progress import ProgressView
from telasto.studies.spec import StudySpec

DEFAULT_USER = "local"
WORKER_STOP_S = 15.0


def register(sub: Any) -> None:  # sub: argparse._SubParsersAction
    study = sub.add_parser("study", help="design studies: variants x speeds, compared against a baseline")
    cmds = study.add_subparsers(dest="study_command", required=True)
    run = cmds.add_parser("run", help="create a study from a YAML/JSON file, follow it, print the comparison")
    run.add_argument("file", type=Path, help="the study file (see examples/studies/)")
    run.add_argument("--yes", action="store_true", help="confirm a study larger than its max_jobs limit")
    run.add_argument("--no-follow", action="store_true", help="submit and return at once")
    run.add_argument("--workers", type=int, default=0, help="start N worker processes for the duration of the study")
    run.add_argument("--poll", type=float, default=2.0, help="seconds between progress updates")
    run.add_argument("--user", default=DEFAULT_USER, help="recorded as the study's author (locally)")
    add_json(run)
    run.set_defaults(func=cmd_run)
    lst = cmds.add_parser("list", help="studies, newest first, with their progress")
    lst.add_argument("--limit", type=int, default=30, help="at most this many studies (default 30)")
    add_json(lst)
    lst.set_defaults(func=cmd_list)
    show = cmds.add_parser("show", help="progress and comparison of a study")
    show.add_argument("study_id", type=int, help="the study's id (see `telasto study list`)")
    show.add_argument("--k", type=float, default=1.0, help="significant when |change| > k sigma")
    show.add_argument("--json", action="store_true", help="print the JSON the API serves")
    show.set_defaults(func=cmd_show)
    cancel = cmds.add_parser("cancel", help="cancel every unfinished job of a study")
    cancel.add_argument("study_id", type=int, help="the study's id")
    cancel.add_argument("--user", default=DEFAULT_USER, help="recorded as who cancelled (locally)")
    add_json(cancel)
    cancel.set_defaults(func=cmd_cancel)
    export = cmds.add_parser("export", help="write the comparison as CSV or JSON")
    export.add_argument("study_id", type=int, help="the study's id")
    export.add_argument("--format", choices=("csv", "json"), default="csv", help="file format (default csv)")
    export.add_argument("-o", "--output", type=Path, help="file to write (default: stdout)")
    export.set_defaults(func=cmd_export)
    _register_measured(sub)


def _register_measured(sub: Any) -> None:
    measured = sub.add_parser("measured", help="measured time series (CSV time_s,speed_kmh,torque_nm)")
    cmds = measured.add_subparsers(dest="measured_command", required=True)
    imp = cmds.add_parser("import", help="store a measurement CSV")
    imp.add_argument("file", type=Path, help="CSV with columns time_s,speed_kmh,torque_nm")
    imp.add_argument("--name", help="default: the file name")
    imp.add_argument("--sensor-side", choices=("sprocket", "engine"), default="sprocket", help="where the sensor sat")
    imp.add_argument("--gear-ratio", type=float, help="R_G of thesis eq. 23 (engine-side sensor)")
    imp.add_argument("--efficiency", type=float, help="eta of thesis eq. 23 (engine-side sensor)")
    imp.add_argument("--window", help=WINDOW_HELP + "; print this window's mean")
    imp.add_argument("--user", default=DEFAULT_USER, help="recorded as who imported it")
    imp.set_defaults(func=cmd_measured_import)
    lst = cmds.add_parser("list", help="stored measurements")
    add_json(lst)
    lst.set_defaults(func=cmd_measured_list)


@contextmanager
def _session(prepare: bool = True) -> Iterator[Any]:
    """A session on the configured database; ``prepare`` migrates and seeds it first (as the server does)."""
    from telasto_jobs.interface import make_session_factory

    from telasto.cli.local_backend import prepared_url
    from telasto.config import get_settings

    url = prepared_url() if prepare else get_settings().resolved_database_url
    with make_session_factory(url)() as session:
        yield session


def load_spec_file(path: Path, confirm: bool = False) -> StudySpec:
    """A study file -> StudySpec; CliError naming the file and the field."""
    import yaml
    from pydantic import ValidationError

    from telasto.config import get_settings
    from telasto.safe_docs import DocumentLimitError, load_yaml

    try:
        data = load_yaml(path.read_text(encoding="utf-8"), get_settings().document_limits)
    except OSError as exc:
        raise CliError(f"{path}: cannot read: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        raise CliError(f"{path}: not valid YAML: {exc}") from exc
    except DocumentLimitError as exc:
        raise CliError(f"{path}: refused: {exc.message}") from exc
    if not isinstance(data, dict):
        raise CliError(f"{path}: a study file is a mapping (name, base, speeds_kmh, variants/grid)")
    if confirm:
        data["confirm"] = True
    try:
        return StudySpec.model_validate(data)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "(file)"
        raise CliError(f"{path}: {where}: {first['msg']}") from exc


@contextmanager
def _cli_errors() -> Iterator[None]:
    from telasto.cli.local_backend import _service_errors

    with _service_errors():
        yield


def cmd_run(args: argparse.Namespace) -> int:
    backend = select_backend()
    if args.workers:
        only_local(backend, "--workers")
    spec = load_spec_file(args.file, confirm=args.yes)
    view = backend.create_study(spec, args.file.read_bytes(), args.user)
    out = sys.stderr if args.json else sys.stdout
    print(
        f"study {view['id']} '{spec.name}': {view['progress']['total']} jobs queued ({view['n_variants']} variants x "
        f"{len(spec.speeds_kmh)} speed(s)); page {view['url']}",
        file=out,
        flush=True,
    )
    if args.no_follow:
        if args.json:
            print_json(view)
        return 0
    try:
        with _workers(args.workers):
            state = follow(view["id"], args.poll, backend)
    except KeyboardInterrupt:
        print(f"\nstopped following; the study goes on (telasto study show|cancel {view['id']})", file=sys.stderr)
        return 130
    view = backend.get_study(view["id"])
    if args.json:
        print_json(view)
    else:
        print(table_of(view))
    return 0 if state == "finished" else 1


@contextmanager
def _workers(count: int) -> Iterator[None]:
    """``count`` worker processes (``telasto worker --concurrency 1``) for the duration, then stopped."""
    if count <= 0:
        yield
        return
    import signal
    import subprocess

    from telasto_jobs.interface import worker_environment

    from telasto.config import get_settings

    env = worker_environment(get_settings())
    command = [sys.executable, "-m", "telasto_jobs", "worker", "--concurrency", "1"]
    # separate processes, not threads: each solver gets a core of its own
    procs = [subprocess.Popen(command, env=env) for _ in range(count)]
    try:
        yield
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        for proc in procs:
            try:
                proc.wait(WORKER_STOP_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def follow(study_id: int, poll_s: float, backend: Backend | None = None) -> str:
    """Show the study's progress (a bar on a terminal, a line per change otherwise) until it is finished or
    cancelled; its final state."""
    backend = backend or LocalBackend()
    with ProgressView(f"study {study_id}") as view:
        while True:
            progress = backend.get_study(study_id)["progress"]
            counts = " ".join(f"{k}={v}" for k, v in sorted(progress["counts"].items()))
            done = f"{progress['finished']}/{progress['total']}"
            view.update(progress["fraction"], f"{progress['state']} {done} done ({counts})")
            if progress["state"] in ("finished", "cancelled"):
                return str(progress["state"])
            time.sleep(max(0.2, poll_s))


def table_of(view: dict[str, Any]) -> str:
    """The comparison of a study's JSON view as the terminal table."""
    from telasto.studies.compare import Comparison, Row, format_table

    data = dict(view["comparison"])
    data["rows"] = [Row(**row) for row in data["rows"]]
    return format_table(Comparison(**data))


def _table(study_id: int, k: float) -> str:
    return table_of(LocalBackend().get_study(study_id, k))


def cmd_list(args: argparse.Namespace) -> int:
    page = select_backend().list_studies(max(1, args.limit))
    if args.json:
        print_json(page)
        return 0
    for study in page["items"]:
        progress = study["progress"]
        print(
            f"{study['id']:>5} {study['name']:<30} {study['base_assembly']}@{study['base_revision']:<4} "
            f"{progress['state']:<9} {progress['finished']}/{progress['total']} jobs"
        )
    total = page["total"]
    print(f"{total} stud{'y' if total == 1 else 'ies'}")
    return 0


def cmd_show(args: argparse.Namespace) -> int:
    view = select_backend().get_study(args.study_id, args.k)
    if args.json:
        print_json(view)
        return 0
    p = view["progress"]
    print(
        f"study {view['id']} '{view['name']}' on {view['base_assembly']} r{view['base_revision']}: "
        f"{p['state']}, {p['finished']}/{p['total']} jobs done"
    )
    print(table_of(view))
    return 0


def cmd_cancel(args: argparse.Namespace) -> int:
    view = select_backend().cancel_study(args.study_id, args.user)
    if args.json:
        print_json(view)
        return 0
    print(f"study {args.study_id} cancelled: {view['progress']['counts']}")
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    text = select_backend().comparison_text(args.study_id, args.format)
    if args.format == "json":
        text = json.dumps(json.loads(text), indent=2) + "\n"
    if args.output is None:
        sys.stdout.write(text)
    else:
        args.output.write_text(text, encoding="utf-8")
        print(f"wrote {args.output}")
    return 0


def cmd_measured_import(args: argparse.Namespace) -> int:
    from telasto.studies import measurement_service as ms
    from telasto.studies.measured import window_mean

    try:
        text = args.file.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise CliError(f"{args.file}: cannot read: {exc}") from exc
    request = ms.ImportRequest(
        name=args.name or args.file.stem,
        csv_text=text,
        sensor_side=args.sensor_side,
        gear_ratio=args.gear_ratio,
        efficiency=args.efficiency,
    )
    with _session() as session, _cli_errors():
        try:
            row = ms.import_measurement(session, request, args.user)
        except ValueError as exc:
            raise CliError(f"{args.file}: {exc}") from exc
        point = window_mean(ms.load_series(row), parse_window(args.window))
    print(
        f"measurement {row.id} '{row.name}': {row.n_samples} samples, {row.t_start_s:g}..{row.t_end_s:g} s, "
        f"sensor {row.sensor_side}"
    )
    print(
        f"mean over {point.window_s[0]:g}..{point.window_s[1]:g} s: {point.mean_speed_kmh:.2f} km/h, "
        f"{point.mean_torque_nm:.4f} Nm at the sprocket"
    )
    return 0


def cmd_measured_list(args: argparse.Namespace) -> int:
    from telasto.api.schemas_studies import MeasurementList
    from telasto.studies import measurement_service as ms

    with _session() as session:
        rows, total = ms.list_measurements(session, limit=500)
        if args.json:
            items = [ms.public_measurement(row) for row in rows]
            print_json(MeasurementList.model_validate({"items": items, "total": total}).model_dump(mode="json"))
            return 0
        for row in rows:
            print(
                f"{row.id:>5} {row.name:<40} {row.n_samples:>8} samples {row.sensor_side:<8} {row.created_at:%Y-%m-%d}"
            )
    print(f"{total} measurement(s)")
    return 0
