"""Sync endpoints answered in one thread-pool hop: the handler and the validation of its answer together.

FastAPI runs a sync endpoint in the thread pool, then validates its answer against the response model in the
thread pool again (validating ORM rows may load attributes, which is I/O): two hops per read, and under load
each hop waits for a free thread and then for the GIL. ``OneHopRoute`` wraps a sync endpoint in an ``async``
one that runs both in a single hop. FastAPI's own validation, now on the event loop, then meets a model
instance that pydantic passes as it is (no I/O, no second copy). Everything else is FastAPI's: the signature,
the dependencies, the OpenAPI document and the error answers (an invalid answer is handed back unvalidated,
and FastAPI refuses it as before).
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable
from typing import Any

import anyio.to_thread
from fastapi.routing import APIRoute
from starlette.responses import Response


class OneHopRoute(APIRoute):
    """An ``APIRoute`` whose sync endpoint and response validation share one thread-pool hop."""

    def __init__(self, path: str, endpoint: Callable[..., Any], **kwargs: Any) -> None:
        if not inspect.iscoroutinefunction(endpoint):
            endpoint = _in_one_hop(endpoint, self)
        super().__init__(path, endpoint, **kwargs)


def _in_one_hop(endpoint: Callable[..., Any], route: APIRoute) -> Callable[..., Any]:
    # functools.wraps: FastAPI reads the parameters, the return annotation and the module's names of
    # ``endpoint`` through ``__wrapped__``, so the route is declared exactly as before.
    @functools.wraps(endpoint)
    async def answered_in_one_hop(**values: Any) -> Any:
        return await anyio.to_thread.run_sync(functools.partial(_answer, endpoint, route, values))

    return answered_in_one_hop


def _answer(endpoint: Callable[..., Any], route: APIRoute, values: dict[str, Any]) -> Any:
    """The endpoint's answer, validated against the route's response model when it has one (in the thread)."""
    content = endpoint(**values)
    field = route.response_field
    if field is None or isinstance(content, Response):
        return content
    value, errors = field.validate(content, {}, loc=("response",))
    return content if errors else value
