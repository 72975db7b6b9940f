"""The docker-compose topology without Docker: a uvicorn API and ``telasto worker`` processes, started and
stopped by tests (and the benchmark). Every process started here is ended here, by its own handle."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import httpx

REPO = Path(__file__).resolve().parents[2]
FAKE_RUNNER = "tests.jobs.fake_runner:run"


# This checkout's packages first (not whichever checkout the virtualenv was installed from), then the tests:
# the repository (``tests.jobs.fake_runner``) and tests/ (``testkit``, as pytest's rootdir gives it to the tests).
def child_pythonpath(code_root: Path = REPO) -> str:
    return os.pathsep.join([str(code_root / "backend"), str(code_root / "jobs"), str(REPO), str(REPO / "tests")])


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@dataclass
class Topology:
    database_url: str
    queue_url: str | None  # None: embedded SqliteHuey under storage_dir
    storage_dir: Path
    lease_s: float = 2.0
    orphan_grace_s: float = 30.0  # a queued job whose message was lost is re-sent after this (fault tests: short)
    runner: str | None = FAKE_RUNNER  # None: the real simulation
    code_root: Path = REPO  # whose telasto the API runs (the load benchmark compares two checkouts)
    api_processes: int = 1  # uvicorn's --workers: the API's processes on the one port
    port: int = field(default_factory=free_port)
    api: subprocess.Popen[bytes] | None = None
    workers: list[subprocess.Popen[bytes]] = field(default_factory=list)
    token: str | None = None  # team mode needs one: made by start_api for a member of the default project

    @property
    def headers(self) -> dict[str, str]:
        return {"Authorization": f"Bearer {self.token}"} if self.token else {}

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def env(self) -> dict[str, str]:
        env = dict(os.environ)
        env.pop("TELASTO_QUEUE_URL", None)
        if self.queue_url:
            env["TELASTO_QUEUE_URL"] = self.queue_url
        env.update(
            TELASTO_DATABASE_URL=self.database_url,
            TELASTO_STORAGE_DIR=str(self.storage_dir),
            TELASTO_EMBEDDED_WORKER="false",
            TELASTO_FAKE_WALL_PER_STEP=os.environ.get("TELASTO_FAKE_WALL_PER_STEP", "0.01"),
            PYTHONPATH=child_pythonpath(),
            TELASTO_VIEWER_ENABLED="false",
            TELASTO_MAX_SUBMISSIONS_PER_MINUTE="100000",
        )
        return env

    def _log(self, name: str) -> int:
        return os.open(self.storage_dir / f"{name}.log", os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)

    def start_api(self) -> None:
        command = [
            sys.executable,
            "-m",
            "uvicorn",
            "tests.jobs.app_factory:create_test_app",
            "--factory",
            "--host",
            "127.0.0.1",
            "--port",
            str(self.port),
            "--log-level",
            "warning",
        ]
        if self.api_processes > 1:
            command += ["--workers", str(self.api_processes)]
        if self.token is None and not self.database_url.startswith("sqlite"):
            self.token = team_token(self.database_url)
        log = self._log("api")
        env = {**self.env(), "PYTHONPATH": child_pythonpath(self.code_root)}
        self.api = subprocess.Popen(command, cwd=REPO, env=env, stdout=log, stderr=log)
        os.close(log)
        deadline = time.monotonic() + 120  # imports alone take 10 s on a loaded 2-core box
        while time.monotonic() < deadline:
            try:
                probe = httpx.get(f"{self.base_url}/api/jobs", params={"limit": 1}, headers=self.headers, timeout=1)
                if probe.status_code == 200:
                    return
            except httpx.HTTPError:
                time.sleep(0.2)
        raise RuntimeError(f"the API did not come up; see {self.storage_dir / 'api.log'}")

    def stop_api(self) -> None:
        if self.api is not None:
            _stop(self.api, signal.SIGTERM)
            self.api = None

    def start_worker(self) -> subprocess.Popen[bytes]:
        command = [
            sys.executable,
            "-m",
            "telasto_jobs",
            "worker",
            "--lease-seconds",
            str(self.lease_s),
            "--reaper-interval",
            "0.5",
            "--orphan-grace",
            str(self.orphan_grace_s),
        ]
        command += ["--runner", self.runner] if self.runner else []
        log = self._log(f"worker-{len(self.workers)}")
        worker = subprocess.Popen(command, cwd=REPO, env=self.env(), stdout=log, stderr=log)
        os.close(log)
        self.workers.append(worker)
        return worker

    def stop_workers(self) -> None:
        for worker in self.workers:
            _stop(worker, signal.SIGTERM)
        self.workers = []

    def close(self) -> None:
        self.stop_workers()
        self.stop_api()


def team_token(database_url: str) -> str:
    """A user who is a member of the default project, and an API token of theirs (team mode needs a log-in)."""
    from telasto.auth import service
    from telasto.auth.access import Principal
    from telasto.db.session import make_engine, session_factory, upgrade_database

    upgrade_database(database_url)
    engine = make_engine(database_url)
    try:
        with session_factory(engine)() as session:
            name = f"runner{os.getpid()}x{free_port()}"
            service.add_user(session, name)
            service.set_member(session, Principal("system", everywhere=True), "default", name, "member")
            return service.create_token(session, name, "topology")[1]
    finally:
        engine.dispose()


def _stop(process: subprocess.Popen[bytes], signum: int) -> None:
    if process.poll() is None:
        process.send_signal(signum)
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
