"""The issue's finding, reproduced as a user would: a real ``telasto serve`` process (embedded mode, its own
SQLite, no worker or viewer) is sent the 470-byte alias bomb on the three routes the issue names, and big and
deep documents, while ``/api/health`` is polled from another connection; and the CLI refuses the same files."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from telasto.cli import main

from .conftest import free_port
from .hostile import BOMB, HOSTILE, LIMIT_OF, health_polled

BACKEND = Path(__file__).resolve().parents[2] / "backend"


@pytest.fixture(scope="module")
def telasto_serve(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    storage = tmp_path_factory.mktemp("served")
    port = free_port()
    env = {
        **os.environ,
        "TELASTO_STORAGE_DIR": str(storage),
        "TELASTO_EMBEDDED_WORKER": "false",
        "TELASTO_VIEWER_ENABLED": "false",
    }
    env.pop("TELASTO_DATABASE_URL", None)
    env.pop("TELASTO_QUEUE_URL", None)
    log = open(storage / "serve.log", "wb")  # noqa: SIM115 - closed below, after the server
    server = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "from telasto.cli import main; raise SystemExit(main())",
            "serve",
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
        ],
        env=env,
        stdout=log,
        stderr=log,
    )
    base = f"http://127.0.0.1:{port}"
    try:
        _wait_up(base, server)
        httpx.get(f"{base}/api/studies", timeout=30).raise_for_status()  # its one-time first-request cost
        yield base
    finally:
        server.terminate()
        server.wait(20)
        log.close()


def _wait_up(base: str, server: subprocess.Popen[bytes]) -> None:
    deadline = time.monotonic() + 180  # migrating and seeding a fresh database on a shared machine
    while time.monotonic() < deadline and server.poll() is None:
        try:
            if httpx.get(f"{base}/api/health", timeout=1).status_code == 200:
                return
        except httpx.HTTPError:
            time.sleep(0.3)
    raise RuntimeError("telasto serve did not come up")


def test_a_served_telasto_refuses_the_bomb_and_keeps_answering(telasto_serve: str) -> None:
    sends = [
        (route, "application/yaml", "alias_bomb") for route in ("/api/studies", "/api/studies/check", "/api/import")
    ]
    sends += [
        ("/api/import", "application/json", "flat_json"),
        ("/api/studies", "application/yaml", "deep_yaml"),
        ("/api/jobs", "application/json", "deep_json"),
    ]
    with httpx.Client(base_url=telasto_serve, timeout=30) as client, httpx.Client(base_url=telasto_serve) as health:
        with health_polled(lambda: health.get("/api/health", timeout=5).status_code) as poller:
            for _ in range(3):
                for route, media, name in sends:
                    response = client.post(route, content=HOSTILE[name], headers={"content-type": media})
                    assert response.status_code in (413, 422), response.text[:300]
                    assert response.json()["detail"][0]["type"] == f"document_limit.{LIMIT_OF[name]}"
        assert client.get("/api/studies").json()["total"] == 0
    assert not poller.failures and len(poller.latencies_s) >= 3
    assert poller.worst_s < 1.0, f"/api/health took {poller.worst_s:.2f} s"


def test_the_cli_refuses_the_bomb_with_a_clear_error(
    tmp_path: Path, embedded_url: str, capsys: pytest.CaptureFixture[str]
) -> None:
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(BOMB, encoding="utf-8")
    for argv in (["import", str(bomb)], ["study", "run", str(bomb)]):
        started = time.monotonic()
        assert main(argv) == 2
        error = capsys.readouterr().err
        assert error.startswith("telasto: error:") and "max_nodes" in error, error
        assert time.monotonic() - started < 30  # not 9**10 steps: the refusal itself takes milliseconds
