"""Backup and restore of a whole telasto database in one portable file (SQLite <-> PostgreSQL alike).

The file is a zip: ``manifest.json`` (format, schema revision, telasto version, and per table its row count
and the sha256 of its data) and ``tables/<name>.jsonl``, one JSON object per row in primary-key order. Values
are written by the column types, so they come back exactly: floats as JSON numbers (shortest round-trip repr),
bytes (Parquet results, measured series) as base64, datetimes as ISO 8601, JSON columns as JSON. Every table
of the schema is included: the design library (items, revisions with their content hashes, references),
jobs with their events and results, studies, measurements, projects, users and token hashes (so a backup is
as secret as the database).

A backup reads one snapshot (a repeatable-read transaction on PostgreSQL, one read transaction on SQLite), so
it may run beside a working server. A restore goes into an empty database only: it checks every table file
against the manifest first, migrates the target to the backup's revision, inserts everything in one
transaction (nothing is left half-written when it fails), then migrates to the newest revision.
"""

from __future__ import annotations

import base64
import hashlib
import json
import os
import tempfile
import zipfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import IO, Any

from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from sqlalchemy import Connection, Engine, LargeBinary, Table, delete, func, select, text
from sqlalchemy.types import JSON, DateTime, TypeDecorator

from telasto import __version__
from telasto.db.models import Base
from telasto.db.session import alembic_config, make_engine, upgrade_database

FORMAT = "telasto-backup"
FORMAT_VERSION = 1
BATCH_ROWS = 500
# Rows every migrated database starts with (migration 0004): a restore replaces them by the backup's.
FIXED_ROWS = {"projects": (1, 2)}


class BackupError(Exception):
    """A backup or restore that cannot be done; the message names the file, table or revision."""


@dataclass(frozen=True)
class TableSummary:
    name: str
    rows: int
    sha256: str


def tables() -> list[Table]:
    """Every table of the schema, parents before children."""
    return list(Base.metadata.sorted_tables)


def _kind(column: Any) -> str:
    column_type = column.type.impl if isinstance(column.type, TypeDecorator) else column.type
    if isinstance(column_type, LargeBinary):
        return "bytes"
    if isinstance(column_type, DateTime):
        return "utc" if column_type.timezone else "datetime"
    return "json" if isinstance(column_type, JSON) else "plain"


def _encode(kind: str, value: Any) -> Any:
    if value is None or kind in ("plain", "json"):
        return value
    if kind == "bytes":
        return base64.b64encode(bytes(value)).decode("ascii")
    if kind == "utc":  # SQLite hands these back without a zone: they are UTC (written with +00:00, never local)
        value = value.astimezone(UTC) if value.tzinfo else value.replace(tzinfo=UTC)
    return value.isoformat()


def _decode(kind: str, value: Any) -> Any:
    if value is None or kind in ("plain", "json"):
        return value
    if kind == "bytes":
        return base64.b64decode(value)
    return datetime.fromisoformat(value)


def current_revision(connection: Connection) -> str | None:
    return MigrationContext.configure(connection).get_current_revision()


@contextmanager
def _snapshot(engine: Engine) -> Iterator[Connection]:
    """One consistent read of every table."""
    with engine.connect() as connection:
        if engine.dialect.name == "postgresql":
            connection = connection.execution_options(isolation_level="REPEATABLE READ")
            connection.begin()
        else:
            connection.exec_driver_sql("BEGIN")  # pysqlite opens no transaction for reads by itself
        try:
            yield connection
        finally:
            connection.rollback()


def _write_table(connection: Connection, table: Table, archive: zipfile.ZipFile) -> TableSummary:
    kinds = {column.name: _kind(column) for column in table.columns}
    digest, rows = hashlib.sha256(), 0
    order = list(table.primary_key.columns) or list(table.columns)
    with archive.open(f"tables/{table.name}.jsonl", "w") as handle:
        for row in connection.execute(select(table).order_by(*order)).mappings():
            line = (
                json.dumps(
                    {name: _encode(kinds[name], value) for name, value in row.items()},
                    allow_nan=False,
                    separators=(",", ":"),
                ).encode()
                + b"\n"
            )
            handle.write(line)
            digest.update(line)
            rows += 1
    return TableSummary(table.name, rows, digest.hexdigest())


def backup(url: str, path: Path) -> dict[str, Any]:
    """Write the database at ``url`` to ``path`` (through a temporary file: a failed backup leaves none)."""
    engine = make_engine(url)
    fd, tmp_name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as raw, zipfile.ZipFile(raw, "w", zipfile.ZIP_DEFLATED) as archive:
            with _snapshot(engine) as connection:
                revision = current_revision(connection)
                if revision is None:
                    raise BackupError(f"database {engine.url.render_as_string()}: not a telasto database")
                summaries = [_write_table(connection, table, archive) for table in tables()]
            manifest = _manifest(revision, engine.dialect.name, summaries)
            archive.writestr("manifest.json", json.dumps(manifest, indent=2))
        os.replace(tmp_name, path)
    except BaseException:
        Path(tmp_name).unlink(missing_ok=True)
        raise
    finally:
        engine.dispose()
    return manifest


