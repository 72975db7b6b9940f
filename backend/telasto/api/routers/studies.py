"""``/api/studies``, ``/api/measurements`` and ``/api/validation``: design studies and measured data.

Thin: parse, call ``telasto.studies.service`` / ``measurement_service``, shape the answer. User errors become
4xx with a detail naming the field, variant or line; nothing is queued when a request is refused.
"""

from __future__ import annotations

import json
from typing import Annotated, Any, Literal, TypeVar

from fastapi import APIRouter, Depends, Query, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.encoders import jsonable_encoder
from fastapi.responses import Response
from pydantic import BaseModel, FiniteFloat
from sqlalchemy.orm import Session
from telasto_jobs.interface import JobQueue, make_queue

from telasto.api.deps import CurrentUser, SessionDep, SettingsDep, SubmissionRate
from telasto.api.documents import read_document
from telasto.api.one_hop import OneHopRoute
from telasto.api.schemas_common import IdPath, OffsetQuery, RevisionQuery
from telasto.api.schemas_errors import BODY, ITEM, SUBMIT, WRITE, errors
from telasto.api.schemas_studies import (
    MeasurementList,
    MeasurementPublic,
    StudyAxes,
    StudyList,
    StudyPublic,
    StudySpec,
    ValidationRequest,
    ValidationResult,
    VariantsExtension,
)
from telasto.config import Settings
from telasto.errors import DomainError
from telasto.safe_docs import load_json
from telasto.studies import axes, service, views
from telasto.studies import measurement_service as measurements
from telasto.studies.compare import to_csv
from telasto.studies.spec_text import SpecTextError, parse_model

router = APIRouter(tags=["studies"], route_class=OneHopRoute)
# ``{study_id:int}``: only digits route here, so ``/api/studies/check`` answers 405 to a GET (not a 422 for "check")

SignificanceK = Annotated[float, Query(gt=0, le=10, description="significant when |change| > k * sigma")]
ConfirmQuery = Annotated[bool, Query(description="as 'confirm: true' in the body: queue more than max_jobs")]


def get_queue(request: Request, settings: SettingsDep) -> JobQueue:
    """The app's job queue (shared with the jobs router on ``app.state``); tests override this."""
    state = request.app.state
    if getattr(state, "telasto_jobs_queue", None) is None:
        state.telasto_jobs_queue = make_queue(settings)
    queue: JobQueue = state.telasto_jobs_queue
    return queue


QueueDep = Annotated[JobQueue, Depends(get_queue)]
M = TypeVar("M", bound=BaseModel)
COMPARISON: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "the comparison table",
        "content": {"text/csv": {"schema": {"type": "string"}}, "application/json": {"schema": {"type": "object"}}},
    }
}
SPEC_BODY = {  # the OpenAPI description of a spec body: JSON, or the same as YAML text
    "requestBody": {
        "required": True,
        "content": {
            "application/json": {"schema": {"type": "object", "description": "a study spec (docs/studies.md)"}},
            "application/yaml": {"schema": {"type": "string", "description": "the same as YAML text"}},
        },
    },
}


async def _spec_body(request: Request, model: type[M], settings: Settings, confirm: bool = False) -> M:
    """The body as ``model``: JSON when the content type says so, else YAML (which also reads JSON); parsed
    and validated in a thread within the document limits (``api/documents.py``)."""
    body = await request.body()
    limit = settings.max_body_bytes
    if len(body) > limit:
        raise DomainError(413, f"{len(body)} bytes is more than the {limit} allowed", loc=["body"])
    try:
        text = body.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise DomainError(422, f"not UTF-8 text ({exc.reason})", loc=["body"]) from exc
    as_json = request.headers.get("content-type", "").split(";")[0].strip().endswith("json")
    try:
        parsed = await read_document(lambda: parse_model(text, model, as_json, settings.document_limits), settings)
    except SpecTextError as exc:
        raise DomainError(422, str(exc), loc=["body"]) from exc
    return parsed.model_copy(update={"confirm": True}) if confirm else parsed


@router.post(
    "/api/studies",
    status_code=201,
    response_model=StudyPublic,
    openapi_extra=SPEC_BODY,
    dependencies=[SubmissionRate],
    responses=SUBMIT,
)
async def create_study(
    request: Request,
    session: SessionDep,
    user: CurrentUser,
    queue: QueueDep,
    settings: SettingsDep,
    confirm: ConfirmQuery = False,
) -> Any:
    """A study from a spec as JSON or YAML (``Content-Type: application/yaml``); 201 and the study view."""
    spec = await _spec_body(request, StudySpec, settings, confirm)
    return await run_in_threadpool(_create, session, spec, user, queue, settings)


