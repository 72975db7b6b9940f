"""Users, API tokens, projects and members in the database; every function that changes something commits.

A token's look-up may be kept by an API process (``principal_cache``): every change here is announced in its
own transaction and drops the kept principals at its commit, in every process, so a revoked token is refused
at once.
A project a user may not read is reported as missing (404), never as forbidden: its name does not leak.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from datetime import UTC, datetime
from functools import cache

from sqlalchemy import Connection, insert, select, text
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from telasto.auth import audit
from telasto.auth import principal_cache as _announces_changes  # noqa: F401  (registers the ORM events)
from telasto.auth.access import MANAGE, READ, ROLES, Principal, Scope, allowed
from telasto.auth.constants import BUILTIN_PROJECT, BUILTIN_PROJECT_ID, DEFAULT_PROJECT, DEFAULT_PROJECT_ID
from telasto.auth.credentials import hash_password, new_token, token_hash, verify_password
from telasto.db.models_auth import ApiToken, Project, ProjectMember, User
from telasto.errors import DomainError, problem, status_type

TOKEN_SCOPES = ("full", "read")
USER_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.@\-]{0,63}$")
PROJECT_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,119}$")
RESET_SERIAL = "SELECT setval(pg_get_serial_sequence('projects', 'id'), GREATEST(2, MAX(id))) FROM projects"
FIXED_PROJECTS = {BUILTIN_PROJECT_ID: (BUILTIN_PROJECT, True), DEFAULT_PROJECT_ID: (DEFAULT_PROJECT, False)}


class AuthError(DomainError):
    status_code = 400

    def __init__(self, field: str, message: str) -> None:
        super().__init__(
            problems=[problem(field, message, status_type(self.status_code))], message=f"{field}: {message}"
        )
        self.field = field
        self.message = message


class AuthNotFoundError(AuthError):
    status_code = 404


class AuthForbiddenError(AuthError):
    status_code = 403


class AuthConflictError(AuthError):
    status_code = 409


class AuthInputError(AuthError):
    status_code = 422


def _now() -> datetime:
    return datetime.now(UTC)


def _commit(session: Session, field: str, what: str) -> None:
    try:
        session.commit()
    except IntegrityError as exc:
        session.rollback()
        raise AuthConflictError(field, f"{what} exists already") from exc


def add_user(session: Session, name: str, password: str | None = None) -> User:
    """A new user (a password only for the browser login; tokens work without one)."""
    if not USER_NAME.match(name):
        raise AuthInputError("name", "1-64 letters, digits or _.@- (starting with a letter or digit)")
    try:
        hashed = hash_password(password) if password is not None else None
    except ValueError as exc:
        raise AuthInputError("password", str(exc).split(": ", 1)[-1]) from exc
    user = User(name=name, password_hash=hashed, created_at=_now())
    session.add(user)
    audit.record(session, "user_added", name, detail="with a password" if password is not None else "")
    _commit(session, "name", f"a user named '{name}'")
    return user


def get_user(session: Session, name: str) -> User:
    user = session.scalar(select(User).where(User.name == name))
    if user is None:
        raise AuthNotFoundError("user", f"no user named '{name[:64]}'")
    return user


def set_password(session: Session, name: str, password: str) -> User:
    user = get_user(session, name)
    try:
        user.password_hash = hash_password(password)
    except ValueError as exc:
        raise AuthInputError("password", str(exc).split(": ", 1)[-1]) from exc
    audit.record(session, "password_set", name)
    session.commit()
    return user


def create_token(
    session: Session, user_name: str, label: str = "api", scope: str = "full", client: str | None = None
) -> tuple[ApiToken, str]:
    """A new token for the user (``scope`` 'full' or 'read'); the secret is returned once, only its hash kept."""
    if scope not in TOKEN_SCOPES:
        raise AuthInputError("scope", f"'{scope[:20]}' is not one of {', '.join(TOKEN_SCOPES)}")
    user = get_user(session, user_name)
    secret = new_token()
    token = ApiToken(user_id=user.id, token_hash=token_hash(secret), label=label[:120], created_at=_now(), scope=scope)
    session.add(token)
    session.flush()
    audit.record(session, "token_created", user_name, client=client, detail=f"token {token.id} ({scope}): {label}")
    session.commit()
    return token, secret


def list_tokens(session: Session, user_id: int | None = None) -> list[tuple[ApiToken, str]]:
    """Tokens (of one user, or all) with their user's name; the secrets are never kept."""
    query = select(ApiToken, User.name).join(User, User.id == ApiToken.user_id).order_by(ApiToken.id)
    if user_id is not None:
        query = query.where(ApiToken.user_id == user_id)
    return [(token, name) for token, name in session.execute(query)]


