"""The API's one exception handler, and the OpenAPI document finished so that it says what the app does.

One handler answers every refusal in the one shape (``telasto.api.schemas_errors``): a ``DomainError`` of any
layer, FastAPI's request validation, Starlette's ``HTTPException`` (the router's 404 and 405, and any raised by
a dependency). A 405 carries ``Allow`` with every method of the path (Starlette names only the first route's).

Python's JSON reader accepts ``NaN`` and ``Infinity``; a refused request echoes its input and the JSON writer
refuses non-finite numbers, so such numbers are written as the strings ``"NaN"``, ``"Infinity"``, ``"-Infinity"``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from fastapi import APIRouter, FastAPI, Request
from fastapi.encoders import jsonable_encoder
from fastapi.exception_handlers import http_exception_handler
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi.routing import APIRoute
from starlette.exceptions import HTTPException
from starlette.routing import Match

from telasto.api.openapi_truth import state_text_rules
from telasto.api.schemas_errors import ErrorBody
from telasto.errors import DomainError, Problem, problem, status_type

SECURITY_SCHEMES = {
    "bearerToken": {"type": "http", "scheme": "bearer", "description": "an API token (telasto tokens create)"},
    "sessionCookie": {
        "type": "apiKey",
        "in": "cookie",
        "name": "telasto_session",
        "description": "the browser's log-in (POST /api/auth/login)",
    },
}


def install_error_answers(app: FastAPI, *, team_mode: bool = False, login_routers: Iterable[APIRouter] = ()) -> None:
    """The one handler for every refusal, and an OpenAPI document with the error shape and the log-in that
    the routes of ``login_routers`` need."""
    for kind in (DomainError, RequestValidationError, HTTPException):
        app.add_exception_handler(kind, answer_error)
    _finish_openapi(app, team_mode, _operations(login_routers))


async def answer_error(request: Request, exc: Exception) -> Response:
    """``{"detail": [problems]}`` with the refusal's status and headers (a redirect passes through as it is)."""
    if isinstance(exc, HTTPException) and exc.status_code < 400:
        return await http_exception_handler(request, exc)
    status, problems, headers = _refusal(exc)
    if status == 405:
        headers = {**(headers or {}), "Allow": ", ".join(allowed_methods(request))}
    content = {"detail": finite_json(jsonable_encoder(problems))}
    return JSONResponse(status_code=status, content=content, headers=headers)


def _refusal(exc: Exception) -> tuple[int, list[Problem], dict[str, str] | None]:
    if isinstance(exc, DomainError):
        return exc.status_code, exc.problems, exc.headers
    if isinstance(exc, RequestValidationError):
        return 422, list(exc.errors()), None
    assert isinstance(exc, HTTPException)
    return exc.status_code, problems_of(exc.status_code, exc.detail), dict(exc.headers or {}) or None


def problems_of(status: int, detail: Any) -> list[Problem]:
    """An ``HTTPException``'s detail (a string, a problem list, a dict with ``msg``) as problems."""
    if isinstance(detail, list) and all(isinstance(item, dict) and "msg" in item for item in detail):
        return [
            problem(item.get("loc", item.get("path", [])), str(item["msg"]), item.get("type", status_type(status)))
            for item in detail
        ]
    text = detail.get("msg", detail) if isinstance(detail, dict) else detail
    return [problem([], str(text), status_type(status))]


def allowed_methods(request: Request) -> list[str]:
    """Every method the app serves at this request's path (the ``Allow`` of a 405): the methods of the most
    literal path templates that match (``/api/studies/check`` is not ``/api/studies/{study_id}``)."""
    scope = {**request.scope, "type": "http"}
    matching = [route for route in leaf_routes(request.app.router.routes) if route.matches(scope)[0] != Match.NONE]
    best = max((_literal_segments(route) for route in matching), default=0)
    methods = {m for route in matching if _literal_segments(route) == best for m in getattr(route, "methods", ()) or ()}
    return sorted(methods)


def _literal_segments(route: Any) -> int:
    path = str(getattr(route, "path_format", getattr(route, "path", "")))
    return sum(1 for segment in path.split("/") if segment and "{" not in segment)


def leaf_routes(routes: Iterable[Any]) -> Iterator[Any]:
    """The routes themselves, also those of included routers (FastAPI keeps those nested)."""
    for route in routes:
        included = getattr(route, "original_router", None)
        if included is not None:
            yield from leaf_routes(included.routes)
        else:
            yield route


def finite_json(value: Any) -> Any:
    """``value`` (already JSON-like) with every non-finite float written as a string (JSON has none)."""
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("Infinity" if value > 0 else "-Infinity")
    if isinstance(value, dict):
        return {key: finite_json(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [finite_json(item) for item in value]
    return value


def _finish_openapi(app: FastAPI, team_mode: bool, authenticated: set[tuple[str, str]]) -> None:
    """``app.openapi()`` with the one error shape for FastAPI's own 422 and the security schemes declared."""
    generate: Callable[[], dict[str, Any]] = app.openapi

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is not None:
            return app.openapi_schema
        schema = generate()
        components = schema.setdefault("components", {})
        schemas = components.setdefault("schemas", {})
        if "HTTPValidationError" in schemas:  # FastAPI's 422 of routes that name none: the same shape
            schemas["HTTPValidationError"] = {"$ref": "#/components/schemas/ErrorBody"}
        schemas.update(ErrorBody.model_json_schema(ref_template="#/components/schemas/{model}")["$defs"])
        schemas["ErrorBody"] = ErrorBody.model_json_schema(ref_template="#/components/schemas/{model}")
        schemas["ErrorBody"].pop("$defs", None)
        components["securitySchemes"] = SECURITY_SCHEMES
        state_text_rules(schema)
        _declare_security(schema, authenticated, team_mode)
        app.openapi_schema = schema
        return schema

    app.openapi = openapi  # type: ignore[method-assign]


def _operations(routers: Iterable[APIRouter]) -> set[tuple[str, str]]:
    """``(path, method)`` of every documented route of ``routers``."""
    return {
        (route.path_format, method.lower())
        for router in routers
        for route in leaf_routes(router.routes)
        if isinstance(route, APIRoute) and route.include_in_schema
        for method in route.methods or ()
    }


def _declare_security(schema: dict[str, Any], operations: set[tuple[str, str]], team_mode: bool) -> None:
    """Each authenticated operation takes a bearer token or the session cookie; embedded mode needs neither."""
    required: list[dict[str, list[str]]] = [{"bearerToken": []}, {"sessionCookie": []}]
    for path, item in schema.get("paths", {}).items():
        for method, operation in item.items():
            if (path, method) in operations:
                operation["security"] = required if team_mode else [{}, *required]