def _create(session: Session, spec: StudySpec, user: str, queue: JobQueue, settings: Settings) -> dict[str, Any]:
    limits = service.StudyLimits.of(settings)
    return views.study_view(session, service.create_study(session, spec, user, queue=queue, limits=limits))


@router.post("/api/studies/check", openapi_extra=SPEC_BODY, responses=WRITE)
async def check_study(
    request: Request, session: SessionDep, user: CurrentUser, settings: SettingsDep, confirm: ConfirmQuery = False
) -> Any:
    """What ``POST /api/studies`` would queue (variants, job count, whether it needs confirm); stores nothing."""
    spec = await _spec_body(request, StudySpec, settings, confirm)
    return await run_in_threadpool(_check, session, spec, user)


def _check(session: Session, spec: StudySpec, user: str) -> dict[str, Any]:
    return service.check_study(session, spec, user)


@router.get("/api/studies", response_model=StudyList, responses=ITEM)
def list_studies(
    session: SessionDep,
    limit: Annotated[int, Query(ge=1, le=500)] = 50,
    offset: OffsetQuery = 0,
) -> Any:
    studies, total = service.list_studies(session, limit, offset)
    return {"items": [views.study_summary(session, s) for s in studies], "total": total}


@router.get("/api/studies/axes", response_model=StudyAxes, responses=ITEM)
def study_axes(
    session: SessionDep,
    user: CurrentUser,
    assembly: Annotated[str, Query(min_length=1, max_length=120, description="the base assembly")],
    revision: RevisionQuery = None,
) -> Any:
    """The parameters (unit, bounds, current value) and contacts a study of ``assembly`` can vary."""
    return axes.study_axes(session, user, assembly, revision)


@router.get("/api/studies/{study_id:int}", response_model=StudyPublic, responses=ITEM)
def get_study(study_id: IdPath, session: SessionDep, k: SignificanceK = 1.0) -> Any:
    return views.study_view(session, service.get_study(session, study_id), significance_k=k)


@router.post("/api/studies/{study_id:int}/cancel", response_model=StudyPublic, responses=errors(403, 404, 409))
def cancel_study(study_id: IdPath, session: SessionDep, user: CurrentUser) -> Any:
    study = service.cancel_study(session, study_id, user)
    return views.study_view(session, study)


@router.post(
    "/api/studies/{study_id:int}/variants",
    status_code=202,
    response_model=StudyPublic,
    openapi_extra=SPEC_BODY,
    dependencies=[SubmissionRate],
    responses=SUBMIT,
)
async def extend_study(
    study_id: IdPath,
    request: Request,
    session: SessionDep,
    user: CurrentUser,
    queue: QueueDep,
    settings: SettingsDep,
    confirm: ConfirmQuery = False,
) -> Any:
    """More variants and/or speeds, as JSON or YAML: ``{variants, grid, speeds_kmh, confirm}``."""
    body = await _spec_body(request, VariantsExtension, settings, confirm)
    return await run_in_threadpool(_extend, session, study_id, body, user, queue, settings)


def _extend(
    session: Session, study_id: int, body: VariantsExtension, user: str, queue: JobQueue, settings: Settings
) -> dict[str, Any]:
    limits = service.StudyLimits.of(settings)
    study = service.extend_study(session, study_id, body, user, queue=queue, limits=limits)
    return views.study_view(session, study)


@router.get("/api/studies/{study_id:int}/comparison.{fmt}", response_class=Response, responses={**COMPARISON, **ITEM})
def export_comparison(
    study_id: IdPath, fmt: Literal["csv", "json"], session: SessionDep, k: SignificanceK = 1.0
) -> Response:
    study = service.get_study(session, study_id)
    table = service.comparison(study, service.run_records(session, study), significance_k=k)
    name = f"study-{study_id}-comparison.{fmt}"
    headers = {"Content-Disposition": f'attachment; filename="{name}"'}
    if fmt == "csv":
        return Response(content=to_csv(table), media_type="text/csv", headers=headers)
    body = json.dumps(jsonable_encoder(table.to_dict()), allow_nan=False)
    return Response(content=body, media_type="application/json", headers=headers)


