"""Issue 20, item 3: ``telasto backup`` / ``telasto restore`` between SQLite and PostgreSQL.

A seeded embedded database with finished jobs (results), a user and a token is backed up, restored into an
empty private PostgreSQL database, backed up from there and restored into an empty SQLite file: every row of
every table is identical at each step (revisions with their content hashes, job results byte for byte). A
restore refuses a non-empty database and a damaged file without changing anything.
"""

from __future__ import annotations

import hashlib
import zipfile
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pytest
from jobs.fake_runner import run as fake_run
from jobs.rigs import fake_resolver
from sqlalchemy import Engine, create_engine, select
from sqlalchemy.orm import Session
from telasto.auth import service as auth_service
from telasto.cli import main
from telasto.config import Settings
from telasto.db.backup import tables
from telasto.db.models_jobs import JobResult
from telasto.db.models_library import DesignRevision
from telasto.db.session import make_engine, session_factory, upgrade_database
from telasto_jobs import interface
from telasto_jobs.db import make_session_factory
from telasto_jobs.queue import make_queue
from telasto_jobs.schemas import JobCreate
from telasto_jobs.worker import WorkerConfig, execute_job

from .servers import PrivatePostgres

FAST = WorkerConfig(lease_s=5.0, heartbeat_s=0.1, publish_interval_s=0.0)


def instant(value: Any) -> Any:
    """SQLite reads a zoned column back without its zone (UTC), PostgreSQL with it: compare the instants."""
    if isinstance(value, datetime):
        return value.astimezone(UTC) if value.tzinfo else value.replace(tzinfo=UTC)
    return value


def every_row(url: str) -> dict[str, list[dict[str, Any]]]:
    """All rows of all tables, in primary-key order, as the column types read them (datetimes as instants)."""
    engine = make_engine(url)
    try:
        with engine.connect() as connection:
            return {
                table.name: [
                    {k: instant(v) for k, v in row.items()}
                    for row in connection.execute(select(table).order_by(*table.primary_key.columns)).mappings()
                ]
                for table in tables()
            }
    finally:
        engine.dispose()


def fill_source(url: str, storage: Path) -> None:
    """The seed library, two finished jobs with results, a user and a token."""
    from telasto.library.seed import ensure_seeded

    upgrade_database(url)
    engine = make_engine(url)
    ensure_seeded(engine)
    engine.dispose()
    sessions = make_session_factory(url)
    queue = make_queue(Settings(storage_dir=storage))
    for speed in (15.0, 25.0):
        with sessions() as session:
            request = JobCreate(assembly="sled", speed_kmh=speed, end_time_s=0.3, reuse=False)
            job_id = interface.submit(session, request, "tester", queue=queue, resolver=fake_resolver).id
        assert execute_job(job_id, sessions, runner=fake_run, config=FAST) == "succeeded"
    with sessions() as session:
        auth_service.add_user(session, "backup-user")
        auth_service.create_token(session, "backup-user", "dashboard")


def new_postgres_database(server: PrivatePostgres, name: str) -> str:
    admin = create_engine(server.url, isolation_level="AUTOCOMMIT")
    with admin.connect() as connection:
        connection.exec_driver_sql(f'CREATE DATABASE "{name}"')
    admin.dispose()
    return server.url.rsplit("/", 1)[0] + f"/{name}"


def cli(*args: str) -> int:
    return main(list(args))


def digests(url: str) -> tuple[dict[tuple[str, int], str], dict[int, str]]:
    engine: Engine = make_engine(url)
    try:
        with session_factory(engine)() as session:
            return _digests(session)
    finally:
        engine.dispose()


def _digests(session: Session) -> tuple[dict[tuple[str, int], str], dict[int, str]]:
    rows = session.execute(select(DesignRevision)).scalars()
    revisions = {(str(r.item_id), r.revision): r.content_hash for r in rows}
    results = {
        r.job_id: hashlib.sha256(r.series_parquet + r.poses_parquet).hexdigest()
        for r in session.execute(select(JobResult)).scalars()
    }
    return revisions, results


def test_backup_and_restore_across_sqlite_and_postgres(
    tmp_path: Path, private_postgres: PrivatePostgres, capsys: pytest.CaptureFixture[str]
) -> None:
    source = f"sqlite:///{tmp_path / 'source.db'}"
    fill_source(source, tmp_path)
    original = every_row(source)
    assert len(original["design_revisions"]) > 10 and len(original["job_results"]) == 2

    assert cli("backup", str(tmp_path / "one.zip"), "--database-url", source) == 0
    restored_pg = new_postgres_database(private_postgres, "restored")
    assert cli("restore", str(tmp_path / "one.zip"), "--database-url", restored_pg) == 0
    assert every_row(restored_pg) == original
    assert digests(restored_pg) == digests(source)

    assert cli("backup", str(tmp_path / "two.zip"), "--database-url", restored_pg) == 0
    back_in_sqlite = f"sqlite:///{tmp_path / 'again.db'}"
    assert cli("restore", str(tmp_path / "two.zip"), "--database-url", back_in_sqlite) == 0
    assert every_row(back_in_sqlite) == original

    sessions = make_session_factory(restored_pg)  # new rows continue after the restored ids
    with sessions() as session:
        request = JobCreate(assembly="sled", speed_kmh=30.0, end_time_s=0.3, reuse=False)
        queue = make_queue(Settings(storage_dir=tmp_path))
        new_id = interface.submit(session, request, "tester", queue=queue, resolver=fake_resolver).id
    assert new_id == max(row["id"] for row in original["jobs"]) + 1


def test_restore_refuses_a_database_that_is_not_empty_and_a_damaged_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    source = f"sqlite:///{tmp_path / 'source.db'}"
    fill_source(source, tmp_path)
    backup_file = tmp_path / "library.zip"
    assert cli("backup", str(backup_file), "--database-url", source) == 0
    assert cli("backup", str(backup_file), "--database-url", source) == 2  # never overwritten by accident
    assert "exists" in capsys.readouterr().err

    before = every_row(source)
    assert cli("restore", str(backup_file), "--database-url", source) == 2
    assert "restore needs an empty database: table" in capsys.readouterr().err
    assert every_row(source) == before

    damaged = tmp_path / "damaged.zip"
    with zipfile.ZipFile(backup_file) as good, zipfile.ZipFile(damaged, "w") as bad:
        for item in good.infolist():
            data = good.read(item)
            bad.writestr(item, data.replace(b'"tester"', b'"intruder"') if "jobs.jsonl" in item.filename else data)
    target = tmp_path / "target.db"
    assert cli("restore", str(damaged), "--database-url", f"sqlite:///{target}") == 2
    assert "does not match its checksum" in capsys.readouterr().err
    assert not target.exists()  # checked before anything is written
