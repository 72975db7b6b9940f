"""The local backend: the database and queue of this machine's settings, through the same services and
views the API routers call, so its answers are the API's JSON. Each database is prepared (migrated and
seeded, ``telasto.library.seed.prepare_database``) on first use."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Literal

from sqlalchemy.orm import Session, sessionmaker

from telasto.cli.errors import CliError
from telasto.config import get_settings

KIND_CHOICES = ("templates", "subsystems", "assemblies", "materials")
LOCAL_JOB_USER = "local"


def prepared_url() -> str:
    """The settings' database URL, migrated and seeded; a CliError when it cannot be opened."""
    from telasto.library.seed import prepare_database

    settings = get_settings()
    url = settings.resolved_database_url
    try:
        prepare_database(url)
    except Exception as exc:  # an unreachable or broken database is a user-facing error
        raise CliError(f"database {settings.database_kind}: {type(exc).__name__}: {exc}") from exc
    return url


def job_sessions() -> sessionmaker[Session]:
    from telasto_jobs.interface import make_session_factory

    return make_session_factory(prepared_url())


def library_session(project: str | None = None) -> Session:
    """A session on the prepared database; scoped to ``project`` (as the administrator) when given."""
    from telasto.db.session import make_engine, session_factory

    session = session_factory(make_engine(prepared_url()))()
    if project is not None:
        _bind_project(session, project)
    return session


def _bind_project(session: Session, project: str) -> None:
    """Scope ``session`` to ``project`` for the administrator (who may read and write every project)."""
    from telasto.auth import service as auth_service
    from telasto.auth.access import SYSTEM_SCOPE, bind_scope

    scope = auth_service.scope_for(session, SYSTEM_SCOPE.principal, project)
    session.rollback()  # the look-up must not hold a transaction open
    if scope.project_id is None:
        session.close()
        raise CliError(f"--project: no project named '{project[:120]}'")
    bind_scope(session, scope)


@contextmanager
def _service_errors() -> Iterator[None]:
    """Library, queue and study refusals as CLI errors naming the field."""
    from telasto_jobs.interface import JobError

    from telasto.errors import describe
    from telasto.library.errors import LibraryError
    from telasto.safe_docs import DocumentLimitError
    from telasto.studies.measured import MeasurementError
    from telasto.studies.measurement_service import MeasurementNotFoundError
    from telasto.studies.service import StudyError

    try:
        yield
    except LibraryError as exc:
        raise CliError(describe(exc.problems)) from exc
    except DocumentLimitError as exc:
        raise CliError(f"document refused: {exc.message}") from exc
    except (StudyError, JobError, MeasurementError, MeasurementNotFoundError) as exc:
        raise CliError(str(exc)) from exc


def _job_json(job: Any) -> dict[str, Any]:
    from telasto_jobs import interface

    return interface.to_public(job).model_dump(mode="json")


def _study_json(view: dict[str, Any], schema: Any) -> dict[str, Any]:
    result: dict[str, Any] = schema.model_validate(view).model_dump(mode="json")
    return result


