"""Issue 20, item 2: a result that cannot be written, and a crash between writing the result and marking the job.

The worker writes the final state, the result bytes and the final event in one transaction
(``repository.finish``). So a refused result (disk full) fails the job with the reason and stores nothing
else of it, and a worker that dies inside that transaction leaves the job running, without a result, until its
lease runs out and another attempt finishes it: no loss, no duplicate. Shown on SQLite and on a private
PostgreSQL, in-process (a database trigger refusing the write, a crash raised inside the transaction), with a
really full file system (a tmpfs tablespace), and with a worker process SIGKILLed mid-transaction.
"""

from __future__ import annotations

import errno
import os
import shutil
import signal
import subprocess
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from jobs.fake_runner import run as fake_run
from jobs.rigs import fake_resolver
from jobs.topology import Topology
from sqlalchemy import create_engine, event, update
from sqlalchemy.orm import Session, sessionmaker
from telasto.config import Settings
from telasto.db.models_jobs import Job, JobResult
from telasto.db.session import upgrade_database
from telasto_jobs import interface
from telasto_jobs.db import make_session_factory, utcnow
from telasto_jobs.queue import JobQueue, make_queue
from telasto_jobs.reaper import reap_expired
from telasto_jobs.schemas import JobCreate
from telasto_jobs.storage import LocalResultStore, ResultKind, load_result
from telasto_jobs.worker import WorkerConfig, execute_job

from .checks import assert_each_ended_once, wait_until
from .servers import PrivatePostgres, PrivateRedis

FAST = WorkerConfig(lease_s=5.0, heartbeat_s=0.1, publish_interval_s=0.0)
REFUSE_PG = (
    """CREATE FUNCTION refuse_results() RETURNS trigger LANGUAGE plpgsql AS $$ BEGIN
      RAISE EXCEPTION 'could not extend file: No space left on device (simulated)' USING ERRCODE = 'disk_full';
    END $$""",
    "CREATE TRIGGER refuse_results BEFORE INSERT ON job_results FOR EACH ROW EXECUTE FUNCTION refuse_results()",
)
ALLOW_PG = ("DROP TRIGGER refuse_results ON job_results", "DROP FUNCTION refuse_results()")
REFUSE_SQLITE = (
    """CREATE TRIGGER refuse_results BEFORE INSERT ON job_results
    BEGIN SELECT RAISE(ABORT, 'database or disk is full (simulated)'); END""",
)
ALLOW_SQLITE = ("DROP TRIGGER refuse_results",)


class Crash(BaseException):
    """Stands for the process dying: nothing in the worker catches it."""


@pytest.fixture(params=["sqlite", "postgres"])
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    if request.param == "postgres":
        server: PrivatePostgres = request.getfixturevalue("private_postgres")
        return server.url
    url = f"sqlite:///{tmp_path / 'telasto.db'}"
    upgrade_database(url)
    return url


@pytest.fixture
def sessions(database_url: str) -> sessionmaker[Session]:
    return make_session_factory(database_url)


@pytest.fixture
def queue(tmp_path: Path) -> JobQueue:
    return make_queue(Settings(storage_dir=tmp_path))  # an embedded queue file: messages are not consumed here


def submit(sessions: sessionmaker[Session], queue: JobQueue) -> int:
    request = JobCreate(assembly="sled", speed_kmh=20.0, end_time_s=0.3, reuse=False)
    with sessions() as session:
        return interface.submit(session, request, "tester", queue=queue, resolver=fake_resolver).id


def run(sessions: sessionmaker[Session], job_id: int) -> str | None:
    return execute_job(job_id, sessions, runner=fake_run, config=FAST)


def job_row(sessions: sessionmaker[Session], job_id: int) -> Job:
    with sessions() as session:
        return interface.get(session, job_id)


def execute_sql(sessions: sessionmaker[Session], *statements: str) -> None:
    with sessions() as session:
        for statement in statements:
            session.connection().exec_driver_sql(statement)
        session.commit()


