"""The log-in: throttle first, then the credentials, and every outcome in the audit log.

``log_in`` answers a principal and the secret for the session cookie, or raises :class:`LoginRefusedError`
(401: unknown user, wrong password or invalid token, the same answer for each) or :class:`LoginThrottledError`
(429 with the seconds to wait; ``telasto.auth.throttle`` explains the keys and why they cannot lock a user
out). A throttled attempt is refused before the password is checked and is not counted.
"""

from __future__ import annotations

from dataclasses import dataclass

from sqlalchemy.orm import Session

from telasto.auth import audit, service, throttle
from telasto.auth.access import Principal

BROWSER_LABEL = "browser session"


class LoginRefusedError(Exception):
    """Unknown user, wrong password or invalid token (one answer for all, so none is revealed)."""


class LoginThrottledError(Exception):
    def __init__(self, retry_after_s: int) -> None:
        super().__init__(f"login: too many failed attempts; retry in {retry_after_s} s")
        self.retry_after_s = max(1, retry_after_s)


@dataclass(frozen=True)
class Credentials:
    username: str | None
    password: str | None
    token: str | None


def log_in(session: Session, credentials: Credentials, client: str) -> tuple[Principal, str]:
    """The principal and the cookie secret (a new browser token for a password log-in)."""
    account = credentials.username if credentials.token is None else None
    keys = throttle.keys_for(account, client)
    wait = throttle.retry_after_s(session, keys)
    if wait > 0:
        raise LoginThrottledError(wait)
    outcome = _check(session, credentials)
    if outcome is None:
        _count_failure(session, account, client, keys)
        raise LoginRefusedError
    principal, secret = outcome
    if account:
        throttle.clear_pair(session, account, client)
    audit.record(
        session,
        "login_ok",
        principal.name,
        client=client,
        detail="with a token" if credentials.token is not None else "with a password",
    )
    session.commit()
    return principal, secret


def _check(session: Session, credentials: Credentials) -> tuple[Principal, str] | None:
    if credentials.token is not None:
        principal = service.principal_for_token(session, credentials.token)
        return None if principal is None else (principal, credentials.token)
    if credentials.username is None or credentials.password is None:
        return None
    user = service.check_password(session, credentials.username, credentials.password)
    if user is None:
        return None
    token, secret = service.create_token(session, user.name, BROWSER_LABEL)
    return service.principal_of(session, user, token.id), secret


def _count_failure(session: Session, account: str | None, client: str, keys: dict[str, throttle.Policy]) -> None:
    blocked_s = throttle.count_failure(session, keys)
    what = "with a token" if account is None else "with a password"
    audit.record(session, "login_failed", account, client=client, detail=what)
    if blocked_s > 0:  # the block itself is logged once, not each attempt it refuses (no table flooding)
        audit.record(session, "login_throttled", account, client=client, detail=f"blocked for {blocked_s} s")
    throttle.commit_counts(session)
