"""The audit log of authentication events (table ``auth_events``), written in the transaction of the change.

Who may read it: the server's administrator (``telasto audit``, all events) and a project's owners
(``GET /api/audit/{project}``): the events of that project (role changes) and of the accounts that are its
members (their log-ins, failed log-ins, tokens). Attempts on accounts that do not exist are the
administrator's only, so an owner cannot learn which names strangers try.
"""

from __future__ import annotations

from datetime import UTC, datetime

from sqlalchemy import or_, select
from sqlalchemy.orm import Session

from telasto.db.models_auth import ProjectMember, User
from telasto.db.models_security import AuthEvent

EVENTS = (
    "login_ok",
    "login_failed",
    "login_throttled",
    "token_created",
    "token_revoked",
    "user_added",
    "password_set",
    "role_changed",
    "member_removed",
)
MAX_EVENTS = 1000


def record(
    session: Session,
    event: str,
    user_name: str | None,
    *,
    actor: str | None = None,
    client: str | None = None,
    project_id: int | None = None,
    detail: str = "",
) -> AuthEvent:
    """Add an event to the session (the caller commits it with the change it describes)."""
    if event not in EVENTS:
        raise ValueError(f"unknown auth event {event!r}")
    row = AuthEvent(
        at=datetime.now(UTC),
        event=event,
        user_name=(user_name or None) and user_name[:200],
        actor=actor and actor[:200],
        client=client and client[:64],
        project_id=project_id,
        detail=detail[:300],
    )
    session.add(row)
    return row


def events_of_project(session: Session, project_id: int, limit: int = 200) -> list[AuthEvent]:
    """Newest first: the project's own events and those of the accounts that are its members."""
    member_names = (
        select(User.name)
        .join(ProjectMember, ProjectMember.user_id == User.id)
        .where(ProjectMember.project_id == project_id)
    )
    query = (
        select(AuthEvent)
        .where(or_(AuthEvent.project_id == project_id, AuthEvent.user_name.in_(member_names)))
        .order_by(AuthEvent.id.desc())
        .limit(min(limit, MAX_EVENTS))
    )
    return list(session.scalars(query))


def all_events(session: Session, limit: int = 200) -> list[AuthEvent]:
    """Newest first, every event (the administrator's view)."""
    return list(session.scalars(select(AuthEvent).order_by(AuthEvent.id.desc()).limit(min(limit, MAX_EVENTS))))