class LocalBackend:
    """Jobs, library and studies on this machine's database (the server need not run)."""

    where = "local"

    def __init__(self) -> None:
        self._sessions: sessionmaker[Session] | None = None

    def sessions(self) -> sessionmaker[Session]:
        if self._sessions is None:
            self._sessions = job_sessions()
        return self._sessions

    def submit_job(self, request: dict[str, Any]) -> dict[str, Any]:
        from telasto_jobs import interface
        from telasto_jobs.interface import JobCreate

        from telasto.jobs_glue import library_resolver

        with self.sessions()() as session, _service_errors():
            job = interface.submit(session, JobCreate(**request), LOCAL_JOB_USER, resolver=library_resolver)
            return _job_json(job)

    def get_job(self, job_id: int) -> dict[str, Any]:
        from telasto_jobs import interface

        with self.sessions()() as session, _service_errors():
            return _job_json(interface.get(session, job_id))

    def list_jobs(self, state: str | None, assembly: str | None, user: str | None, limit: int) -> dict[str, Any]:
        from telasto_jobs import interface

        with self.sessions()() as session, _service_errors():
            jobs, total = interface.list_jobs(session, state, assembly, user, limit)
            return {"items": [_job_json(job) for job in jobs], "total": total}

    def cancel_job(self, job_id: int) -> dict[str, Any]:
        from telasto_jobs import interface

        with self.sessions()() as session, _service_errors():
            return _job_json(interface.cancel(session, job_id, LOCAL_JOB_USER))

    def run_inline(self, job_id: int) -> None:
        from telasto_jobs.interface import execute_job

        from telasto.jobs_glue import simulate_runner

        execute_job(job_id, self.sessions(), simulate_runner)

    def list_specs(self, kind: str, q: str | None, template: str | None, project: str | None) -> dict[str, Any]:
        from telasto.api.routers.library import public
        from telasto.api.schemas_library import SpecPage
        from telasto.library import service

        with library_session(project) as session, _service_errors():
            page = service.list_latest(session, kind, 500, 0, q, template)
            return SpecPage(items=[public(row) for row in page.items], total=page.total).model_dump(mode="json")

    def export_spec(self, kind: str | None, name: str, fmt: str, revision: int | None, project: str | None) -> str:
        from telasto.library import exchange

        file_format: Literal["yaml", "json"] = "json" if fmt == "json" else "yaml"
        with library_session(project) as session, _service_errors():
            text: str = exchange.export_text(session, kind or _find_kind(session, name), name, file_format, revision)
            return text

    def import_specs(self, data: bytes, user: str, project: str | None) -> dict[str, Any]:
        from telasto.api.schemas_library import ImportedItem, ImportResult
        from telasto.config import get_settings
        from telasto.library import exchange

        with library_session(project) as session, _service_errors():  # bounded by the document limits
            read = exchange.read_specs(data, get_settings().document_limits)
            outcomes = exchange.import_specs(session, read, user)
        return ImportResult(items=[ImportedItem(**o.__dict__) for o in outcomes]).model_dump(mode="json")

    @contextmanager
    def study_session(self) -> Iterator[Session]:
        with self.sessions()() as session, _service_errors():
            yield session

    def create_study(self, spec: Any, text: bytes, user: str) -> dict[str, Any]:
        del text  # the remote backend sends the file as written; here the validated spec is enough
        from telasto.api.schemas_studies import StudyPublic
        from telasto.studies import service, views

        with self.study_session() as session:
            study = service.create_study(session, spec, user)
            return _study_json(views.study_view(session, study), StudyPublic)

    def get_study(self, study_id: int, k: float = 1.0) -> dict[str, Any]:
        from telasto.api.schemas_studies import StudyPublic
        from telasto.studies import service, views

        with self.study_session() as session:
            return _study_json(views.study_view(session, service.get_study(session, study_id), k), StudyPublic)

    def list_studies(self, limit: int) -> dict[str, Any]:
        from telasto.api.schemas_studies import StudyList
        from telasto.studies import service, views

        with self.study_session() as session:
            studies, total = service.list_studies(session, limit=limit)
            view = {"items": [views.study_summary(session, s) for s in studies], "total": total}
            return _study_json(view, StudyList)

    def cancel_study(self, study_id: int, user: str) -> dict[str, Any]:
        from telasto.api.schemas_studies import StudyPublic
        from telasto.studies import service, views

        with self.study_session() as session:
            return _study_json(views.study_view(session, service.cancel_study(session, study_id, user)), StudyPublic)

    def comparison_text(self, study_id: int, fmt: str) -> str:
        import json

        from fastapi.encoders import jsonable_encoder

        from telasto.studies import service
        from telasto.studies.compare import to_csv

        with self.study_session() as session:
            study = service.get_study(session, study_id)
            table = service.comparison(study, service.run_records(session, study))
        return to_csv(table) if fmt == "csv" else json.dumps(jsonable_encoder(table.to_dict()), allow_nan=False)


def _find_kind(session: Session, name: str) -> str:
    from telasto.library import service
    from telasto.library.errors import NotFoundError

    found = []
    for kind in KIND_CHOICES:
        try:
            service.get_revision(session, kind, name)
            found.append(kind)
        except NotFoundError:
            continue
    return _one_kind(found, name)


def _one_kind(found: list[str], name: str) -> str:
    if not found:
        raise CliError(f"NAME: nothing named '{name}'")
    if len(found) > 1:
        raise CliError(f"NAME: '{name}' exists as {' and '.join(found)}; give --kind")
    return found[0]
