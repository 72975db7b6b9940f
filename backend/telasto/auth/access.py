"""Who is asking and what they may do: ``Principal``, ``Scope`` and the one rule ``allowed``.

A ``Scope`` (principal + the project the request names) is bound to a database session
(``bind_scope``); the services read it back (``scope_of``) and filter their queries with it, so a route never
checks access itself. A session without a scope is the system's (workers, reaper, CLI, embedded start-up):
it sees everything and writes to the default project.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from sqlalchemy.orm import Session

from telasto.auth.constants import BUILTIN_PROJECT_ID, DEFAULT_PROJECT, DEFAULT_PROJECT_ID

ROLES = ("owner", "member", "viewer")
READ, WRITE, RUN, MANAGE = "read", "write", "run", "manage"
ROLE_ACTIONS: Mapping[str, frozenset[str]] = {
    "owner": frozenset({READ, WRITE, RUN, MANAGE}),
    "member": frozenset({READ, WRITE, RUN}),
    "viewer": frozenset({READ}),
}
ALL_ACTIONS = ROLE_ACTIONS["owner"]
LOCAL_USER = "local"
_SCOPE_KEY = "telasto_scope"


@dataclass(frozen=True)
class Principal:
    """An authenticated user (team mode) or the single local user (embedded mode, ``everywhere``)."""

    name: str
    user_id: int | None = None
    roles: Mapping[int, str] = field(default_factory=dict)  # project id -> role
    everywhere: bool = False  # embedded mode: owner of every project
    token_id: int | None = None
    read_only: bool = False  # a token of scope 'read' (dashboards): the API refuses its writes (403)


def local_principal(name: str = LOCAL_USER) -> Principal:
    return Principal(name=name or LOCAL_USER, everywhere=True)


def allowed(principal: Principal, project_id: int) -> frozenset[str]:
    """The actions ``principal`` may take in project ``project_id``; the built-in project is readable by all."""
    if principal.everywhere:
        return ALL_ACTIONS
    actions = ROLE_ACTIONS.get(principal.roles.get(project_id, ""), frozenset())
    return actions | {READ} if project_id == BUILTIN_PROJECT_ID else actions


@dataclass(frozen=True)
class Scope:
    """A request's principal and the project it names (``project_id`` None: named none, or not readable)."""

    principal: Principal
    project_id: int | None = DEFAULT_PROJECT_ID
    project_name: str = DEFAULT_PROJECT
    explicit: bool = False  # the request named the project itself (lists then show only that project)

    def can(self, action: str, project_id: int) -> bool:
        return action in allowed(self.principal, project_id)

    def readable(self) -> list[int] | None:
        """The project ids this scope may read (None: all of them, embedded mode or the system)."""
        if self.principal.everywhere:
            return None
        ids = {pid for pid, role in self.principal.roles.items() if READ in ROLE_ACTIONS.get(role, ())}
        return sorted(ids | {BUILTIN_PROJECT_ID})

    @property
    def user(self) -> str:
        return self.principal.name


SYSTEM_SCOPE = Scope(principal=Principal(name="system", everywhere=True))


def bind_scope(session: Session, scope: Scope) -> Session:
    session.info[_SCOPE_KEY] = scope
    return session


def scope_of(session: Session) -> Scope:
    scope = session.info.get(_SCOPE_KEY)
    return scope if isinstance(scope, Scope) else SYSTEM_SCOPE
