"""Runtime configuration from environment variables (prefix ``TELASTO_``) and an optional ``.env`` file."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Literal

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from telasto.safe_docs import DEFAULT_LIMITS, DocumentLimits

REPO_ROOT = Path(__file__).resolve().parents[2]  # the checkout, when telasto runs from one
PACKAGE_DIR = Path(__file__).resolve().parent
LOCAL_HOSTS = ("127.0.0.1", "localhost", "::1")


def in_checkout() -> bool:
    """True when this package is the ``backend/telasto`` of a source checkout (not an installed wheel)."""
    return (REPO_ROOT / "pyproject.toml").is_file() and PACKAGE_DIR == REPO_ROOT / "backend" / "telasto"


def default_storage_dir() -> Path:
    """``storage/`` of the checkout; installed, ``./storage`` in the working directory (never site-packages)."""
    return REPO_ROOT / "storage" if in_checkout() else Path.cwd() / "storage"


def examples_dir() -> Path:
    """The shipped study files: ``examples/studies`` of the checkout, else the copy packaged with the wheel."""
    checkout = REPO_ROOT / "examples" / "studies"
    return checkout if in_checkout() else PACKAGE_DIR / "examples" / "studies"


def static_dir() -> Path:
    """The browser app's assets served at ``/static/...`` (the pages' JS and CSS, the vendored uPlot):
    ``frontend/static`` of the checkout (an editable install too), else the package data ``telasto/frontend/static``
    of an installed wheel (setup.py maps ``frontend/`` to ``telasto.frontend``)."""
    return REPO_ROOT / "frontend" / "static" if in_checkout() else PACKAGE_DIR / "frontend" / "static"


class Settings(BaseSettings):
    """Everything a telasto process reads from its environment.

    Embedded mode (the default) keeps the database, the queue and the results under ``storage_dir``.
    Team mode sets ``database_url`` to PostgreSQL and ``queue_url`` to Redis.
    """

    model_config = SettingsConfigDict(env_prefix="TELASTO_", env_file=".env", extra="ignore")

    storage_dir: Path = Field(default_factory=default_storage_dir, description="data folder: database, queue, results")
    database_url: str | None = Field(default=None, description="SQLAlchemy URL; default sqlite under storage_dir")
    queue_url: str | None = Field(
        default=None, description="huey broker: redis://host:port/db for team mode; default SQLite file"
    )
    host: str = Field(default="127.0.0.1", description="bind address of the HTTP server")
    port: int = Field(default=8000, ge=1, le=65535, description="HTTP port")
    api_processes: int = Field(
        default=1, ge=1, le=64, description="HTTP server processes on the one port (team mode: PostgreSQL)"
    )
    viewer_port: int = Field(default=8080, ge=1, le=65535, description="port of the viser 3D view")
    worker_concurrency: int = Field(default=1, ge=1, le=64, description="simulation jobs run at once per worker")
    worker_nice: int = Field(
        default=10, ge=0, le=19, description="the worker lowers its CPU priority by this (os.nice): pages stay fast"
    )
    embedded_worker: bool = Field(default=True, description="the server also starts a local worker (embedded mode)")
    viewer_enabled: bool = Field(default=True, description="the server also starts the viser 3D view")
    prepare_database: bool = Field(default=True, description="upgrade the schema and seed designs on start")
    max_body_bytes: int = Field(default=2_000_000, ge=1024, description="largest accepted request body")
    auth: Literal["auto", "required"] = Field(
        default="auto", description="required: log-in on every route; auto: required in team mode only"
    )
    max_submissions_per_minute: int = Field(default=30, ge=1, description="job and study submissions per user")
    max_end_time_s: float = Field(default=300.0, gt=0, le=600, description="longest simulated time per job, s")
    max_wall_time_s: float = Field(default=3600.0, gt=0, description="longest wall time per job (worker), s")
    max_study_jobs: int = Field(default=2000, ge=1, description="hard limit of jobs per study, even confirmed")
    max_document_nodes: int = Field(
        default=DEFAULT_LIMITS.max_nodes, ge=100, description="YAML/JSON documents: most nodes, aliases expanded"
    )
    max_document_depth: int = Field(default=DEFAULT_LIMITS.max_depth, ge=8, description="YAML/JSON: deepest nesting")
    document_time_budget_s: float = Field(
        default=DEFAULT_LIMITS.time_budget_s, gt=0, le=60, description="seconds to parse and check one document"
    )

    @property
    def resolved_database_url(self) -> str:
        if self.database_url:
            return self.database_url
        return f"sqlite:///{self.storage_dir / 'telasto.db'}"

    @property
    def auth_required(self) -> bool:
        """Team mode: a non-local bind, a PostgreSQL database, or ``auth=required``; embedded mode needs no log-in."""
        if self.auth == "required":
            return True
        return self.host not in LOCAL_HOSTS or self.database_kind.startswith("postgres")

    @property
    def document_limits(self) -> DocumentLimits:
        return DocumentLimits(self.max_document_nodes, self.max_document_depth, self.document_time_budget_s)

    @property
    def database_kind(self) -> str:
        return self.resolved_database_url.split(":", 1)[0].split("+", 1)[0]


@lru_cache
def get_settings() -> Settings:
    return Settings()
