"""``telasto serve --processes 2`` in team mode (a real server on PostgreSQL, two server processes on one port).

The database is migrated and seeded once, by the command, before the processes start; both processes answer;
a process that dies is replaced while the other keeps answering; Ctrl-C stops them all. And the modes that
cannot share one database or would start a worker per process are refused before anything starts.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest
from faults.checks import wait_until
from telasto.cli import main as cli_main
from testkit.browser_tools import free_port

UP_S = 180.0  # migrating and seeding a fresh schema, then two processes importing the app, on a shared machine


@dataclass
class Served:
    process: subprocess.Popen[bytes]
    base: str
    log: Path

    def children(self) -> list[int]:
        """The server processes: the command's children that multiprocessing spawned (uvicorn's supervisor runs
        in the command; its resource tracker is a child too, and no server)."""
        pid = self.process.pid
        children = [int(child) for child in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
        return [child for child in children if b"spawn_main" in _cmdline(child)]


def _cmdline(pid: int) -> bytes:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:  # it ended meanwhile
        return b""


def _healthy(base: str) -> bool:
    try:
        return httpx.get(f"{base}/api/health", timeout=2).status_code == 200
    except httpx.HTTPError:
        return False


@pytest.fixture
def served(tmp_path: Path, cli_postgres_url: str) -> Iterator[Served]:
    port = free_port()
    env = {
        **os.environ,
        "TELASTO_DATABASE_URL": cli_postgres_url,
        "TELASTO_STORAGE_DIR": str(tmp_path),
        "TELASTO_EMBEDDED_WORKER": "false",
        "TELASTO_VIEWER_ENABLED": "false",
    }
    env.pop("TELASTO_QUEUE_URL", None)
    log = tmp_path / "serve.log"
    command = [sys.executable, "-m", "telasto.cli", "serve", "--port", str(port), "--processes", "2"]
    with log.open("wb") as out:
        # a session of its own: the server processes are killed with it below, whatever the test left running
        process = subprocess.Popen(command, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
    server = Served(process, f"http://127.0.0.1:{port}", log)
    try:
        wait_until(lambda: _healthy(server.base) and len(server.children()) == 2, UP_S, "two processes answering")
        yield server
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait(30)


def test_two_processes_serve_one_port_and_one_that_dies_is_replaced(served: Served) -> None:
    first, second = served.children()
    text = served.log.read_text()
    assert "2 processes" in text and "Traceback" not in text
    os.kill(first, signal.SIGKILL)
    answered = 0
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # the survivor answers while the supervisor starts a new process
        answered += _healthy(served.base)
        children = served.children()
        if len(children) == 2 and first not in children and answered >= 3:
            break
        time.sleep(0.2)
    assert first not in served.children() and second in served.children()
    assert len(served.children()) == 2, "the dead process is replaced"
    assert answered >= 3, "the port kept answering"
    wait_until(lambda: _healthy(served.base), 60, "the port answers")


def test_ctrl_c_stops_every_process(served: Served) -> None:
    children = served.children()
    served.process.send_signal(signal.SIGINT)
    assert served.process.wait(60) == 0
    for child in children:
        assert not Path(f"/proc/{child}").exists() or "Z" in Path(f"/proc/{child}/stat").read_text().split()[2]


@pytest.mark.parametrize(
    ("env", "reason"),
    [
        ({}, "needs team mode's PostgreSQL"),  # the embedded SQLite database
        ({"TELASTO_DATABASE_URL": "postgresql+psycopg://u@127.0.0.1:1/none"}, "TELASTO_EMBEDDED_WORKER=false"),
    ],
)
def test_processes_are_refused_where_they_cannot_share(
    env: dict[str, str],
    reason: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setenv("TELASTO_STORAGE_DIR", str(tmp_path))
    monkeypatch.delenv("TELASTO_DATABASE_URL", raising=False)
    monkeypatch.delenv("TELASTO_EMBEDDED_WORKER", raising=False)
    for key, value in env.items():
        monkeypatch.setenv(key, value)
    from telasto.config import get_settings

    get_settings.cache_clear()
    try:
        assert cli_main(["serve", "--processes", "2"]) == 2
    finally:
        get_settings.cache_clear()
    err = capsys.readouterr().err
    assert "--processes:" in err and reason in err
    assert not list(tmp_path.iterdir()), "nothing was started or written"


def test_a_process_count_out_of_range_names_the_option(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main(["serve", "--processes", "0"]) == 2
    assert "--processes: Input should be greater than or equal to 1" in capsys.readouterr().err
