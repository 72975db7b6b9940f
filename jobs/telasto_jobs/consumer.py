"""The worker process: a huey consumer whose task is ``execute_job``, plus a reaper thread.

Start one per machine with ``telasto worker [--concurrency N]``; they share nothing but the database and the
queue broker.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from functools import partial

from telasto.config import Settings

from telasto_jobs.db import ProcessLocalSessions
from telasto_jobs.queue import make_queue
from telasto_jobs.reaper import ReaperThread
from telasto_jobs.runner import Runner
from telasto_jobs.worker import WorkerConfig, execute_job

LOG = logging.getLogger("telasto.jobs.consumer")


@dataclass(frozen=True)
class WorkerOptions:
    concurrency: int = 1
    lease_s: float = 10.0
    heartbeat_s: float = 0.5
    reaper_interval_s: float = 2.0
    orphan_grace_s: float = 30.0


def lower_priority(increment: int) -> int:
    """Lower this process's CPU priority by ``increment`` (``Settings.worker_nice``); returns the new niceness.

    Simulations are batch work: on a machine shared with the API (embedded mode, a small team server) a
    worker at nice 0 takes the cores from the pages, whose requests then queue behind two solver steps. At
    nice 10 the kernel gives the API (and PostgreSQL) the CPU whenever they want it, and the simulations lose
    only the time the API actually uses. Forked huey processes inherit it. 0 leaves the priority as it is.
    """
    if increment <= 0 or not hasattr(os, "nice"):
        return os.nice(0) if hasattr(os, "nice") else 0
    niceness = os.nice(increment)
    LOG.info("telasto worker: CPU priority lowered by %d (nice %d)", increment, niceness)
    return niceness


def run_worker(settings: Settings, options: WorkerOptions, runner: Runner) -> None:
    """Run jobs with ``runner`` until SIGINT (finish the running jobs first) or SIGTERM (stop now; leases expire)."""
    sessions = ProcessLocalSessions(settings.resolved_database_url)
    config = WorkerConfig(lease_s=options.lease_s, heartbeat_s=options.heartbeat_s, max_wall_s=settings.max_wall_time_s)
    handler = partial(execute_job, sessions=sessions, runner=runner, config=config)
    queue = make_queue(settings, handler)
    reaper = ReaperThread(sessions, queue, options.reaper_interval_s, options.orphan_grace_s)
    LOG.info(
        "telasto worker on %s: %d slot(s), lease %.1f s", settings.database_kind, options.concurrency, options.lease_s
    )
    try:
        queue.run_consumer(options.concurrency, after_start=reaper.start)
    finally:
        if reaper.is_alive():
            reaper.stop()
