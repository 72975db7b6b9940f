"""One syntax for the options several commands share: speed lists, time windows, ``--json``.

Speeds: ``--speed-kmh 25`` or ``--speed-kmh 10,25,50`` (km/h). Windows: ``--window A,B`` (s).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from telasto.cli.errors import CliError

SPEED_HELP = "track speed in km/h, or a comma list for one run per speed: 10,25,50"
WINDOW_HELP = "averaging window A,B in s (e.g. 6,9)"
JSON_HELP = "print JSON (the API's shape) instead of text"


def parse_speeds(text: str, option: str = "--speed-kmh") -> list[float]:
    """``'25'`` or ``'10,25,50'`` -> finite speeds in km/h; CliError naming the option otherwise."""
    try:
        speeds = [float(part) for part in text.split(",") if part.strip()]
    except ValueError as exc:
        raise CliError(f"{option}: expected numbers like 25 or 10,25,50, got {text!r}") from exc
    if not speeds or any(not math.isfinite(v) for v in speeds):
        raise CliError(f"{option}: expected finite numbers, got {text!r}")
    return speeds


def parse_window(text: str | None, option: str = "--window") -> tuple[float, float] | None:
    """``'A,B'`` -> (A, B) in s, or None when not given; CliError naming the option otherwise."""
    if text is None:
        return None
    parts = text.split(",")
    try:
        start, end = (float(parts[0]), float(parts[1])) if len(parts) == 2 else (math.nan, math.nan)
    except ValueError:
        start = end = math.nan
    if not (math.isfinite(start) and math.isfinite(end)):
        raise CliError(f"{option}: expected A,B in seconds, got {text!r}")
    return (start, end)


def add_json(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help=JSON_HELP)


def print_json(data: Any) -> None:
    json.dump(data, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")
