"""Log-in and API tokens: ``/login`` (page), ``/api/auth/login|logout|me``, ``/api/tokens``.

The browser log-in (user name + password, or a token) answers with an HttpOnly, SameSite=Strict session
cookie that holds an API token (a password log-in makes a new one, labelled ``browser session``); the log-out
revokes that token. Every other client sends ``Authorization: Bearer <token>``. Log-ins are throttled
(429 with ``Retry-After``, ``telasto.auth.throttle``) and every auth event is in the audit log, which a
project's owners read at ``GET /api/audit/{project_name}`` (``telasto.auth.audit``).
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Query, Request, Response
from fastapi.responses import HTMLResponse
from sqlalchemy import select
from sqlalchemy.orm import Session

from telasto.api.deps import (
    SESSION_COOKIE,
    EngineDep,
    PrincipalDep,
    SessionDep,
    SettingsDep,
    auth_required,
)
from telasto.api.one_hop import OneHopRoute
from telasto.api.routers.pages import render_page
from telasto.api.schemas_auth import (
    AuditEventPublic,
    AuditList,
    LoginRequest,
    MePublic,
    TokenCreate,
    TokenCreated,
    TokenList,
    TokenPublic,
)
from telasto.api.schemas_errors import ITEM, errors
from telasto.auth import audit, service
from telasto.auth.access import MANAGE, Principal, allowed
from telasto.auth.login import BROWSER_LABEL, Credentials, LoginRefusedError, LoginThrottledError, log_in
from telasto.db.models_auth import ApiToken, Project
from telasto.db.session import session_factory
from telasto.errors import DomainError

router = APIRouter(tags=["auth"], route_class=OneHopRoute)
public_router = APIRouter(tags=["auth"], route_class=OneHopRoute)  # reachable without a log-in

SESSION_MAX_AGE_S = 7 * 24 * 3600
TokenId = Annotated[int, Path(ge=1, le=2**31 - 1)]


@public_router.get("/login", response_class=HTMLResponse, include_in_schema=False)
def login_page() -> str:
    return render_page("login")


@public_router.post("/api/auth/login", response_model=MePublic, responses=errors(400, 401, 413, 422, 429))
def login(body: LoginRequest, request: Request, engine: EngineDep) -> Response:
    """Check the credentials and set the session cookie; 401 (the same answer for every wrong part), 429 with
    ``Retry-After`` after too many failures (per account, address and both)."""
    credentials = Credentials(body.username, body.password, body.token)
    with session_factory(engine)() as session:
        try:
            principal, secret = log_in(session, credentials, client_address(request))
        except LoginThrottledError as exc:
            raise DomainError(
                429, str(exc), loc=["body"], type="throttled", headers={"Retry-After": str(exc.retry_after_s)}
            ) from exc
        except LoginRefusedError as exc:
            raise DomainError(401, "unknown user, wrong password or invalid token", loc=["body"]) from exc
        me = _me(session, principal, team_mode=True)
    response = Response(me.model_dump_json(), media_type="application/json")
    response.set_cookie(
        SESSION_COOKIE,
        secret,
        max_age=SESSION_MAX_AGE_S,
        httponly=True,
        samesite="strict",
        secure=request.url.scheme == "https",
        path="/",
    )
    return response


def client_address(request: Request) -> str:
    """The peer address of the request (behind a proxy: run uvicorn with ``--proxy-headers``)."""
    return request.client.host if request.client else "unknown"


@public_router.post("/api/auth/logout", status_code=204)
def logout(request: Request, engine: EngineDep) -> Response:
    """Forget the session cookie; a token made by a password log-in is revoked with it."""
    token = request.cookies.get(SESSION_COOKIE)
    if token:
        with session_factory(engine)() as session:
            principal = service.principal_for_token(session, token)
            row = session.get(ApiToken, principal.token_id) if principal and principal.token_id else None
            if row is not None and row.label == BROWSER_LABEL:
                service.revoke_token(session, row.id, client=client_address(request), why="log-out")
    response = Response(status_code=204)
    response.delete_cookie(SESSION_COOKIE, path="/")
    return response


@router.get("/api/auth/me", response_model=MePublic)
def me(principal: PrincipalDep, session: SessionDep, request: Request, settings: SettingsDep) -> MePublic:
    return _me(session, principal, auth_required(request, settings))


def _me(session: Session, principal: Principal, team_mode: bool) -> MePublic:
    names = {pid: name for pid, name in session.execute(select(Project.id, Project.name))}
    roles = {names[pid]: role for pid, role in principal.roles.items() if pid in names}
    if principal.everywhere:
        roles = {name: "owner" for name in names.values()}
    return MePublic(name=principal.name, team_mode=team_mode, projects=roles)


def _token_public(token: ApiToken, user: str) -> TokenPublic:
    return TokenPublic(
        id=token.id,
        label=token.label,
        user=user,
        created_at=token.created_at,
        revoked_at=token.revoked_at,
        scope=token.scope,
    )


def _own_user_id(principal: Principal) -> int:
    if principal.user_id is None:
        raise DomainError(404, "embedded mode has no users or tokens (use team mode)", loc=["path"])
    return principal.user_id


@router.get("/api/tokens", response_model=TokenList, responses=ITEM)
def list_tokens(principal: PrincipalDep, session: SessionDep) -> TokenList:
    """Your tokens (never their secrets)."""
    rows = service.list_tokens(session, _own_user_id(principal))
    return TokenList(items=[_token_public(t, u) for t, u in rows], total=len(rows))


@router.post("/api/tokens", status_code=201, response_model=TokenCreated, responses=errors(400, 404, 409, 413, 422))
def create_token(body: TokenCreate, principal: PrincipalDep, session: SessionDep, request: Request) -> TokenCreated:
    """A new token for yourself (``scope`` 'read' for dashboards); its secret is in this answer only."""
    _own_user_id(principal)
    token, secret = service.create_token(session, principal.name, body.label, body.scope, client_address(request))
    return TokenCreated(**_token_public(token, principal.name).model_dump(), token=secret)


@router.delete("/api/tokens/{token_id}", response_model=TokenPublic, responses=ITEM)
def revoke_token(token_id: TokenId, principal: PrincipalDep, session: SessionDep, request: Request) -> TokenPublic:
    """Revoke one of your tokens; it is refused from the next request on."""
    token = service.revoke_token(session, token_id, _own_user_id(principal), client_address(request))
    return _token_public(token, principal.name)


@router.get("/api/audit/{project_name}", response_model=AuditList, responses=errors(403, 404, 422))
def audit_log(
    project_name: Annotated[str, Path(max_length=120)],
    principal: PrincipalDep,
    session: SessionDep,
    limit: Annotated[int, Query(ge=1, le=audit.MAX_EVENTS)] = 200,
) -> AuditList:
    """Auth events of the project and of its members, newest first (the project's owners only)."""
    row = service.readable_project(session, principal, project_name)
    if MANAGE not in allowed(principal, row.id):
        raise DomainError(403, f"only an owner of '{project_name}' reads its audit log", loc=["path", "project_name"])
    events = audit.events_of_project(session, row.id, limit)
    return AuditList(items=[AuditEventPublic.model_validate(event, from_attributes=True) for event in events])
