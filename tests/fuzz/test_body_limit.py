"""The request body limit (``telasto.api.limits.BodySizeLimit``) holds for every route and for chunked bodies.

A chunked body carries no ``Content-Length``, so only counting the received bytes can stop it: these tests send
one through the raw ASGI interface and through a real uvicorn server (httpx with a generator body).
"""

from __future__ import annotations

import asyncio
import shutil
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
import uvicorn
from starlette.requests import Request
from starlette.responses import JSONResponse
from telasto.api.app import create_app
from telasto.api.limits import BodySizeLimit
from telasto.config import Settings

LIMIT = 1024  # the smallest limit Settings allows


async def _echo_length(scope: Any, receive: Any, send: Any) -> None:
    """A bare ASGI app reading the whole body and answering its length."""
    body = await Request(scope, receive).body()
    await JSONResponse({"received": len(body)})(scope, receive, send)


def _call_asgi(app: Any, chunks: list[bytes], headers: list[tuple[bytes, bytes]]) -> tuple[int, bytes]:
    """Drive ``app`` with a POST whose body arrives as ``chunks``; the status and body of its answer."""
    messages = [{"type": "http.request", "body": c, "more_body": i < len(chunks) - 1} for i, c in enumerate(chunks)]
    sent: list[dict[str, Any]] = []

    async def receive() -> dict[str, Any]:
        return messages.pop(0) if messages else {"type": "http.disconnect"}

    async def send(message: dict[str, Any]) -> None:
        sent.append(message)

    scope = {"type": "http", "method": "POST", "path": "/", "headers": headers, "query_string": b""}
    asyncio.run(app(scope, receive, send))
    status = next(m["status"] for m in sent if m["type"] == "http.response.start")
    return status, b"".join(m.get("body", b"") for m in sent if m["type"] == "http.response.body")


def test_chunked_body_over_the_limit_is_refused_naming_the_limit() -> None:
    status, body = _call_asgi(BodySizeLimit(_echo_length, LIMIT), [b"x" * 600, b"x" * 600], headers=[])
    assert status == 413
    assert f"more than the {LIMIT} bytes allowed" in body.decode()


def test_body_at_the_limit_passes_whole() -> None:
    status, body = _call_asgi(BodySizeLimit(_echo_length, LIMIT), [b"x" * 512, b"x" * 512], headers=[])
    assert (status, body) == (200, b'{"received":1024}')


def test_declared_length_over_the_limit_is_refused_before_the_app_runs() -> None:
    async def must_not_run(scope: Any, receive: Any, send: Any) -> None:
        raise AssertionError("the app ran")

    status, body = _call_asgi(BodySizeLimit(must_not_run, LIMIT), [b""], headers=[(b"content-length", b"5000")])
    assert status == 413 and b"5000 bytes is more than the 1024 bytes allowed" in body


@pytest.fixture(scope="module")
def server_url(_seeded_sqlite_file: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The real app (limit 1024 bytes) under uvicorn on a free local port, in a thread."""
    folder = tmp_path_factory.mktemp("limits")
    shutil.copyfile(_seeded_sqlite_file, folder / "telasto.db")
    settings = Settings(
        storage_dir=folder,
        database_url=f"sqlite:///{folder / 'telasto.db'}",
        embedded_worker=False,
        viewer_enabled=False,
        prepare_database=False,
        max_body_bytes=LIMIT,
    )
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    server = uvicorn.Server(uvicorn.Config(create_app(settings), lifespan="off", log_level="warning"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started:
        assert time.monotonic() < deadline and thread.is_alive(), "uvicorn did not start"
        time.sleep(0.05)
    yield f"http://127.0.0.1:{sock.getsockname()[1]}"
    server.should_exit = True
    thread.join(timeout=10)


def _chunks(total: int, size: int = 256) -> Iterator[bytes]:
    for start in range(0, total, size):
        yield b"x" * min(size, total - start)


@pytest.mark.parametrize(
    ("path", "content_type"),
    [
        ("/api/import", "application/yaml"),  # reads the stream itself
        ("/api/templates", "application/json"),  # FastAPI parses the body
        ("/api/terra/import", "text/plain"),  # declares no body-size dependency at all
        ("/api/studies/check", "application/yaml"),
    ],
)
def test_real_chunked_request_over_the_limit_gets_413(server_url: str, path: str, content_type: str) -> None:
    headers = {"content-type": content_type}
    response = httpx.post(server_url + path, content=_chunks(3 * LIMIT), headers=headers, timeout=20)
    assert response.request.headers.get("transfer-encoding") == "chunked"
    assert "content-length" not in response.request.headers
    assert response.status_code == 413, response.text
    assert f"more than the {LIMIT} bytes allowed" in response.text


def test_real_chunked_request_under_the_limit_reaches_the_route(server_url: str) -> None:
    """A small chunked body is not refused by the limit: the route answers it (here: not a valid spec)."""
    response = httpx.post(server_url + "/api/import", content=_chunks(300), timeout=20)
    assert response.status_code == 422, response.text
