"""``telasto backup FILE`` and ``telasto restore FILE``: the whole database in one portable file.

The same file restores into SQLite (embedded mode) or PostgreSQL (team mode), whichever wrote it; the format
and its guarantees are described in ``telasto.db.backup`` and docs/jobs.md ("Backup and restore").
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from telasto.cli.errors import CliError
from telasto.config import get_settings


def register(sub: Any) -> None:
    backup = sub.add_parser("backup", help="write the design library, jobs, results and studies to one file")
    backup.add_argument("file", type=Path, help="the backup file to write (a .zip)")
    backup.add_argument("--database-url", help="the database to read (default: the server's settings)")
    backup.add_argument("--force", action="store_true", help="replace FILE if it exists")
    backup.set_defaults(func=cmd_backup)
    restore = sub.add_parser("restore", help="load a backup file into an empty database")
    restore.add_argument("file", type=Path, help="a file written by `telasto backup`")
    restore.add_argument("--database-url", help="the empty database to fill (default: the server's settings)")
    restore.set_defaults(func=cmd_restore)


def _url(args: argparse.Namespace) -> str:
    return str(args.database_url or get_settings().resolved_database_url)


def cmd_backup(args: argparse.Namespace) -> int:
    from telasto.db.backup import BackupError, backup

    target: Path = args.file
    if target.exists() and not args.force:
        raise CliError(f"file: {target} exists; choose another name or pass --force")
    if not target.parent.is_dir():
        raise CliError(f"file: folder {target.parent} does not exist")
    try:
        manifest = backup(_url(args), target)
    except BackupError as exc:
        raise CliError(str(exc)) from exc
    rows = sum(entry["rows"] for entry in manifest["tables"])
    print(f"{target}: {rows} rows of {len(manifest['tables'])} tables, schema {manifest['schema_revision']}")
    return 0


def cmd_restore(args: argparse.Namespace) -> int:
    from telasto.db.backup import BackupError, restore

    if not args.file.is_file():
        raise CliError(f"file: {args.file} does not exist")
    try:
        manifest = restore(_url(args), args.file)
    except BackupError as exc:
        raise CliError(str(exc)) from exc
    rows = sum(entry["rows"] for entry in manifest["tables"])
    print(f"restored {rows} rows from {args.file} (made {manifest['created_at']} on {manifest['source_database']})")
    return 0