def csv_options(
    name: Annotated[str | None, Query(max_length=200, description="the measurement's name")] = None,
    sensor_side: Annotated[Literal["sprocket", "engine"] | None, Query(description="where torque was measured")] = None,
    gear_ratio: Annotated[FiniteFloat | None, Query(description="engine -> sprocket ratio (engine side)")] = None,
    efficiency: Annotated[FiniteFloat | None, Query(description="drive efficiency (engine side)")] = None,
    description: Annotated[str | None, Query(max_length=2000)] = None,
) -> dict[str, Any]:
    """The options of a ``text/csv`` measurement body, as query parameters."""
    given = {
        "name": name,
        "sensor_side": sensor_side,
        "gear_ratio": gear_ratio,
        "efficiency": efficiency,
        "description": description,
    }
    return {key: value for key, value in given.items() if value is not None}


async def _import_request(request: Request, settings: Settings, options: dict[str, Any]) -> measurements.ImportRequest:
    """A CSV body (text/csv, options as query parameters) or JSON ``{"name", "csv", ...}``."""
    body = await request.body()
    limit = settings.max_body_bytes
    if len(body) > limit:
        raise DomainError(413, f"{len(body)} bytes is more than the {limit} allowed", loc=["body"])
    try:
        text = body.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise DomainError(422, f"not UTF-8 text ({exc.reason})", loc=["body"]) from exc
    if request.headers.get("content-type", "").startswith("application/json"):
        fields: dict[str, Any] = await read_document(lambda: _json_object(text, settings), settings)
    else:
        fields = {**options, "csv": text}
    return _build_import(fields)


def _json_object(text: str, settings: Settings) -> dict[str, Any]:
    try:
        data = load_json(text, settings.document_limits)
    except json.JSONDecodeError as exc:
        raise DomainError(422, f"invalid JSON: {exc}", loc=["body"]) from exc
    if not isinstance(data, dict):
        raise DomainError(422, "expected a JSON object", loc=["body"])
    return data


def _build_import(fields: dict[str, Any]) -> measurements.ImportRequest:
    side = str(fields.get("sensor_side", "sprocket"))
    if side not in ("sprocket", "engine"):
        raise DomainError(422, f"'{side}' must be 'sprocket' or 'engine'", loc=["sensor_side"])
    numbers: dict[str, float | None] = {}
    for key in ("gear_ratio", "efficiency"):
        raw = fields.get(key)
        try:
            numbers[key] = None if raw in (None, "") else float(raw)
        except (TypeError, ValueError):
            raise DomainError(422, f"'{raw}' is not a number", loc=[key]) from None
    if not isinstance(fields.get("csv"), str) or not isinstance(fields.get("name", ""), str):
        raise DomainError(422, "csv and name must be text", loc=["body"])
    side_literal: Literal["sprocket", "engine"] = "engine" if side == "engine" else "sprocket"
    return measurements.ImportRequest(
        name=str(fields.get("name") or "measurement"),
        csv_text=fields["csv"],
        sensor_side=side_literal,
        gear_ratio=numbers["gear_ratio"],
        efficiency=numbers["efficiency"],
        description=str(fields.get("description", "")),
    )


@router.post("/api/measurements", status_code=201, response_model=MeasurementPublic, responses=BODY)
async def import_measurement(
    request: Request,
    session: SessionDep,
    user: CurrentUser,
    settings: SettingsDep,
    options: Annotated[dict[str, Any], Depends(csv_options)],
) -> Any:
    """A measurement: a ``text/csv`` body with ``?name=&sensor_side=&gear_ratio=&efficiency=``, or JSON."""
    parsed = await _import_request(request, settings, options)
    return await run_in_threadpool(_store_measurement, session, parsed, user)


def _store_measurement(session: Session, parsed: measurements.ImportRequest, user: str) -> dict[str, Any]:
    row = measurements.import_measurement(session, parsed, user)
    return measurements.public_measurement(row)


@router.get("/api/measurements", response_model=MeasurementList)
def list_measurements(
    session: SessionDep,
    limit: Annotated[int, Query(ge=1, le=500)] = 50,
    offset: OffsetQuery = 0,
) -> Any:
    rows, total = measurements.list_measurements(session, limit, offset)
    return {"items": [measurements.public_measurement(r) for r in rows], "total": total}


@router.get("/api/measurements/{measurement_id}", response_model=MeasurementPublic, responses=ITEM)
def get_measurement(measurement_id: IdPath, session: SessionDep, series: bool = False) -> Any:
    return measurements.public_measurement(measurements.get_measurement(session, measurement_id), series)


@router.post("/api/validation", response_model=ValidationResult, responses={**BODY, **ITEM})
def validate(body: ValidationRequest, session: SessionDep) -> Any:
    if not body.job_ids and body.study_id is None:
        raise DomainError(422, "give the runs to compare with", loc=["body", "job_ids"])
    return views.validation(session, body.measurement_id, body.job_ids, body.study_id, body.windows_s)
