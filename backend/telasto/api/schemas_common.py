"""Field types shared by the API's schemas: times that carry their offset, database-sized integers."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Annotated

from fastapi import Path, Query
from pydantic import AfterValidator, Field

from telasto.library.specs.common import MAX_DB_INT

__all__ = ["MAX_DB_INT", "DbInt", "IdPath", "OffsetQuery", "RevisionPath", "RevisionQuery", "UtcDatetime"]


def _as_utc(value: datetime) -> datetime:
    """A naive time (SQLite drops the offset of a stored UTC time) is UTC; the answer always carries the offset.

    OpenAPI's ``date-time`` is RFC 3339, which requires the offset: without it a client cannot tell UTC
    from local time.
    """
    return value.replace(tzinfo=UTC) if value.tzinfo is None else value.astimezone(UTC)


UtcDatetime = Annotated[datetime, AfterValidator(_as_utc)]


# Ids, revisions and offsets are INTEGER columns (32 bits on PostgreSQL, 64 on SQLite): a larger number never
# matches a row, and passed on it makes the driver raise (a 500), so it is refused at the edge with 422.
DbInt = Annotated[int, Field(ge=1, le=MAX_DB_INT)]
IdPath = Annotated[int, Path(ge=1, le=MAX_DB_INT, description="id (a positive 32-bit integer)")]
RevisionPath = Annotated[int, Path(ge=1, le=MAX_DB_INT, description="revision number")]
RevisionQuery = Annotated[int | None, Query(ge=1, le=MAX_DB_INT, description="revision; latest when omitted")]
OffsetQuery = Annotated[int, Query(ge=0, le=MAX_DB_INT, description="items to skip")]