def revoke_token(
    session: Session, token_id: int, user_id: int | None = None, client: str | None = None, why: str = ""
) -> ApiToken:
    """Revoke a token (only one's own when ``user_id`` is given); effective at the next request."""
    token = session.get(ApiToken, token_id)
    if token is None or (user_id is not None and token.user_id != user_id):
        raise AuthNotFoundError("token", f"no token {token_id}")
    if token.revoked_at is None:
        token.revoked_at = _now()
        owner = session.get(User, token.user_id)
        audit.record(
            session,
            "token_revoked",
            owner.name if owner else None,
            client=client,
            detail=f"token {token.id}{': ' + why if why else ''}",
        )
    session.commit()
    return token


def principal_for_token(session: Session, secret: str) -> Principal | None:
    """The principal of a live token, or None (unknown or revoked).

    One query (token, user and every membership, outer-joined): it runs on every request and every second
    of every open event stream, and each round trip to a busy database is what the request waits for."""
    found = principal_and_scope(session, secret, None)
    return found[0] if found is not None else None


def principal_and_scope(session: Session, secret: str, project: str | None) -> tuple[Principal, Scope] | None:
    """The principal of a live token and the scope of a request naming ``project`` (as ``scope_for``), or None
    (unknown or revoked token). One query: the project's id comes with the token's rows as a subquery, so
    that a request's identity and scope cost one round trip, not two."""
    if not secret or len(secret) > 200:
        return None
    project_id = select(Project.id).where(Project.name == (project or DEFAULT_PROJECT)).scalar_subquery()
    rows = session.execute(
        select(
            ApiToken.id,
            ApiToken.scope,
            User.id,
            User.name,
            ProjectMember.project_id,
            ProjectMember.role,
            project_id.label("named_project_id"),
        )
        .join(User, User.id == ApiToken.user_id)
        .outerjoin(ProjectMember, ProjectMember.user_id == User.id)
        .where(ApiToken.token_hash == token_hash(secret), ApiToken.revoked_at.is_(None))
    ).all()
    if not rows:
        return None
    token_id, scope, user_id, name = rows[0][:4]
    roles = {row[4]: row[5] for row in rows if row[4] is not None}
    principal = Principal(name=name, user_id=user_id, roles=roles, token_id=token_id, read_only=scope == "read")
    return principal, _scope(principal, rows[0][6], project)


def principal_of(session: Session, user: User, token_id: int | None = None, read_only: bool = False) -> Principal:
    roles = session.execute(
        select(ProjectMember.project_id, ProjectMember.role).where(ProjectMember.user_id == user.id)
    ).all()
    return Principal(
        name=user.name,
        user_id=user.id,
        roles={pid: role for pid, role in roles},
        token_id=token_id,
        read_only=read_only,
    )


@cache
def _dummy_hash() -> str:
    """A hash of a random password, made once per process (scrypt's cost), for the log-ins that have none."""
    return hash_password(new_token())


def check_password(session: Session, name: str, password: str) -> User | None:
    """The account named ``name`` if ``password`` is its password, else None.

    An unknown account, or one without a password, costs the same scrypt as a known one (against a dummy
    hash): otherwise the answer's time (``Server-Timing`` even says it) would tell which names exist."""
    user = session.scalar(select(User).where(User.name == name))
    stored = user.password_hash if user is not None else None
    if not stored:
        verify_password(password, _dummy_hash())
        return None
    return user if verify_password(password, stored) else None


@dataclass(frozen=True)
class ProjectView:
    project: Project
    role: str | None


def scope_for(session: Session, principal: Principal, name: str | None) -> Scope:
    """The scope of a request naming project ``name`` (the default project when None)."""
    if name is None and principal.everywhere:  # embedded mode: no look-up (the queue's tables may stand alone)
        return Scope(principal, DEFAULT_PROJECT_ID, DEFAULT_PROJECT, False)
    project_id = session.scalar(select(Project.id).where(Project.name == (name or DEFAULT_PROJECT)))
    return _scope(principal, project_id, name)


def _scope(principal: Principal, project_id: int | None, name: str | None) -> Scope:
    """The scope naming project ``name`` (None: the default project) whose id is ``project_id`` (None: none of
    that name): a project the principal may not read is named but not opened (its name does not leak)."""
    wanted = name or DEFAULT_PROJECT
    readable = project_id is not None and READ in allowed(principal, project_id)
    return Scope(principal, project_id if readable else None, wanted[:120], name is not None)


def readable_project(session: Session, principal: Principal, name: str) -> Project:
    project = session.scalar(select(Project).where(Project.name == name))
    if project is None or READ not in allowed(principal, project.id):
        raise AuthNotFoundError("project", f"no project named '{name[:120]}'")
    return project


