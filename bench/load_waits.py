"""The load benchmark's clients (aiohttp), and each read's latency split into the client's own stall and the
wait on the server (aiohttp's trace hooks).

Why aiohttp: the benchmark's users run on the 2 cores the server runs on, and the CPU they take is taken from
the server. httpx cost 1.23-1.34 ms of the client's CPU per request against a trivial server, aiohttp
0.18-0.20 ms (1000 requests each, twice, one process); in the load rounds the users' httpx client took about
as much CPU per read as the API itself (2.9 against 4.3-4.6 ms).

Why the split: when twenty users start at the same instant, the client takes its time to write the next
requests (its event loop is busy reading the other answers): a trace of such a burst saw requests written
95-138 ms after the user asked for them, answered 10-50 ms after they were written. Its latency then measures
the client as much as the server. A browser's developer tools make the same split: "Stalled" (waiting for a
connection and the browser itself) against "Waiting for server response" and "Content download".

The wait on the server runs from the moment the client began opening the connection or, on a kept
connection, had written the request's headers, to the moment it had read the whole answer. So it counts the
connection's set-up, the server's queue, the app, the transfer, and any delay of the client in reading the
answer.
"""

from __future__ import annotations

import time
from typing import Any

import aiohttp

# Idle connections are dropped before uvicorn's 5 s keep-alive timeout: a request sent on a connection the
# server was closing at that moment failed (1 in ~2000 reads, in either code's rounds, with httpx's default
# of 5 s); a browser retries such a GET by itself, this client would count it as a failed request.
KEEPALIVE_S = 2.0


class ReadTrace:
    """One request's trace context (``trace_request_ctx``): when it began and when its answer was read."""

    def __init__(self) -> None:
        self.began: float | None = None
        self.done: float | None = None

    def read(self) -> None:
        """The caller has read the whole answer."""
        self.done = time.monotonic()

    def server_wait_s(self) -> float | None:
        """The wait on the server, s; None when the request failed before its answer was read."""
        if self.began is None or self.done is None:
            return None
        return self.done - self.began


async def _began(_session: Any, context: Any, _params: Any) -> None:
    trace = context.trace_request_ctx
    if isinstance(trace, ReadTrace) and trace.began is None:
        trace.began = time.monotonic()


def client_session(base_url: str, headers: dict[str, str], connections: int) -> aiohttp.ClientSession:
    """A session of up to ``connections`` kept connections whose requests a ``ReadTrace`` can follow."""
    traces = aiohttp.TraceConfig()
    traces.on_connection_create_start.append(_began)  # a new connection: its set-up counts
    traces.on_request_headers_sent.append(_began)  # a kept one: from the request written
    connector = aiohttp.TCPConnector(limit=connections, keepalive_timeout=KEEPALIVE_S)
    return aiohttp.ClientSession(
        base_url=base_url,
        headers=headers,
        connector=connector,
        timeout=aiohttp.ClientTimeout(total=30),
        trace_configs=[traces],
    )