def refuse_results(sessions: sessionmaker[Session], database_url: str) -> Callable[[], None]:
    """Make the database refuse every result row (a trigger); returns the undo."""
    refuse, allow = (REFUSE_SQLITE, ALLOW_SQLITE) if database_url.startswith("sqlite") else (REFUSE_PG, ALLOW_PG)
    execute_sql(sessions, *refuse)
    return lambda: execute_sql(sessions, *allow)


def assert_failed_for_storage(sessions: sessionmaker[Session], job_id: int, reason: str) -> None:
    failed = job_row(sessions, job_id)
    assert failed.state == "failed" and failed.error is not None, failed.error
    assert failed.error.startswith("result could not be stored (succeeded run)") and reason in failed.error
    assert failed.summary is not None and failed.summary["sim_time_s"] == pytest.approx(0.3)  # the run is known
    assert_each_ended_once(sessions, [job_id], state="failed")  # and no result row, one final event


def test_a_refused_result_fails_the_job_with_the_reason(
    sessions: sessionmaker[Session], queue: JobQueue, database_url: str
) -> None:
    undo = refuse_results(sessions, database_url)
    try:
        job_id = submit(sessions, queue)
        assert run(sessions, job_id) == "failed"
    finally:
        undo()
    assert_failed_for_storage(sessions, job_id, "(simulated)")
    after = submit(sessions, queue)  # the database is consistent: the next job stores its result
    assert run(sessions, after) == "succeeded"
    assert_each_ended_once(sessions, [after])


class CrashAfterResult:
    """Armed: a session that has flushed a result row (after marking its job final) dies before its commit."""

    def __init__(self) -> None:
        self.armed = False

    def __call__(self, session: Session, _context: Any) -> None:
        if self.armed and any(isinstance(item, JobResult) for item in session.new):
            raise Crash("worker killed between writing the result and the commit")


@pytest.fixture
def crash() -> Iterator[CrashAfterResult]:
    hook = CrashAfterResult()
    event.listen(Session, "after_flush", hook)
    yield hook
    event.remove(Session, "after_flush", hook)


def test_a_crash_inside_the_final_transaction_loses_and_duplicates_nothing(
    sessions: sessionmaker[Session], queue: JobQueue, crash: CrashAfterResult
) -> None:
    job_id = submit(sessions, queue)
    crash.armed = True
    with pytest.raises(Crash):
        run(sessions, job_id)
    crash.armed = False
    crashed = job_row(sessions, job_id)
    with sessions() as session:
        assert session.get(JobResult, job_id) is None  # the result went with the uncommitted transaction
    assert (crashed.state, crashed.finished_at) == ("running", None)  # and so did the final mark
    recover(sessions, queue, job_id)


def recover(sessions: sessionmaker[Session], queue: JobQueue, job_id: int) -> None:
    """The lease runs out, the reaper requeues the job, another attempt finishes it exactly once."""
    with sessions() as session:
        session.execute(update(Job).where(Job.id == job_id).values(lease_expires_at=utcnow()))
        session.commit()
        assert reap_expired(session, queue).requeued == [job_id]
    assert run(sessions, job_id) == "succeeded"
    assert_each_ended_once(sessions, [job_id])
    assert job_row(sessions, job_id).attempts == 2


class FullStore(LocalResultStore):
    """A results folder whose disk is full."""

    def put(self, job_id: int, kind: ResultKind, data: bytes) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")


def test_a_full_results_folder_still_serves_the_result(
    sessions: sessionmaker[Session], queue: JobQueue, tmp_path: Path
) -> None:
    job_id = submit(sessions, queue)
    assert run(sessions, job_id) == "succeeded"
    with sessions() as session:
        stored = session.get(JobResult, job_id)
        assert stored is not None
        served = load_result(session, FullStore(tmp_path / "results"), job_id, "series")
    assert served == stored.series_parquet


@pytest.fixture
def full_tmpfs() -> Iterator[Path]:
    """A 1 MiB tmpfs owned by postgres, filled up; skipped (with the reason) where mounting is not allowed."""
    where = Path(tempfile.mkdtemp(prefix="telasto-full-"))
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(where)], capture_output=True)
    if done.returncode != 0:
        shutil.rmtree(where, ignore_errors=True)
        pytest.skip(f"cannot mount a small tmpfs here ({done.stderr.decode().strip()}); the trigger test covers it")
    try:
        (where / "space").mkdir()
        shutil.chown(where / "space", "postgres", "postgres")
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], capture_output=True, timeout=30)
        shutil.rmtree(where, ignore_errors=True)


