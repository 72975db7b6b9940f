"""``Server-Timing: app;dur=<ms>`` on every HTTP answer: the time from the app receiving the request to its
answer starting (W3C Server Timing; browsers' developer tools show it beside the network time).

Why: a page's latency seen by a client is the server's time plus the time the request waited outside the
app (the socket, uvicorn's parsing, the event loop not yet free) and the client's own delays. The load
benchmark reads this header to tell the server's share from the rest. The outermost middleware, so that the
other middlewares' work is counted. A streamed answer (SSE) counts until its headers are sent.
"""

from __future__ import annotations

import time

from fastapi import FastAPI
from starlette.types import ASGIApp, Receive, Scope, Send

from telasto.api.asgi_headers import Headers, adding_headers

HEADER = b"server-timing"


def install_server_timing(app: FastAPI) -> None:
    """Add last: Starlette runs the last added middleware first (outermost)."""
    app.add_middleware(ServerTiming)


class ServerTiming:
    """ASGI middleware: the app's time to the answer's start, in ms, as ``Server-Timing: app;dur=...``."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = time.perf_counter()

        def with_timing(headers: Headers) -> Headers:
            ms = (time.perf_counter() - started) * 1e3
            return [*headers, (HEADER, f"app;dur={ms:.1f}".encode())]

        await self.app(scope, receive, adding_headers(send, with_timing))
