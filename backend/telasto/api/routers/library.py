"""The REST routes of the design library: one generic router per kind, the import, an assembly's resolved rig.

Routes translate between HTTP and ``telasto.library.service``; they never commit. Library errors are
``DomainError``s: the app's one handler answers them (``{"detail": [{"loc", "msg", "type"}]}``).
``ROUTERS`` is what ``telasto.api.app`` includes, in this order (templates carry ``POST /api/import``: an import
may hold specs of any kind).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from fastapi import APIRouter, Body, Query, Request, Response
from fastapi.concurrency import run_in_threadpool

from telasto.api.deps import CurrentUser, SessionDep, SettingsDep
from telasto.api.documents import read_document
from telasto.api.one_hop import OneHopRoute
from telasto.api.schemas_common import MAX_DB_INT, OffsetQuery, RevisionPath, RevisionQuery
from telasto.api.schemas_errors import ITEM, WRITE
from telasto.api.schemas_library import (
    Change,
    DiffPublic,
    ImportedItem,
    ImportResult,
    RevisionList,
    RevisionSummary,
    SpecPage,
    SpecPublic,
    SpecUpdate,
)
from telasto.db.models_library import DesignRevision
from telasto.library import exchange, service
from telasto.library.errors import TooLargeError
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.vehicle_rig import VehicleRig

MEDIA_TYPES = {"yaml": "application/yaml", "json": "application/json"}


def summary(row: DesignRevision) -> dict[str, Any]:
    return {
        "name": row.item.name,
        "kind": row.item.kind,
        "template": str(row.spec.get("template", "")),
        "revision": row.revision,
        "content_hash": row.content_hash,
        "created_at": row.created_at,
        "created_by": row.created_by,
    }


def public(row: DesignRevision) -> SpecPublic:
    return SpecPublic(**summary(row), spec=row.spec)


def design_router(kind: str) -> APIRouter:
    """CRUD, revisions, diff and export of one kind under ``/api/{kind}``."""
    router = APIRouter(prefix=f"/api/{kind}", tags=[kind], route_class=OneHopRoute)
    _add_collection_routes(router, kind)
    _add_item_routes(router, kind)
    _add_revision_routes(router, kind)
    return router


def _add_collection_routes(router: APIRouter, kind: str) -> None:
    @router.get("", response_model=SpecPage, summary=f"List {kind} (latest revisions)", responses=ITEM)
    def list_items(
        session: SessionDep,
        limit: Annotated[int, Query(ge=1, le=500)] = 50,
        offset: OffsetQuery = 0,
        q: Annotated[str | None, Query(max_length=120, description="part of the name")] = None,
        template: Annotated[str | None, Query(max_length=40, description="template kind")] = None,
    ) -> SpecPage:
        page = service.list_latest(session, kind, limit=limit, offset=offset, q=q, template=template)
        return SpecPage(items=[public(row) for row in page.items], total=page.total)

    @router.post("", status_code=201, response_model=SpecPublic, responses=WRITE)
    def create_item(session: SessionDep, user: CurrentUser, spec: Annotated[dict[str, Any], Body()]) -> SpecPublic:
        return public(service.create(session, kind, spec, user))


def _add_item_routes(router: APIRouter, kind: str) -> None:
    @router.get("/{name}", response_model=SpecPublic, responses=ITEM)
    def read_item(session: SessionDep, name: str) -> SpecPublic:
        return public(service.get_revision(session, kind, name))

    @router.put("/{name}", response_model=SpecPublic, responses=WRITE)
    def update_item(session: SessionDep, user: CurrentUser, name: str, body: SpecUpdate) -> SpecPublic:
        return public(service.update(session, kind, name, body.base_revision, body.spec, user))

    @router.delete("/{name}", status_code=204, responses=WRITE)
    def delete_item(session: SessionDep, name: str) -> Response:
        service.delete(session, kind, name)
        return Response(status_code=204)

    @router.get("/{name}/export", response_class=Response, responses=ITEM)
    def export_item(
        session: SessionDep,
        name: str,
        format: Annotated[Literal["yaml", "json"], Query()] = "yaml",
        revision: RevisionQuery = None,
    ) -> Response:
        text = exchange.export_text(session, kind, name, format, revision)
        headers = {"Content-Disposition": f'attachment; filename="{name}.{format}"'}
        return Response(text, media_type=MEDIA_TYPES[format], headers=headers)


def _add_revision_routes(router: APIRouter, kind: str) -> None:
    @router.get("/{name}/revisions", response_model=RevisionList, responses=ITEM)
    def list_revisions(session: SessionDep, name: str) -> RevisionList:
        rows = service.list_revisions(session, kind, name)
        return RevisionList(items=[RevisionSummary(**summary(row)) for row in rows], total=len(rows))

    @router.get("/{name}/revisions/{revision}", response_model=SpecPublic, responses=ITEM)
    def read_revision(session: SessionDep, name: str, revision: RevisionPath) -> SpecPublic:
        return public(service.get_revision(session, kind, name, revision))

    @router.get("/{name}/diff", response_model=DiffPublic, response_model_by_alias=True, responses=ITEM)
    def diff_revisions(
        session: SessionDep,
        name: str,
        from_revision: Annotated[int, Query(alias="from", ge=1, le=MAX_DB_INT)],
        to_revision: Annotated[int, Query(alias="to", ge=1, le=MAX_DB_INT)],
    ) -> DiffPublic:
        changes = service.diff(session, kind, name, from_revision, to_revision)
        return DiffPublic(
            from_revision=from_revision,
            to_revision=to_revision,
            changes=[Change.model_validate(change) for change in changes],
        )


def add_import_route(router: APIRouter) -> None:
    """``POST /api/import``: one spec, a list or a bundle, as JSON or YAML text."""

    @router.post("/api/import", response_model=ImportResult, tags=["import"], responses=WRITE)
    async def import_specs(request: Request, session: SessionDep, user: CurrentUser, settings: SettingsDep) -> Any:
        body = await _read_limited(request, settings.max_body_bytes)
        # parsed and validated in a thread within the document limits, then stored
        read = await read_document(lambda: exchange.read_specs(body, settings.document_limits), settings)
        outcomes = await run_in_threadpool(exchange.import_specs, session, read, user)
        return ImportResult(items=[ImportedItem(**outcome.__dict__) for outcome in outcomes])


async def _read_limited(request: Request, limit: int) -> bytes:
    chunks: list[bytes] = []
    size = 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise TooLargeError(f"more than the {limit} bytes allowed", "body")
        chunks.append(chunk)
    return b"".join(chunks)


def assemblies_router() -> APIRouter:
    """The assemblies' design routes plus the resolved simulation rig of an assembly revision."""
    router = design_router("assemblies")

    @router.get(
        "/{name}/rig", response_model=Type1Rig, summary="The resolved type-1 rig (SI, side view)", responses=ITEM
    )
    def assembly_rig(session: SessionDep, name: str, revision: RevisionQuery = None) -> Type1Rig:
        return service.load_rig(session, name, revision)

    @router.get(
        "/{name}/vehicle-rig",
        response_model=VehicleRig,
        responses=ITEM,
        summary="The resolved full-vehicle rig of a type-2/-3 assembly (SI, side view, nominal geometry)",
    )
    def assembly_vehicle_rig(session: SessionDep, name: str, revision: RevisionQuery = None) -> VehicleRig:
        return service.load_vehicle_rig(session, name, revision)

    return router


def templates_router() -> APIRouter:
    router = APIRouter(route_class=OneHopRoute)
    router.include_router(design_router("templates"))
    add_import_route(router)
    return router


ROUTERS = (templates_router(), design_router("subsystems"), assemblies_router(), design_router("materials"))
