"""The ``telasto`` command line. Each sub-module registers its own sub-commands.

The client commands (``run``, ``jobs``, ``cancel``, ``study``, ``list``, ``import``, ``export``) work through
a backend, local or a server's API (``telasto.cli.backends.select_backend``). Exit status: 0 success,
1 a run that did not succeed, 2 a user error (``telasto: error: ...``), 130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from telasto import __version__
from telasto.cli import (
    auth_cmds,
    backup_cmds,
    jobs_cmds,
    library_cmds,
    login_cmds,
    predict_cmds,
    sim_cmds,
    study_cmds,
    terra_cmds,
)
from telasto.cli.errors import CliError

COMMAND_MODULES = (
    library_cmds,
    terra_cmds,
    sim_cmds,
    predict_cmds,
    jobs_cmds,
    study_cmds,
    auth_cmds,
    login_cmds,
    backup_cmds,
)
__all__ = ["CliError", "build_parser", "main"]
INTERRUPTED = 130  # 128 + SIGINT, as shells report a Ctrl-C


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="telasto", description="snowmobile track design workbench")
    parser.add_argument("--version", action="version", version=f"telasto {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in COMMAND_MODULES:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    from telasto.client.api import ApiError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        result = args.func(args)
    except (CliError, ApiError) as exc:
        print(f"telasto: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\ntelasto: interrupted", file=sys.stderr)
        return INTERRUPTED
    return int(result or 0)
