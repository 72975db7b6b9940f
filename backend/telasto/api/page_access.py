"""Access for the HTML pages and the 3D-view relay: a log-in redirect, and "may this principal see X".

Pages are shells that load their data from the API (which checks access itself); these checks make a page
about a job, study or assembly the principal cannot read a plain 404, the same as one that does not exist.
"""

from __future__ import annotations

from typing import Annotated, Literal
from urllib.parse import quote

from fastapi import Depends, Header, HTTPException, Request
from sqlalchemy import Engine
from sqlalchemy.exc import SQLAlchemyError
from sqlalchemy.orm import Session
from starlette.requests import HTTPConnection

from telasto.api.deps import ReadingEngineDep, SettingsDep, resolve_principal, resolve_principal_without_hop
from telasto.auth import service as auth_service
from telasto.auth.access import Principal, Scope, bind_scope
from telasto.auth.constants import DEFAULT_PROJECT, USER_HEADER
from telasto.db.session import open_session

Kind = Literal["job", "study", "assembly", "ensemble"]


async def page_principal(
    request: Request,
    settings: SettingsDep,
    engine: ReadingEngineDep,
    user_label: Annotated[str | None, Header(alias=USER_HEADER, max_length=200)] = None,
) -> Principal:
    """The principal of a page request; without one (team mode) a redirect to the log-in page."""
    principal = await resolve_principal_without_hop(request, settings, engine, user_label)
    if principal is None:
        target = quote(request.url.path, safe="/")
        raise HTTPException(303, detail="log in first", headers={"Location": f"/login?next={target}"})
    return principal


PagePrincipal = Annotated[Principal, Depends(page_principal)]
PageLogin = Depends(page_principal)


def can_see(engine: Engine, principal: Principal, kind: Kind, key: str, project: str | None = None) -> bool | None:
    """Whether the principal may read the job / study / ensemble (by id) or assembly (by name, in ``project``).

    None when the database cannot say (a page then shows its shell and the API answers for itself)."""
    import telasto_jobs.interface as jobs

    from telasto.library import service as library
    from telasto.studies import service as studies
    from telasto.uncertainty import queued

    try:
        with open_session(engine) as session:
            bind_scope(session, _scope_to_see(session, principal, kind, project))
            if kind == "job":
                jobs.get(session, int(key))
            elif kind == "study":
                studies.get_study(session, int(key))
            elif kind == "ensemble":
                queued.get_ensemble(session, int(key))
            else:
                library.get_revision(session, "assemblies", key)
    except SQLAlchemyError:
        return None
    except (jobs.JobError, studies.StudyError, library.LibraryError, ValueError):
        return False
    return True


def _scope_to_see(session: Session, principal: Principal, kind: Kind, project: str | None) -> Scope:
    """The scope ``can_see`` reads with. A job, study or ensemble is found by its id, and whether it may be read
    depends on the principal's roles alone (``Scope.can``), not on the project a scope names: no query for
    that project (one of the run page's two queries). An assembly is found by its name in ``project``."""
    if kind == "assembly":
        return auth_service.scope_for(session, principal, project)
    return Scope(principal, None, DEFAULT_PROJECT, False)


def connection_principal(connection: HTTPConnection, engine: Engine) -> Principal | None:
    """The principal of a websocket (its cookie), for the viewer relay."""
    from telasto.api.deps import get_app_settings

    settings = get_app_settings(connection)
    return resolve_principal(connection, settings, engine, connection.headers.get(USER_HEADER))
