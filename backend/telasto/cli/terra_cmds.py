"""``telasto terra ...``: track performance, slip curve, soil library, Adams file import, Attachment 1 audit.

Cases are JSON in SI with the units in the key names (`telasto.terra.models.TrackCase`), read from stdin or
``--case FILE``. User errors raise `telasto.cli.errors.CliError`.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path
from typing import Any, NoReturn

from pydantic import BaseModel, ValidationError

from telasto.cli.errors import CliError
from telasto.safe_docs import DocumentLimitError, load_json
from telasto.terra.models import CurveCase, TrackCase, describe_validation_error
from telasto.terra.soil import TerraInputError


def _fail(message: str) -> NoReturn:
    raise CliError(message)


def _read_case_json(case_path: str | None) -> dict[str, Any]:
    """The case object from ``--case FILE`` or stdin; CliError on unreadable or non-object JSON."""
    source = case_path or "stdin"
    try:
        text = Path(case_path).read_text(encoding="utf-8") if case_path else sys.stdin.read()
    except OSError as exc:
        _fail(f"--case: cannot read {case_path}: {exc.strerror}")
    try:
        data = load_json(text)
    except json.JSONDecodeError as exc:
        _fail(f"{source}: invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}")
    except DocumentLimitError as exc:
        _fail(f"{source}: refused: {exc.message}")
    if not isinstance(data, dict):
        _fail(f"{source}: the case must be a JSON object, not {type(data).__name__}")
    return data


def _validated(model: type[TrackCase], data: dict[str, Any]) -> TrackCase:
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        _fail(describe_validation_error(exc))


def _print(result: BaseModel | dict[str, Any] | list[Any], as_json: bool) -> None:
    payload = result.model_dump() if isinstance(result, BaseModel) else result
    if as_json:
        print(json.dumps(payload, indent=2, allow_nan=False))
        return
    rows = payload.items() if isinstance(payload, dict) else enumerate(payload)
    for key, value in rows:
        if value is None or value == []:
            continue  # an output that does not apply to this case (e.g. no grousers given)
        if isinstance(value, list):
            value = "; ".join(str(item) for item in value)
        print(f"{key:34s} {value:.6g}" if isinstance(value, float) else f"{key:34s} {value}")


def _track(args: argparse.Namespace) -> int:
    from telasto.terra.performance import track_performance

    case = _validated(TrackCase, _read_case_json(args.case))
    try:
        _print(track_performance(case), args.json)
    except TerraInputError as exc:
        _fail(str(exc))
    return 0


def _curve(args: argparse.Namespace) -> int:
    from telasto.terra.performance import slip_curve

    data = _read_case_json(args.case)
    if args.points is not None:
        data["slip_points"] = args.points
    case = _validated(CurveCase, data)
    try:
        curve = slip_curve(case)  # type: ignore[arg-type]
    except TerraInputError as exc:
        _fail(str(exc))
    if args.json:
        _print(curve, True)
        return 0
    print(f"{'slip':>6s} {'tractive_effort_n':>18s} {'drawbar_pull_n':>15s}")
    for slip, effort, pull in zip(curve.slip, curve.tractive_effort_n, curve.drawbar_pull_n, strict=True):
        print(f"{slip:6.3f} {effort:18.2f} {pull:15.2f}")
    return 0


def _soils(args: argparse.Namespace) -> int:
    from telasto.terra.soils import get_soil, load_library

    if args.name:
        try:
            _print(get_soil(args.name).public(), True)
        except TerraInputError as exc:
            _fail(str(exc))
        return 0
    entries = [entry.public() for entry in load_library().values()]
    if args.json:
        _print(entries, True)
        return 0
    for entry in entries:
        state = "usable" if entry["usable"] else f"missing {', '.join(entry['missing'])}"  # type: ignore[arg-type]
        print(f"{entry['name']:22s} {entry['title']:24s} verified={entry['verified']!s:5s} {state}")
    return 0


def _import(args: argparse.Namespace) -> int:
    from telasto.terra.adams_files import import_adams_file
    from telasto.terra.teim_orbit import TeimOrbitError

    try:
        text = Path(args.file).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        _fail(f"{args.file}: cannot read: {exc}")
    try:
        _print(import_adams_file(text), True)
    except TeimOrbitError as exc:
        _fail(f"{args.file}: {exc}")
    return 0


def _attachment1(args: argparse.Namespace) -> int:
    from telasto.terra.attachment1 import audit_attachment1

    lines = audit_attachment1()
    if args.json:
        _print([asdict(line) for line in lines], True)
        return 0
    for line in lines:
        printed = "-" if line.printed_value is None else f"{line.printed_value:.6g}"
        print(
            f"{line.quantity:8s} printed {printed:>10s}  correct {line.correct_value:12.6g} {line.unit:4s} "
            f"{line.finding}"
        )
    return 0


def _add_case_command(terra_sub: Any, name: str, help_text: str) -> argparse.ArgumentParser:
    parser: argparse.ArgumentParser = terra_sub.add_parser(name, help=help_text)
    parser.add_argument("--case", metavar="FILE", help="JSON case file (default: read the case from stdin)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    return parser


def register(sub: Any) -> None:  # sub: argparse._SubParsersAction
    """Add ``telasto terra`` and its sub-commands."""
    terra = sub.add_parser("terra", help="terramechanics: track tractive performance on snow")
    terra_sub = terra.add_subparsers(dest="terra_command", required=True)
    _add_case_command(terra_sub, "track", "tractive performance of one track at one slip").set_defaults(func=_track)
    curve = _add_case_command(terra_sub, "curve", "tractive effort and drawbar pull over slip 0-100 %")
    curve.add_argument("--points", type=int, help="number of slips from 0 to 1 (default 21)")
    curve.set_defaults(func=_curve)
    soils = terra_sub.add_parser("soils", help="list the soil library, or show one soil")
    soils.add_argument("name", nargs="?", help="a soil name: print its entry as JSON")
    soils.add_argument("--json", action="store_true", help="print the list as JSON")
    soils.set_defaults(func=_soils)
    importer = terra_sub.add_parser("import", help="parse an Adams .spf / .rdf file to SI JSON")
    importer.add_argument("file", help="path of the .spf or .rdf file")
    importer.set_defaults(func=_import)
    audit = terra_sub.add_parser("attachment1", help="thesis Attachment 1 recomputed and audited")
    audit.add_argument("--json", action="store_true", help="print JSON instead of a table")
    audit.set_defaults(func=_attachment1)