def create_project(session: Session, name: str, principal: Principal) -> Project:
    """A new project; its creator becomes its owner."""
    if not PROJECT_NAME.match(name):
        raise AuthInputError("name", "1-120 letters, digits or _.- (starting with a letter or digit)")
    if principal.user_id is None:
        raise AuthForbiddenError("user", "only a team-mode user can own a project")
    project = Project(name=name, builtin=False, created_by=principal.name, created_at=_now())
    session.add(project)
    try:
        session.flush()
    except IntegrityError as exc:
        session.rollback()
        raise AuthConflictError("name", f"a project named '{name}' exists already") from exc
    session.add(ProjectMember(project_id=project.id, user_id=principal.user_id, role="owner"))
    _commit(session, "name", f"a project named '{name}'")
    return project


def list_projects(session: Session, principal: Principal) -> list[ProjectView]:
    """The projects the principal can read, each with the principal's role (None: readable by all)."""
    rows = session.scalars(select(Project).order_by(Project.name))
    views = [ProjectView(p, principal.roles.get(p.id)) for p in rows]
    return [v for v in views if READ in allowed(principal, v.project.id)]


def members(session: Session, project: Project) -> list[tuple[str, str]]:
    query = (
        select(User.name, ProjectMember.role)
        .join(ProjectMember, ProjectMember.user_id == User.id)
        .where(ProjectMember.project_id == project.id)
        .order_by(User.name)
    )
    return [(name, role) for name, role in session.execute(query)]


def set_member(session: Session, principal: Principal, project_name: str, user_name: str, role: str) -> None:
    """Add ``user_name`` to the project with ``role`` or change their role (owners only)."""
    project = _managed(session, principal, project_name)
    if role not in ROLES:
        raise AuthInputError("role", f"'{role[:20]}' is not one of {', '.join(ROLES)}")
    user = get_user(session, user_name)
    row = session.scalar(
        select(ProjectMember).where(ProjectMember.project_id == project.id, ProjectMember.user_id == user.id)
    )
    if row is not None and row.role == "owner" and role != "owner":
        _keep_an_owner(session, project, user.id)
    was = row.role if row is not None else "none"
    if row is None:
        session.add(ProjectMember(project_id=project.id, user_id=user.id, role=role))
    else:
        row.role = role
    audit.record(
        session,
        "role_changed",
        user_name,
        actor=principal.name,
        project_id=project.id,
        detail=f"{project.name}: {was} -> {role}",
    )
    _commit(session, "user", f"membership of '{user_name}'")


def remove_member(session: Session, principal: Principal, project_name: str, user_name: str) -> None:
    project = _managed(session, principal, project_name)
    user = get_user(session, user_name)
    row = session.scalar(
        select(ProjectMember).where(ProjectMember.project_id == project.id, ProjectMember.user_id == user.id)
    )
    if row is None:
        raise AuthNotFoundError("user", f"'{user_name}' is not a member of '{project_name}'")
    if row.role == "owner":
        _keep_an_owner(session, project, user.id)
    session.delete(row)
    audit.record(
        session,
        "member_removed",
        user_name,
        actor=principal.name,
        project_id=project.id,
        detail=f"{project.name}: {row.role} -> none",
    )
    session.commit()


def _managed(session: Session, principal: Principal, name: str) -> Project:
    project = readable_project(session, principal, name)
    if MANAGE not in allowed(principal, project.id):
        raise AuthForbiddenError("project", f"only an owner of '{name}' can change its members")
    return project


def _keep_an_owner(session: Session, project: Project, leaving_user_id: int) -> None:
    owners = session.scalars(
        select(ProjectMember.user_id).where(ProjectMember.project_id == project.id, ProjectMember.role == "owner")
    ).all()
    if set(owners) <= {leaving_user_id}:
        raise AuthConflictError("role", f"'{project.name}' must keep at least one owner")


def ensure_builtin_projects(connection: Connection) -> None:
    """The built-in and default projects exist (migration 0004 makes them; this restores them after a
    table was emptied, e.g. by tests)."""
    present = set(connection.execute(select(Project.id).where(Project.id.in_(FIXED_PROJECTS))).scalars())
    for project_id, (name, builtin) in FIXED_PROJECTS.items():
        if project_id not in present:
            values = {"id": project_id, "name": name, "builtin": builtin, "created_by": "seed", "created_at": _now()}
            connection.execute(insert(Project).values(**values))
    if present != set(FIXED_PROJECTS) and connection.dialect.name == "postgresql":
        connection.execute(text(RESET_SERIAL))
