"""Who a viewer client is: the credential of the browser user whose websocket opened it.

The view acts on behalf of that user and calls the REST API with the user's own token, so it can never show
more than the user may read: in team mode a non-member gets the API's 404 for another project's run, a
revoked token the API's 401 from its next call on. Nothing here grants access; the API decides.

The credential comes from the websocket request: the same-origin relay (``/viewer/...`` in
``telasto.api.routers.pages``) forwards the browser's token as ``Authorization: Bearer``; a browser that
opens the viser port directly sends its session cookie (cookies are per host, not per port). In embedded
mode there is none and the API answers as the local user (``X-Telasto-User`` is passed on as the label).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from http.cookies import CookieError, SimpleCookie

import viser

from telasto.auth.constants import BEARER, SESSION_COOKIE, USER_HEADER

MAX_CREDENTIAL_CHARS = 200  # longer than any token; the API refuses longer ones anyway


@dataclass(frozen=True)
class ClientIdentity:
    """The API credential of one viewer client (``token`` None: none given, e.g. embedded mode)."""

    token: str | None = None
    user_label: str | None = None

    def headers(self) -> dict[str, str]:
        """The HTTP headers the client's API calls carry."""
        headers = {"Authorization": f"Bearer {self.token}"} if self.token else {}
        if self.user_label:
            headers[USER_HEADER] = self.user_label
        return headers


def _cookie_token(cookie_header: str) -> str | None:
    try:
        morsel = SimpleCookie(cookie_header).get(SESSION_COOKIE)
    except CookieError:
        return None
    return morsel.value if morsel is not None and morsel.value else None


def identity_from_headers(headers: Mapping[str, str]) -> ClientIdentity:
    """``Authorization: Bearer <token>``, else the ``telasto_session`` cookie; plus the user label."""
    lowered = {key.lower(): value for key, value in headers.items()}
    authorization = lowered.get("authorization", "")
    token: str | None = None
    if authorization[: len(BEARER)].lower() == BEARER:
        token = authorization[len(BEARER) :].strip() or None
    if token is None:
        token = _cookie_token(lowered.get("cookie", ""))
    if token is not None and (len(token) > MAX_CREDENTIAL_CHARS or not token.isprintable()):
        token = None  # never echo a malformed value into our own request headers
    label = lowered.get(USER_HEADER.lower(), "").strip()[:MAX_CREDENTIAL_CHARS]
    return ClientIdentity(token=token, user_label=label if label.isprintable() and label else None)


def client_identity(server: viser.ViserServer, client_id: int) -> ClientIdentity:
    """The identity of the websocket request that opened ``client_id`` (none when viser hides it).

    Read from viser's connection table, like ``selection.client_request_path`` (tests/viewer pin it)."""
    try:
        connection = server._websock_server._live_connections[client_id]  # noqa: SLF001 - see docstring
        request = connection.request
    except (AttributeError, KeyError):
        return ClientIdentity()
    if request is None:
        return ClientIdentity()
    return identity_from_headers({key: value for key, value in request.headers.raw_items()})
