"""Request and response schemas of the design-library API (Create / Update / Public families).

A spec travels as a plain JSON object; it is validated by ``telasto.library.specs`` in the service layer, so
the error paths name the spec's own fields.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from telasto.api.schemas_common import DbInt, UtcDatetime

KindName = Literal["templates", "subsystems", "assemblies", "materials"]


class SpecCreate(BaseModel):
    """Body of ``POST /api/{kind}``: the spec itself (``name``, ``type``, ``template``, ...)."""

    model_config = ConfigDict(extra="allow")


class SpecUpdate(BaseModel):
    """Body of ``PUT /api/{kind}/{name}``: the revision the edit started from and the new spec."""

    model_config = ConfigDict(extra="forbid")

    base_revision: DbInt = Field(description="latest revision when the edit began; stale -> 409")
    spec: dict[str, Any]


class RevisionSummary(BaseModel):
    name: str
    kind: KindName
    template: str
    revision: int = Field(ge=1)
    content_hash: str
    created_at: UtcDatetime
    created_by: str


class SpecPublic(RevisionSummary):
    spec: dict[str, Any]


class SpecPage(BaseModel):
    items: list[SpecPublic]
    total: int = Field(ge=0)


class RevisionList(BaseModel):
    items: list[RevisionSummary]
    total: int = Field(ge=0)


class Change(BaseModel):
    model_config = ConfigDict(populate_by_name=True)

    path: str
    from_: Any = Field(alias="from", serialization_alias="from")
    to: Any


class DiffPublic(BaseModel):
    from_revision: int
    to_revision: int
    changes: list[Change]


class ImportedItem(BaseModel):
    kind: KindName
    name: str
    revision: int
    content_hash: str
    status: Literal["created", "revised", "unchanged"]


class ImportResult(BaseModel):
    items: list[ImportedItem]


class HealthPublic(BaseModel):
    status: Literal["ok"]
    version: str
    database: str
