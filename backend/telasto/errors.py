"""The one domain error: a refusal carrying its HTTP status and its problems (a leaf module, imports nothing).

Every refusal of the app, whatever layer makes it, is answered as FastAPI answers a 422::

    {"detail": [{"loc": ["body", "speed_kmh"], "msg": "must be > 0", "type": "invalid"}]}

Raise it from anywhere (a service, a dependency, a middleware): ``DomainError(413, "more than 1 MB", loc=["body"])``
or ``DomainError(422, [problem(["query", "q"], "NUL is not allowed"), ...])``; add ``headers=`` for e.g.
``Retry-After``. The families (library, studies, jobs, auth) subclass it with their own status per class.
The API's one exception handler (``telasto.api.error_answers``) writes ``status_code``, ``problems`` and
``headers`` out as they are.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

Problem = dict[str, Any]  # {"loc": [str | int, ...], "msg": str, "type": str} (+ optional "ctx": {...})
Loc = Sequence[str | int]

# The problem ``type`` of a refusal that names no more precise one (FastAPI's own 422s carry pydantic's types).
STATUS_TYPES = {
    400: "bad_request",
    401: "unauthorized",
    403: "forbidden",
    404: "not_found",
    405: "method_not_allowed",
    409: "conflict",
    413: "too_large",
    415: "unsupported_media_type",
    422: "invalid",
    429: "rate_limited",
    503: "unavailable",
}
_INDEX = re.compile(r"\[(\d+)\]")


def status_type(status: int) -> str:
    """The default problem ``type`` of an HTTP status (``http_<status>`` for one not listed)."""
    return STATUS_TYPES.get(status, f"http_{status}")


def loc_of(path: str | Loc) -> list[str | int]:
    """A location as a list: a dotted field path ``a.b[0].c`` becomes ``["a", "b", 0, "c"]``; '' is ``[]``."""
    if not isinstance(path, str):
        return list(path)
    parts: list[str | int] = []
    for piece in path.split(".") if path else []:
        name, _, _rest = piece.partition("[")
        if name:
            parts.append(name)
        parts.extend(int(index) for index in _INDEX.findall(piece))
    return parts


def problem(loc: str | Loc, msg: str, type: str = "invalid", ctx: dict[str, Any] | None = None) -> Problem:
    """One refused field: where (``loc``), why (``msg``) and a machine-readable ``type``."""
    found: Problem = {"loc": loc_of(loc), "msg": msg, "type": type}
    if ctx:
        found["ctx"] = ctx
    return found


def describe(problems: Sequence[Problem]) -> str:
    """The problems in one line, ``a.b: reason; c: reason`` (CLI messages, logs)."""
    return "; ".join(
        f"{'.'.join(str(part) for part in p.get('loc', []))}: {p.get('msg', '')}" if p.get("loc") else str(p.get("msg"))
        for p in problems
    )


class DomainError(Exception):
    """A request the app refuses: ``status_code`` (4xx), ``problems`` (the answer's ``detail``) and ``headers``.

    ``str(error)`` is ``message`` when given, else the problems in one line (``describe``)."""

    status_code: int = 400

    def __init__(
        self,
        status: int | None = None,
        problems: str | Sequence[Problem] = "",
        *,
        loc: str | Loc = (),
        type: str | None = None,
        headers: dict[str, str] | None = None,
        message: str | None = None,
    ) -> None:
        if status is not None:
            self.status_code = status
        if isinstance(problems, str):
            problems = [problem(loc, problems, type or status_type(self.status_code))]
        self.problems: list[Problem] = list(problems)
        self.headers = headers
        super().__init__(describe(self.problems) if message is None else message)
