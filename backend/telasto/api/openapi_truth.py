"""What the OpenAPI document must state so that it tells the truth about the refusals every route makes.

- Parameters: an optional path, query or header parameter is documented without a ``null`` branch (the wire
  has no null: the parameter is left out).
- Text: ``api/limits.py`` refuses a NUL (and, in JSON, a lone surrogate) in any string of the request, so
  every string of a parameter or a request body is given a ``pattern`` that forbids them.
- Query parameters: a route refuses a query parameter it does not declare (``refuse_unknown_query``, a
  dependency of every documented router), so a misspelt ``?stat=queued`` is a 422 naming it, never ignored.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from fastapi import Request
from fastapi.dependencies.models import Dependant
from fastapi.routing import APIRoute

from telasto.errors import DomainError, problem

STORABLE_TEXT = "^[^\\u0000]*$"  # no NUL (api/limits.py; a lone surrogate is JSON-only and refused too)


async def refuse_unknown_query(request: Request) -> None:
    """422 naming each query parameter the matched route does not declare (documented routes only: an HTML page
    such as ``/login`` ignores a ``?project=`` or ``?next=`` its links carry, as the pages router does).
    ``async``: no I/O, so no thread-pool hop per request."""
    route = request.scope.get("route")
    if not isinstance(route, APIRoute) or not route.include_in_schema or not request.query_params:
        return
    known = set(query_names(route.dependant))
    unknown = sorted(set(request.query_params) - known)
    if unknown:
        names = ", ".join(sorted(known)) or "none"
        raise DomainError(
            422,
            [
                problem(["query", name[:80]], f"unknown query parameter (this route takes: {names})", "extra_forbidden")
                for name in unknown[:10]
            ],
        )


def query_names(dependant: Dependant) -> Iterator[str]:
    """The query parameters a route declares, its dependencies' included."""
    for param in dependant.query_params:
        yield param.alias
    for child in dependant.dependencies:
        yield from query_names(child)


def state_text_rules(schema: dict[str, Any]) -> None:
    """Give every string schema of the parameters and request bodies (and the components) the text pattern."""
    for item in schema.get("paths", {}).values():
        for operation in item.values():
            for parameter in operation.get("parameters", []):
                parameter["schema"] = without_null(parameter.get("schema", {}))
                _forbid_bad_text(parameter["schema"])
            for media in operation.get("requestBody", {}).get("content", {}).values():
                _forbid_bad_text(media.get("schema", {}))
    for component in schema.get("components", {}).get("schemas", {}).values():
        _forbid_bad_text(component)


def without_null(schema: dict[str, Any]) -> dict[str, Any]:
    """A parameter's schema without its ``null`` branch: a path, query or header value is text, never JSON
    ``null`` (an optional parameter is simply left out, ``required: false``)."""
    branches = schema.get("anyOf")
    if not isinstance(branches, list) or {"type": "null"} not in branches:
        return schema
    kept = [branch for branch in branches if branch != {"type": "null"}]
    rest = {key: value for key, value in schema.items() if key != "anyOf"}
    return {**rest, **kept[0]} if len(kept) == 1 else {**rest, "anyOf": kept}


def _forbid_bad_text(node: Any) -> None:
    if isinstance(node, list):
        for child in node:
            _forbid_bad_text(child)
        return
    if not isinstance(node, dict):
        return
    if node.get("type") == "string" and "pattern" not in node and "enum" not in node and "format" not in node:
        node["pattern"] = STORABLE_TEXT
    for key, child in node.items():
        if key not in ("example", "examples", "default", "const", "enum"):
            _forbid_bad_text(child)
