"""Security middlewares of the app: a cross-site write check (CSRF), security headers, refused documents.

CSRF, beyond the SameSite=Strict session cookie: a write (POST, PUT, PATCH, DELETE) is refused with 403
when the browser says it comes from another site: ``Sec-Fetch-Site`` other than ``same-origin`` / ``none``,
or an ``Origin`` whose host is not this server's ``Host``. A write that carries the session cookie must show
one of the two (every current browser sends both on a write); a bearer-token request is exempt (a page of
another site cannot set that header without CORS, which the app never allows). The check also covers
embedded mode, where a page of any site could otherwise post to ``127.0.0.1`` without logging in.

Headers on every answer: ``Content-Security-Policy`` (scripts, styles and connections from this origin only,
no inline script, framed by nobody), ``X-Content-Type-Options: nosniff``, ``Referrer-Policy: same-origin``,
``X-Frame-Options: DENY``. The relayed 3D view (``/viewer/``) is viser's own page (inline scripts): it gets
only ``frame-ancestors 'self'`` (the run page frames it) and the other headers.
"""

from __future__ import annotations

import json
from urllib.parse import urlsplit

from fastapi import FastAPI
from starlette.types import ASGIApp, Receive, Scope, Send

from telasto.api.asgi_headers import Headers, adding_headers
from telasto.api.documents import install_document_refusals
from telasto.auth.constants import BEARER, SESSION_COOKIE
from telasto.config import Settings
from telasto.errors import problem

WRITE_METHODS = frozenset({"POST", "PUT", "PATCH", "DELETE"})
SAME_SITE_FETCH = frozenset({"same-origin", "none"})  # none: typed in the address bar, a bookmark
PAGE_POLICY = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; "
    "frame-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'self'; object-src 'none'"
)
VIEWER_POLICY = "frame-ancestors 'self'"
VIEWER_PREFIX = "/viewer/"
COMMON_HEADERS = ((b"x-content-type-options", b"nosniff"), (b"referrer-policy", b"same-origin"))


def install_security(app: FastAPI, settings: Settings) -> None:
    app.add_middleware(CrossSiteWriteCheck)
    app.add_middleware(SecurityHeaders)
    install_document_refusals(app)


def _headers(scope: Scope) -> dict[str, str]:
    return {key.decode("latin-1"): value.decode("latin-1") for key, value in scope.get("headers", ())}


def cross_site_reason(method: str, headers: dict[str, str]) -> str | None:
    """Why a request is a refused cross-site write, or None (``headers``: lower-case names)."""
    if method not in WRITE_METHODS or headers.get("authorization", "")[: len(BEARER)].lower() == BEARER:
        return None
    fetch_site = headers.get("sec-fetch-site")
    if fetch_site is not None and fetch_site not in SAME_SITE_FETCH:
        return f"Sec-Fetch-Site is '{fetch_site[:20]}'"
    origin = headers.get("origin")
    if origin is not None:
        origin_host = urlsplit(origin).netloc if origin != "null" else "null"
        if origin_host != headers.get("host", ""):
            return f"Origin '{origin[:100]}' is not this server"
        return None
    if fetch_site is None and f"{SESSION_COOKIE}=" in headers.get("cookie", ""):
        return "a write with the session cookie but neither Origin nor Sec-Fetch-Site"
    return None


class CrossSiteWriteCheck:
    """ASGI middleware: 403 for a write another site's page made (see the module docstring)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            reason = cross_site_reason(scope["method"], _headers(scope))
            if reason is not None:
                await _forbidden(send, f"a cross-site write is refused ({reason})")
                return
        await self.app(scope, receive, send)


async def _forbidden(send: Send, msg: str) -> None:
    """403 in the API's one error shape (``type`` ``csrf``)."""
    body = json.dumps({"detail": [problem(["header", "origin"], msg, "csrf")]}).encode()
    headers = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
    await send({"type": "http.response.start", "status": 403, "headers": headers})
    await send({"type": "http.response.body", "body": body})


class SecurityHeaders:
    """ASGI middleware: the security headers on every HTTP answer (a relayed viser page gets its own CSP)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        viewer = scope.get("path", "").startswith(VIEWER_PREFIX)
        policy = VIEWER_POLICY if viewer else PAGE_POLICY
        frame = b"SAMEORIGIN" if viewer else b"DENY"

        extra = [(b"content-security-policy", policy.encode()), (b"x-frame-options", frame), *COMMON_HEADERS]

        def with_security(headers: Headers) -> Headers:
            present = {key.lower() for key, _ in headers}
            return [*headers, *(h for h in extra if h[0] not in present)]

        await self.app(scope, receive, adding_headers(send, with_security))
