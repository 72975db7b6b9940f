"""Headers added to an answer as it starts, for the ASGI middlewares (security headers, Server-Timing)."""

from __future__ import annotations

from collections.abc import Callable

from starlette.types import Message, Send

Headers = list[tuple[bytes, bytes]]


def adding_headers(send: Send, add: Callable[[Headers], Headers]) -> Send:
    """``send`` with the answer's start message's headers replaced by ``add(headers)``, called at the moment
    the answer starts (so a timing taken in ``add`` counts the whole of the app's work before it)."""

    async def sending(message: Message) -> None:
        if message["type"] == "http.response.start":
            message["headers"] = add(list(message.get("headers", ())))
        await send(message)

    return sending
