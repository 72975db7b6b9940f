"""The error answers as the API really gives them: always JSON, and written into the OpenAPI document.

Python's JSON reader accepts ``NaN`` and ``Infinity``; a refused request echoes its input, and the JSON writer
refuses non-finite numbers, so the 422 for ``{"speed_kmh": NaN}`` became a 500. The handlers here write such
numbers as the strings ``"NaN"``, ``"Infinity"``, ``"-Infinity"``.

FastAPI documents every 422 as ``HTTPValidationError`` (``detail``: a list of ``{loc, msg, type}``), but the app
answers 422 in three shapes: FastAPI's own request validation (that list), the library's problems (a list of
``{path, msg}``, ``telasto.library.errors``) and a one-line reason naming the field (jobs, studies,
measurements: ``detail`` is a string). A client (or the schemathesis fuzz) reading the schema must be told all
three, so the component is replaced by one that admits exactly these.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from fastapi import FastAPI, Request
from fastapi.encoders import jsonable_encoder
from fastapi.exception_handlers import http_exception_handler
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from starlette.exceptions import HTTPException

PROBLEM_SCHEMA: dict[str, Any] = {
    "title": "Problem",
    "type": "object",
    "description": "one refused field: 'loc' (request validation) or 'path' (spec field path), and the reason",
    "properties": {
        "loc": {"type": "array", "items": {"anyOf": [{"type": "string"}, {"type": "integer"}]}},
        "path": {"type": "string"},
        "msg": {"type": "string"},
        "type": {"type": "string"},
    },
    "required": ["msg"],
}
ERROR_SCHEMA: dict[str, Any] = {
    "title": "HTTPValidationError",
    "type": "object",
    "properties": {
        "detail": {
            "anyOf": [
                {"type": "string", "description": "the field and the reason, in one line"},
                {"type": "array", "items": {"$ref": "#/components/schemas/Problem"}},
            ]
        }
    },
    "required": ["detail"],
}


def install_error_answers(app: FastAPI) -> None:
    """Error handlers that always answer JSON, and an OpenAPI document naming the 422 shapes."""
    app.add_exception_handler(RequestValidationError, _validation_error)
    app.add_exception_handler(HTTPException, _http_error)
    _document_error_answers(app)


def finite_json(value: Any) -> Any:
    """``value`` (already JSON-like) with every non-finite float written as a string (JSON has none)."""
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("Infinity" if value > 0 else "-Infinity")
    if isinstance(value, dict):
        return {key: finite_json(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [finite_json(item) for item in value]
    return value


async def _validation_error(request: Request, exc: Exception) -> Response:
    """FastAPI's 422 for a refused request, with the echoed input made writable."""
    assert isinstance(exc, RequestValidationError)
    return JSONResponse(status_code=422, content={"detail": finite_json(jsonable_encoder(exc.errors()))})


async def _http_error(request: Request, exc: Exception) -> Response:
    """FastAPI's answer to an ``HTTPException``, with a detail that may hold a pydantic error's input."""
    assert isinstance(exc, HTTPException)
    detail = finite_json(jsonable_encoder(exc.detail))
    return await http_exception_handler(request, HTTPException(exc.status_code, detail, exc.headers))


def _document_error_answers(app: FastAPI) -> None:
    """Make ``app.openapi()`` describe the 422 answers the app gives (see the module docstring)."""
    generate: Callable[[], dict[str, Any]] = app.openapi

    def openapi() -> dict[str, Any]:
        schema = generate()  # FastAPI caches the document; the replacement below is idempotent
        components = schema.setdefault("components", {}).setdefault("schemas", {})
        if "HTTPValidationError" in components:
            components["HTTPValidationError"] = ERROR_SCHEMA
            components["Problem"] = PROBLEM_SCHEMA
        return schema

    app.openapi = openapi  # type: ignore[method-assign]