def fill(folder: Path) -> Path:
    filler = folder / "filler"
    with open(filler, "wb") as handle:
        try:
            while True:
                handle.write(b"\0" * 65536)
                handle.flush()
        except OSError as exc:
            assert exc.errno == errno.ENOSPC
    return filler


@pytest.mark.skipif(os.geteuid() != 0, reason="mounting a tmpfs needs root")
def test_a_full_disk_under_the_results_table_fails_the_job(
    private_postgres: PrivatePostgres, full_tmpfs: Path, queue: JobQueue
) -> None:
    sessions = make_session_factory(private_postgres.url)
    execute_sql(sessions, "TRUNCATE job_results")  # an empty file: a new row needs a new page
    autocommit(private_postgres.url, f"CREATE TABLESPACE full_disk LOCATION '{full_tmpfs / 'space'}'")
    execute_sql(sessions, "ALTER TABLE job_results SET TABLESPACE full_disk")
    filler = fill(full_tmpfs)
    try:
        job_id = submit(sessions, queue)
        assert run(sessions, job_id) == "failed"
        assert_failed_for_storage(sessions, job_id, "No space left on device")
        filler.unlink()
        after = submit(sessions, queue)
        assert run(sessions, after) == "succeeded"
        assert_each_ended_once(sessions, [after])
    finally:
        filler.unlink(missing_ok=True)
        execute_sql(sessions, "ALTER TABLE job_results SET TABLESPACE pg_default")
        autocommit(private_postgres.url, "DROP TABLESPACE full_disk")


def autocommit(url: str, statement: str) -> None:
    engine = create_engine(url, isolation_level="AUTOCOMMIT")
    try:
        with engine.connect() as connection:
            connection.exec_driver_sql(statement)
    finally:
        engine.dispose()


def blocked_result_writers(url: str) -> int:
    engine = create_engine(url)
    try:
        with engine.connect() as connection:
            return int(
                connection.exec_driver_sql(
                    "SELECT count(*) FROM pg_stat_activity WHERE wait_event_type = 'Lock'"
                    " AND query LIKE 'INSERT INTO job_results%%'"
                ).scalar_one()
            )
    finally:
        engine.dispose()


def test_a_worker_killed_inside_the_final_transaction(
    private_postgres: PrivatePostgres, private_redis: PrivateRedis, tmp_path: Path
) -> None:
    """A real worker process is held (a table lock) after marking its job and while writing the result, and
    SIGKILLed there: PostgreSQL drops the whole transaction; the next worker runs the job once more."""
    sessions = make_session_factory(private_postgres.url)
    team = Topology(
        database_url=private_postgres.url, queue_url=f"{private_redis.url}?name=kill", storage_dir=tmp_path, lease_s=2.0
    )
    queue = make_queue(Settings(queue_url=team.queue_url))
    holder = create_engine(private_postgres.url).connect()
    try:
        holder.exec_driver_sql("LOCK TABLE job_results IN ACCESS EXCLUSIVE MODE")  # held until rollback
        victim = team.start_worker()
        job_id = submit(sessions, queue)
        wait_until(lambda: blocked_result_writers(private_postgres.url) == 1, 60, "the result write to block")
        assert job_row(sessions, job_id).state == "running"  # its final mark is not visible: not committed
        os.kill(victim.pid, signal.SIGKILL)
        victim.wait(10)
        team.workers.remove(victim)
        holder.rollback()
        wait_until(lambda: blocked_result_writers(private_postgres.url) == 0, 20, "the dead transaction to go")
        with sessions() as session:
            assert session.get(JobResult, job_id) is None and interface.get(session, job_id).state == "running"
        team.start_worker()
        wait_until(lambda: job_row(sessions, job_id).state == "succeeded", 60, "the job to run again")
        assert_each_ended_once(sessions, [job_id])
        assert job_row(sessions, job_id).attempts == 2
    finally:
        holder.close()
        team.close()
