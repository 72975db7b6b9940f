"""REST endpoints of the terramechanics engine (``/api/terra``); no database needed.

Same JSON in and out as ``telasto terra track|curve --json``; bad input gives 422 naming the key (pydantic), a
physically unusable case (a snow that cannot carry the load) 422, a malformed Adams file 400 with its line.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body

from telasto.api.one_hop import OneHopRoute
from telasto.api.schemas_errors import BODY, ITEM, errors
from telasto.errors import DomainError, problem
from telasto.terra.adams_files import import_adams_file
from telasto.terra.models import CurveCase, SlipCurve, TrackCase, TrackPerformance
from telasto.terra.performance import slip_curve, track_performance
from telasto.terra.soil import TerraInputError
from telasto.terra.soils import get_soil, load_library
from telasto.terra.teim_orbit import TeimOrbitError

router = APIRouter(prefix="/api/terra", tags=["terra"], route_class=OneHopRoute)

_MAX_IMPORT_CHARS = 2_000_000  # Adams soil and road files are small; refuse anything that is clearly not one


def _unprocessable(exc: TerraInputError) -> DomainError:
    """A physically unusable case (terra knows no HTTP): 422 naming the field."""
    return DomainError(422, exc.reason, loc=["body", exc.field], type="terra_input")


@router.post("/track", response_model=TrackPerformance, responses=BODY)
def post_track(case: TrackCase) -> TrackPerformance:
    """Tractive performance of one track at one slip (flat contact, uniform pressure)."""
    try:
        return track_performance(case)
    except TerraInputError as exc:
        raise _unprocessable(exc) from exc


@router.post("/curve", response_model=SlipCurve, responses=BODY)
def post_curve(case: CurveCase) -> SlipCurve:
    """Tractive effort and drawbar pull at ``slip_points`` slips from 0 to 1."""
    try:
        return slip_curve(case)
    except TerraInputError as exc:
        raise _unprocessable(exc) from exc


@router.get("/soils")
def list_soils() -> dict[str, object]:
    """The soil library: ``{"items": [entry...], "total": n}``; each entry has ``usable`` and ``missing``."""
    items = [entry.public() for entry in load_library().values()]
    return {"items": items, "total": len(items)}


@router.get("/soils/{name}", responses=ITEM)
def read_soil(name: str) -> dict[str, object]:
    """One library soil with its source and notes; 404 when there is none of that name."""
    try:
        return get_soil(name).public()
    except TerraInputError as exc:
        raise DomainError(404, exc.reason, loc=["path", "name"]) from exc


@router.post("/import", responses=errors(400, 413, 422))
def import_file(
    text: Annotated[str, Body(media_type="text/plain", min_length=1, description=".spf or .rdf file text")],
) -> dict[str, object]:
    """Parse an Adams ``.spf`` / ``.rdf`` text (request body as text/plain) to SI JSON; 400 names the line."""
    if len(text) > _MAX_IMPORT_CHARS:
        raise DomainError(413, f"file longer than {_MAX_IMPORT_CHARS} characters", loc=["body"])
    try:
        return import_adams_file(text)
    except TeimOrbitError as exc:
        refused = problem(["body", "line", exc.line], exc.reason, "adams_file", {"line": exc.line})
        raise DomainError(400, [refused]) from exc
