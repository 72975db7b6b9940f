"""The huey adapter: the only module that knows which queue library carries the "run job N" messages.

Embedded mode uses ``SqliteHuey`` on ``<storage_dir>/queue.db`` (no service, survives restarts); team mode
uses ``PriorityRedisHuey`` when ``TELASTO_QUEUE_URL=redis://host:port/db``. An optional ``?name=`` in the URL
picks the queue name (tests use one per run). Both honour priorities (higher first).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any
from urllib.parse import parse_qsl, urlencode, urlsplit, urlunsplit

from huey import Huey, PriorityRedisHuey, SqliteHuey
from huey.consumer import ConsumerStopped
from telasto.config import Settings

DEFAULT_QUEUE_NAME = "telasto"
TASK_NAME = "run_job"
# huey retries the message when the handler raises (e.g. the database was unreachable at claim time).
TASK_RETRIES = 3
TASK_RETRY_DELAY_S = 2


def split_queue_url(url: str) -> tuple[str, str]:
    """``redis://h:p/db?name=q`` -> (``redis://h:p/db``, ``q``); the other query parameters stay."""
    parts = urlsplit(url)
    query = parse_qsl(parts.query)
    names = [value for key, value in query if key == "name"]
    rest = urlencode([(key, value) for key, value in query if key != "name"])
    return urlunsplit(parts._replace(query=rest)), (names[-1] if names else DEFAULT_QUEUE_NAME)


def make_huey(settings: Settings) -> Huey:
    """The huey instance for these settings (no task registered yet)."""
    url = settings.queue_url
    if url is None or url.startswith("sqlite:"):
        path = Path(url.split(":///", 1)[1]) if url else settings.storage_dir / "queue.db"
        path.parent.mkdir(parents=True, exist_ok=True)
        return SqliteHuey(DEFAULT_QUEUE_NAME, filename=str(path), results=False)
    if url.startswith(("redis://", "rediss://", "unix://")):
        redis_url, name = split_queue_url(url)
        return PriorityRedisHuey(name, url=redis_url, results=False)
    raise ValueError(f"TELASTO_QUEUE_URL: unsupported scheme in {url!r}; use redis://host:port/db or leave unset")


JobHandler = Callable[[int], Any]


def _refuse(job_id: int) -> None:
    raise RuntimeError(f"job {job_id}: this process only enqueues; run `telasto worker` to execute jobs")


class JobQueue:
    """Enqueue job ids with a priority; in a worker, also run them through ``handler``."""

    def __init__(self, huey: Huey, handler: JobHandler | None = None) -> None:
        self.huey = huey
        body = handler or _refuse

        def run_job(job_id: int) -> None:
            body(job_id)

        self._task = huey.task(name=TASK_NAME, retries=TASK_RETRIES, retry_delay=TASK_RETRY_DELAY_S)(run_job)

    def enqueue(self, job_id: int, priority: int = 0) -> None:
        self._task(job_id, priority=priority)

    def pending_count(self) -> int:
        return int(self.huey.pending_count())

    def flush(self) -> None:
        """Drop every pending message (tests and benchmarks; jobs stay in the database)."""
        self.huey.flush()

    def consumer(self, concurrency: int) -> Any:
        """A huey consumer running ``concurrency`` jobs at once.

        One job: a worker thread. Several: worker processes, because the simulation's per-step Python callback
        holds the interpreter lock, so threads would take turns instead of running side by side.
        """
        worker_type = "thread" if concurrency == 1 else "process"
        return self.huey.create_consumer(
            workers=concurrency, worker_type=worker_type, periodic=False, initial_delay=0.05, max_delay=0.5
        )

    def run_consumer(self, concurrency: int, after_start: Callable[[], None]) -> None:
        """Consume until a stop signal. ``after_start`` runs once huey has forked its workers: our own threads
        must start after the fork, never be copied by it. The loop is huey's ``Consumer.run``, no restarts."""
        consumer = self.consumer(concurrency)
        consumer.start()
        after_start()
        health_check_ts = time.monotonic()
        while True:
            try:
                health_check_ts = consumer.loop(health_check_ts)
            except ConsumerStopped:
                break
        self.huey.notify_interrupted_tasks()


def make_queue(settings: Settings, handler: JobHandler | None = None) -> JobQueue:
    return JobQueue(make_huey(settings), handler)
