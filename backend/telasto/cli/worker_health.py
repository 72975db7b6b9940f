"""The worker's heartbeat file and ``telasto worker --health``, the check a container's health probe runs.

While ``telasto worker`` runs, a companion process (``python -m telasto.cli.worker_health``: a process, not a
thread, because the huey consumer forks its workers and a thread holding a lock at the fork would hang them)
checks every ``BEAT_S`` seconds that the worker process is alive and that the worker's database
(``SELECT 1``) and queue broker (the pending count) answer, and only then rewrites the heartbeat file
(``{"pid", "at", "pending"}``). ``--health`` passes when the file is younger than ``--max-age`` seconds and
its worker process is alive: a disconnected or dead worker fails it.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from types import TracebackType
from typing import Any

from telasto.config import Settings

BEAT_S = 5.0
DEFAULT_MAX_AGE_S = 30.0
LOG = logging.getLogger("telasto.worker.health")


def heartbeat_file(given: Path | None) -> Path:
    """``--heartbeat-file``, else ``<storage_dir>/worker-<host>.heartbeat`` (a container's own, in compose)."""
    if given is not None:
        return given
    from telasto.config import get_settings

    return get_settings().storage_dir / f"worker-{socket.gethostname()}.heartbeat"


def add_options(worker: argparse.ArgumentParser) -> None:
    worker.add_argument(
        "--health", action="store_true", help="check a running worker's heartbeat and exit (0 healthy, 1 not)"
    )
    worker.add_argument(
        "--heartbeat-file",
        type=Path,
        default=None,
        help="where the worker writes its heartbeat (default: storage dir, worker-<host>.heartbeat)",
    )
    worker.add_argument(
        "--max-age", type=float, default=DEFAULT_MAX_AGE_S, help="--health: oldest heartbeat accepted, in s"
    )


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, another user's
        return True
    return True


def problem(path: Path, max_age_s: float, now: float | None = None) -> str | None:
    """Why the worker of this heartbeat file is unhealthy, or None when it is healthy."""
    try:
        beat = json.loads(path.read_text(encoding="utf-8"))
        pid, at = int(beat["pid"]), float(beat["at"])
    except FileNotFoundError:
        return f"{path}: no heartbeat (is `telasto worker` running here?)"
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return f"{path}: unreadable heartbeat ({exc})"
    age = (time.time() if now is None else now) - at
    if age > max_age_s:
        return f"last heartbeat {age:.0f} s ago (more than {max_age_s:g} s): the worker lost its database or queue"
    if not _alive(pid):
        return f"worker process {pid} is gone"
    return None


def check(given: Path | None, max_age_s: float) -> int:
    path = heartbeat_file(given)
    reason = problem(path, max_age_s)
    print(f"worker unhealthy: {reason}" if reason else f"worker healthy ({path})")
    return 1 if reason else 0


class Heartbeat:
    """The companion heartbeat process of a worker, for the duration of a ``with`` block."""

    def __init__(self, settings: Settings, path: Path | None, beat_s: float = BEAT_S) -> None:
        self.settings, self.path, self.beat_s = settings, heartbeat_file(path), beat_s
        self._process: subprocess.Popen[bytes] | None = None

    def __enter__(self) -> Heartbeat:
        from telasto_jobs.interface import worker_environment

        pid, beat = str(os.getpid()), str(self.beat_s)
        command = [sys.executable, "-m", "telasto.cli.worker_health", pid, str(self.path), beat]
        self._process = subprocess.Popen(command, env=worker_environment(self.settings))
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, trace: TracebackType | None
    ) -> None:
        if self._process is not None and self._process.poll() is None:
            self._process.terminate()
            try:
                self._process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        self.path.unlink(missing_ok=True)  # a stopped worker is not healthy


def beat_while_alive(worker_pid: int, path: Path, beat_s: float) -> None:
    """Rewrite the heartbeat while ``worker_pid`` lives and the settings' database and queue answer."""
    from sqlalchemy import text
    from telasto_jobs.interface import make_jobs_engine, make_queue

    from telasto.config import get_settings

    settings = get_settings()
    engine = make_jobs_engine(settings.resolved_database_url)
    queue = make_queue(settings)
    try:
        while os.getppid() == worker_pid:  # the worker started this process; once it is gone, so is this
            try:
                with engine.connect() as connection:
                    connection.execute(text("SELECT 1"))
                _write(path, {"pid": worker_pid, "at": time.time(), "pending": queue.pending_count()})
            except Exception as exc:  # any failure leaves the heartbeat stale: the probe reports it
                LOG.warning("heartbeat skipped: %s: %s", type(exc).__name__, exc)
            time.sleep(beat_s)
    finally:
        engine.dispose()
        path.unlink(missing_ok=True)


def _write(path: Path, beat: dict[str, Any]) -> None:
    partial = path.with_name(path.name + ".partial")
    partial.write_text(json.dumps(beat), encoding="utf-8")
    os.replace(partial, path)


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to the worker; this process follows it
    beat_while_alive(int(sys.argv[1]), Path(sys.argv[2]), float(sys.argv[3]))
