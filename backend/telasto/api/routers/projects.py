"""``/api/projects``: create a project, list yours, read one with its members, add, change or remove members.

Only owners change members; a project you cannot read answers 404 like one that does not exist.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Response

from telasto.api.deps import PrincipalDep, SessionDep
from telasto.api.one_hop import OneHopRoute
from telasto.api.schemas_auth import MemberPublic, MemberUpdate, ProjectCreate, ProjectList, ProjectPublic
from telasto.api.schemas_errors import ITEM, WRITE, errors
from telasto.auth import service
from telasto.auth.access import Principal
from telasto.db.models_auth import Project

router = APIRouter(prefix="/api/projects", tags=["projects"], route_class=OneHopRoute)

ProjectName = Annotated[str, Path(min_length=1, max_length=120)]
UserName = Annotated[str, Path(min_length=1, max_length=64)]


def _public(project: Project, principal: Principal, members: list[tuple[str, str]] | None = None) -> ProjectPublic:
    role = "owner" if principal.everywhere else principal.roles.get(project.id)
    return ProjectPublic.model_validate(
        {
            "name": project.name,
            "builtin": project.builtin,
            "role": role,
            "created_by": project.created_by,
            "created_at": project.created_at,
            "members": None if members is None else [{"user": u, "role": r} for u, r in members],
        }
    )


@router.get("", response_model=ProjectList)
def list_projects(principal: PrincipalDep, session: SessionDep) -> ProjectList:
    """The projects you can read, with your role in each."""
    views = service.list_projects(session, principal)
    return ProjectList(items=[_public(v.project, principal) for v in views], total=len(views))


@router.post("", status_code=201, response_model=ProjectPublic, responses=errors(400, 403, 409, 413, 422))
def create_project(body: ProjectCreate, principal: PrincipalDep, session: SessionDep) -> ProjectPublic:
    """A new project; you become its owner."""
    project = service.create_project(session, body.name, principal)
    return ProjectPublic(
        name=project.name,
        builtin=False,
        role="owner",
        created_by=project.created_by,
        created_at=project.created_at,
        members=[MemberPublic(user=principal.name, role="owner")],
    )


@router.get("/{name}", response_model=ProjectPublic, responses=ITEM)
def read_project(name: ProjectName, principal: PrincipalDep, session: SessionDep) -> ProjectPublic:
    project = service.readable_project(session, principal, name)
    return _public(project, principal, service.members(session, project))


@router.put("/{name}/members/{user}", response_model=ProjectPublic, responses=WRITE)
def set_member(
    name: ProjectName, user: UserName, body: MemberUpdate, principal: PrincipalDep, session: SessionDep
) -> ProjectPublic:
    """Add ``user`` with ``role`` or change their role (owners only; a project keeps at least one owner)."""
    service.set_member(session, principal, name, user, body.role)
    project = service.readable_project(session, principal, name)
    return _public(project, principal, service.members(session, project))


@router.delete("/{name}/members/{user}", status_code=204, responses=WRITE)
def remove_member(name: ProjectName, user: UserName, principal: PrincipalDep, session: SessionDep) -> Response:
    """Take ``user`` out of the project (owners only; the last owner stays)."""
    service.remove_member(session, principal, name, user)
    return Response(status_code=204)
