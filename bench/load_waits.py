"""A read's latency split into the client's own stall and the wait on the server (httpx's trace events).

Why: the load benchmark's users are one asyncio process on the machine the server runs on. When twenty users
start at the same instant, that client takes its time to write the next requests (its event loop is busy
reading the other answers): a trace of such a burst saw requests written 95-138 ms after the user asked for
them, answered 10-50 ms after they were written. Its latency then measures the client as much as the server.
A browser's developer tools make the same split: "Stalled" (waiting for a connection and the browser itself)
against "Waiting for server response" and "Content download".

The wait on the server runs from the moment the client began opening the connection or, on a kept
connection, writing the request, to the moment it had read the whole answer. So it counts the connection's
set-up, the server's queue, the app, the transfer, and any delay of the client in reading the answer.
"""

from __future__ import annotations

import time
from typing import Any

# httpcore's trace event names (``<connection|http11>.<step>.<started|complete>``)
BEGIN_EVENTS = frozenset({"connection.connect_tcp.started", "http11.send_request_headers.started"})
DONE_EVENT = "http11.receive_response_body.complete"


class ReadTrace:
    """The ``trace`` extension of one httpx request: it keeps when the request began and its answer was read."""

    def __init__(self) -> None:
        self.began: float | None = None
        self.done: float | None = None

    async def __call__(self, name: str, info: dict[str, Any]) -> None:
        if self.began is None and name in BEGIN_EVENTS:
            self.began = time.monotonic()
        elif name == DONE_EVENT:
            self.done = time.monotonic()

    def server_wait_s(self) -> float | None:
        """The wait on the server, s; None when the request failed before its answer was read."""
        if self.began is None or self.done is None:
            return None
        return self.done - self.began
