"""``GET /api/health``: liveness, version and the kind of database behind the app."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from sqlalchemy import text

from telasto import __version__
from telasto.api.deps import EngineDep
from telasto.api.one_hop import OneHopRoute
from telasto.api.schemas_errors import ErrorBody
from telasto.api.schemas_library import HealthPublic
from telasto.errors import DomainError

router = APIRouter(tags=["health"], route_class=OneHopRoute)
UNAVAILABLE: dict[int | str, dict[str, Any]] = {503: {"model": ErrorBody, "description": "the database is down"}}


@router.get("/api/health", response_model=HealthPublic, responses=UNAVAILABLE)
def health(engine: EngineDep) -> HealthPublic:
    try:
        with engine.connect() as connection:
            connection.execute(text("SELECT 1"))
    except Exception as exc:  # the database is down: say so instead of a 500 traceback
        raise DomainError(503, f"unreachable ({type(exc).__name__})", loc=["database"]) from exc
    return HealthPublic(status="ok", version=__version__, database=engine.dialect.name)