def _manifest(revision: str, dialect: str, summaries: list[TableSummary]) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "schema_revision": revision,
        "telasto_version": __version__,
        "source_database": dialect,
        "created_at": datetime.now(UTC).isoformat(),
        "tables": [{"name": s.name, "rows": s.rows, "sha256": s.sha256} for s in summaries],
    }


def read_manifest(archive: zipfile.ZipFile, name: str) -> dict[str, Any]:
    """The manifest, checked: the format, a schema revision this telasto knows, and every table's data."""
    try:
        manifest: dict[str, Any] = json.loads(archive.read("manifest.json"))
    except (KeyError, ValueError) as exc:
        raise BackupError(f"{name}: not a telasto backup (no readable manifest.json)") from exc
    if manifest.get("format") != FORMAT or manifest.get("format_version") != FORMAT_VERSION:
        raise BackupError(
            f"{name}: format {manifest.get('format')!r} v{manifest.get('format_version')}, "
            f"this telasto reads {FORMAT} v{FORMAT_VERSION}"
        )
    known = {script.revision for script in ScriptDirectory.from_config(alembic_config("sqlite://")).walk_revisions()}
    if manifest.get("schema_revision") not in known:
        raise BackupError(
            f"{name}: schema revision {manifest.get('schema_revision')!r} is unknown to telasto "
            f"{__version__} (a newer telasto made it)"
        )
    expected = {table.name for table in tables()}
    for entry in manifest["tables"]:
        if entry["name"] not in expected:
            raise BackupError(f"{name}: table {entry['name']!r} is not part of the schema")
        if hashlib.sha256(archive.read(f"tables/{entry['name']}.jsonl")).hexdigest() != entry["sha256"]:
            raise BackupError(f"{name}: tables/{entry['name']}.jsonl does not match its checksum (damaged file)")
    return manifest


def _check_empty(connection: Connection) -> None:
    for table in tables():
        query = select(func.count()).select_from(table)
        fixed = FIXED_ROWS.get(table.name)
        if fixed:
            query = query.where(table.c.id.not_in(fixed))
        count = connection.execute(query).scalar_one()
        if count:
            raise BackupError(f"restore needs an empty database: table {table.name} has {count} row(s)")


def _read_rows(handle: IO[bytes], table: Table) -> Iterator[list[dict[str, Any]]]:
    kinds = {column.name: _kind(column) for column in table.columns}
    batch: list[dict[str, Any]] = []
    for line in handle:
        row = json.loads(line)
        batch.append({name: _decode(kinds[name], value) for name, value in row.items()})
        if len(batch) >= BATCH_ROWS:
            yield batch
            batch = []
    if batch:
        yield batch


def _load_tables(connection: Connection, archive: zipfile.ZipFile, manifest: dict[str, Any]) -> None:
    present = {entry["name"] for entry in manifest["tables"]}
    for table in tables():
        if table.name in FIXED_ROWS:
            connection.execute(delete(table).where(table.c.id.in_(FIXED_ROWS[table.name])))
        if table.name not in present:
            continue
        with archive.open(f"tables/{table.name}.jsonl") as handle:
            for batch in _read_rows(handle, table):
                connection.execute(table.insert(), batch)
    if connection.dialect.name == "postgresql":
        _reset_sequences(connection)


def _reset_sequences(connection: Connection) -> None:
    """New rows after a restore get ids after the restored ones (PostgreSQL keeps its counters apart)."""
    for table in tables():
        key = list(table.primary_key.columns)
        if len(key) != 1 or key[0].type.python_type is not int:
            continue
        column = key[0].name
        sequence = connection.execute(
            text("SELECT pg_get_serial_sequence(:table, :column)"), {"table": table.name, "column": column}
        ).scalar()
        if sequence:
            highest = connection.execute(select(func.max(key[0]))).scalar()
            connection.execute(text("SELECT setval(:seq, :next, false)"), {"seq": sequence, "next": (highest or 0) + 1})


def restore(url: str, path: Path) -> dict[str, Any]:
    """Load the backup at ``path`` into the empty database at ``url``; returns the backup's manifest."""
    try:
        archive = zipfile.ZipFile(path)
    except (OSError, zipfile.BadZipFile) as exc:
        raise BackupError(f"{path}: cannot be read as a telasto backup ({exc})") from exc
    with archive:
        manifest = read_manifest(archive, str(path))
        engine = make_engine(url)
        try:
            _migrate_to(engine, manifest["schema_revision"])
            with engine.begin() as connection:  # everything or nothing
                _check_empty(connection)
                _load_tables(connection, archive, manifest)
            upgrade_database(engine)
        finally:
            engine.dispose()
    return manifest


def _migrate_to(engine: Engine, revision: str) -> None:
    with engine.connect() as connection:
        current = current_revision(connection)
    if current not in (None, revision):
        raise BackupError(
            f"restore needs an empty database at schema revision {revision} (or none): this one is at {current}"
        )
    upgrade_database(engine, revision)
