"""Request and answer shapes of log-in, tokens and projects (``/api/auth``, ``/api/tokens``, ``/api/projects``)."""

from __future__ import annotations

from datetime import datetime
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from telasto.api.schemas_common import UtcDatetime

Role = Literal["owner", "member", "viewer"]


class LoginRequest(BaseModel):
    """A user name and password, or an API token."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "anyOf": [  # the one-way rule below, as JSON Schema states it
                {
                    "required": ["username", "password"],
                    "properties": {"username": {"type": "string"}, "password": {"type": "string"}},
                },
                {"required": ["token"], "properties": {"token": {"type": "string"}}},
            ]
        },
    )

    username: str | None = Field(default=None, min_length=1, max_length=64)
    password: str | None = Field(default=None, min_length=1, max_length=200)
    token: str | None = Field(default=None, min_length=1, max_length=200)

    @model_validator(mode="after")
    def _one_way(self) -> LoginRequest:
        if self.token is None and (self.username is None or self.password is None):
            raise ValueError("give username and password, or token")
        return self


class MePublic(BaseModel):
    name: str
    team_mode: bool
    projects: dict[str, str] = Field(description="project name -> your role")


class TokenCreate(BaseModel):
    model_config = ConfigDict(extra="forbid")

    label: str = Field(default="api", min_length=1, max_length=120)
    scope: Literal["full", "read"] = Field(default="full", description="read: a read-only token (dashboards)")


class TokenPublic(BaseModel):
    id: int
    label: str
    user: str
    created_at: datetime
    revoked_at: datetime | None
    scope: str = Field(description="full, or read (the API refuses its writes with 403)")


class TokenCreated(TokenPublic):
    token: str = Field(description="the secret: shown once, only its hash is stored")


class TokenList(BaseModel):
    items: list[TokenPublic]
    total: int


class AuditEventPublic(BaseModel):
    """One auth event (``telasto.auth.audit``): the account concerned, who acted, from which address."""

    id: int
    at: UtcDatetime
    event: str
    user_name: str | None
    actor: str | None
    client: str | None
    project_id: int | None
    detail: str


class AuditList(BaseModel):
    items: list[AuditEventPublic] = Field(description="newest first")


class ProjectCreate(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = Field(min_length=1, max_length=120, pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")


class MemberPublic(BaseModel):
    user: str
    role: Role


class ProjectPublic(BaseModel):
    name: str
    builtin: bool
    role: Role | None = Field(description="your role; null in a built-in project you are not a member of")
    created_by: str
    created_at: datetime
    members: list[MemberPublic] | None = None


class ProjectList(BaseModel):
    items: list[ProjectPublic]
    total: int


class MemberUpdate(BaseModel):
    model_config = ConfigDict(extra="forbid")

    role: Role
