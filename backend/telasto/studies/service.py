"""Studies in the database: create (variants -> library revisions -> one job per variant x speed), extend,
cancel, and the study's view (progress as a whole + comparison).

Everything a user can get wrong is checked before the first job is queued: the spec, the base assembly, every
variant's changes against its template's declared parameters, the size limit, the job settings, and whether
each variant can be resolved into a rig at all. Access follows the session's ``telasto.auth.access.Scope``: a
study of a project the principal cannot read does not exist (404); creating, extending and cancelling need
the project's ``run`` action, and everything a study writes (revisions, jobs) goes to the study's project.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from datetime import UTC, datetime
from typing import Any

import telasto_jobs.interface as interface
from sqlalchemy import func, select
from sqlalchemy.orm import Session
from telasto_jobs.interface import JobCreate, JobError, JobQueue, check_end_time, runnable_project

from telasto.auth.access import RUN, bind_scope, scope_of
from telasto.db.models_studies import Study, StudyRun, StudyVariant
from telasto.jobs_glue import library_resolver
from telasto.studies import bridge
from telasto.studies.errors import (
    StudyConfirmError,
    StudyConflictError,
    StudyError,
    StudyForbiddenError,
    StudyInputError,
    StudyLimits,
    StudyNotFoundError,
)
from telasto.studies.queries import (  # the read side, re-exported: callers keep one entry point
    FINAL_STATES,
    comparison,
    get_study,
    list_studies,
    progress,
    run_records,
)
from telasto.studies.spec import RunSettings, StudySpec, VariantsExtension
from telasto.studies.variants import Variant, VariantError, check_size, drop_no_ops, expand, validate

__all__ = [
    "StudyConfirmError",
    "StudyConflictError",
    "StudyError",
    "StudyForbiddenError",
    "StudyInputError",
    "StudyLimits",
    "StudyNotFoundError",
    "cancel_study",
    "check_study",
    "comparison",
    "create_study",
    "extend_study",
    "get_study",
    "list_studies",
    "progress",
    "run_records",
    "FINAL_STATES",
]


@dataclass(frozen=True)
class _Planned:
    variant: Variant
    assembly: str
    revision: int


def job_request(assembly: str, revision: int, speed_kmh: float, settings: RunSettings) -> JobCreate:
    return JobCreate(
        assembly=assembly,
        revision=revision,
        speed_kmh=speed_kmh,
        end_time_s=settings.end_time_s,
        window_s=settings.window_s,
        solver=settings.solver,
        priority=settings.priority,
    )


def _prepare(
    store: bridge.SpecStore,
    base: bridge.BaseDesign,
    variants: Sequence[Variant],
    extra_materials: Sequence[str] = (),
) -> list[Variant]:
    """Validate every variant against the base's templates; drop changes that set the base's own value."""
    catalogue = bridge.catalogue(store, base)
    catalogue = replace(catalogue, materials=catalogue.materials | frozenset(extra_materials))
    try:
        validate(variants, catalogue)
    except VariantError as exc:
        raise StudyInputError(str(exc)) from exc
    return drop_no_ops(variants, catalogue)


def _materialise(store: bridge.SpecStore, base: bridge.BaseDesign, variants: Sequence[Variant]) -> list[_Planned]:
    """Create each variant's revisions in the library (the baseline is the base itself)."""
    drafts = []
    for variant in variants:
        try:
            drafts.append((variant, bridge.draft_variant(store, base, variant)))
        except ValueError as exc:
            raise StudyInputError(f"variant '{variant.name}': {exc}") from exc
    planned = []
    for variant, draft in drafts:
        try:
            name, revision = bridge.store_variant(store, base, draft)
        except ValueError as exc:
            raise StudyInputError(f"variant '{variant.name}': the library refused it: {exc}") from exc
        planned.append(_Planned(variant, name, revision))
    return planned


def _check_runnable(
    session: Session,
    planned: Sequence[_Planned],
    speeds: Sequence[float],
    settings: RunSettings,
    limits: StudyLimits,
) -> None:
    """Refuse before queuing when a variant cannot be resolved into a rig or the job settings are invalid."""
    try:
        check_end_time(settings.end_time_s, limits.max_end_time_s)
    except JobError as exc:
        raise StudyInputError(f"settings.{exc}") from exc
    for speed in speeds:
        try:
            interface.validate_sim_settings(job_request("x", 1, speed, settings).sim_settings())
        except (JobError, ValueError) as exc:
            raise StudyInputError(f"settings at {speed:g} km/h: {exc}") from exc
    for plan in planned:
        try:
            resolved = library_resolver(session, plan.assembly, plan.revision)
            _check_wrap(resolved.rig)
        except (JobError, ValueError) as exc:
            raise StudyInputError(f"variant '{plan.variant.name}': {exc}") from exc


def _check_wrap(rig_data: dict[str, Any]) -> None:
    """The track must wrap the variant's wheels (the worker would fail on it otherwise); ValueError if not.

    A full-vehicle rig (type 2/3) wraps its track system, as the worker does."""
    from telasto_jobs.interface import build_rig

    from telasto.sim.wrapper import wrap_track
    from telasto.sim_contract.vehicle_rig import VehicleRig

    rig = build_rig(rig_data)
    try:
        wrap_track(rig.track_system if isinstance(rig, VehicleRig) else rig)
    except ValueError as exc:
        raise ValueError(f"the track cannot be wrapped: {exc}") from exc


def _submit(
    session: Session,
    study: Study,
    planned: Sequence[_Planned],
    speeds: Sequence[float],
    user: str,
    queue: JobQueue | None,
) -> None:
    """Store the variants and queue their runs; a failure half-way cancels what was queued."""
    settings = RunSettings.model_validate(study.settings)
    position = len(study.variants)
    submitted: list[int] = []
    try:
        for offset, plan in enumerate(planned):
            row = _variant_row(study, plan, position + offset)
            session.flush()
            for speed in speeds:
                request = job_request(plan.assembly, plan.revision, speed, settings)
                job = interface.submit(session, request, user, queue=queue, resolver=library_resolver)
                submitted.append(job.id)
                session.add(StudyRun(study_id=study.id, variant_id=row.id, speed_kmh=float(speed), job_id=job.id))
        session.commit()
    except (JobError, ValueError) as exc:
        session.rollback()
        _cancel_jobs(session, submitted, user)
        raise StudyInputError(
            f"queuing failed, the {len(submitted)} job(s) already queued were cancelled: {exc}"
        ) from exc


def _variant_row(study: Study, plan: _Planned, position: int) -> StudyVariant:
    row = StudyVariant(
        position=position,
        name=plan.variant.name,
        source=plan.variant.source,
        changes=dict(plan.variant.changes),
        assembly=plan.assembly,
        assembly_revision=plan.revision,
    )
    study.variants.append(row)
    return row


def create_study(
    session: Session,
    spec: StudySpec,
    user: str,
    queue: JobQueue | None = None,
    store: bridge.SpecStore | None = None,
    limits: StudyLimits | None = None,
) -> Study:
    """Validate everything, create the variant revisions and queue one job per variant x speed. Commits."""
    limits = limits or StudyLimits.of()
    project_id = _runnable_project(session)
    store = store or library_store(session, user)
    variants = _expand(spec.variants, spec.grid, include_baseline=True)
    brought = _new_library_specs(store, spec.library)
    base = _load_base(store, spec.base.assembly, spec.base.revision)
    variants = _prepare(store, base, variants, [s.name for s in brought if s.type == "material"])
    runs_per_speed = 1 + (spec.uncertainty.samples if spec.uncertainty else 0)  # + the ensembles' runs
    fits = 2 * spec.uncertainty.samples if spec.uncertainty and spec.uncertainty.calibrate_to else 0  # 2 per sample
    total = len(variants) * len(spec.speeds_kmh) * runs_per_speed + fits
    _check_size(
        len(variants),
        len(spec.speeds_kmh) * runs_per_speed,
        spec.max_jobs,
        spec.confirm,
        limits.max_jobs,
        n_total=total,
    )
    for new_spec in brought:
        store.put(new_spec)
    planned = _materialise(store, base, variants)
    _check_runnable(session, planned, spec.speeds_kmh, spec.settings, limits)
    study = Study(
        project_id=project_id,
        name=spec.name,
        description=spec.description,
        base_assembly=base.assembly,
        base_revision=base.revision,
        spec=spec.model_dump(mode="json"),
        settings=spec.settings.model_dump(mode="json"),
        speeds_kmh=[float(s) for s in spec.speeds_kmh],
        created_by=user,
        created_at=datetime.now(UTC),
    )
    session.add(study)
    session.flush()
    _submit(session, study, planned, spec.speeds_kmh, user, queue)
    if spec.uncertainty is not None:  # issue 17.3: every variant on the baseline's samples (docs/uncertainty.md)
        from telasto.uncertainty.study import queue_study_ensembles

        variants_run = [(plan.variant.name, plan.assembly, plan.revision) for plan in planned]
        queue_study_ensembles(session, study, variants_run, spec.uncertainty, user, queue)
    return study


def check_study(session: Session, spec: StudySpec, user: str, store: bridge.SpecStore | None = None) -> dict[str, Any]:
    """What ``create_study`` would queue, without storing or queuing anything: the variants and the job count.

    Checks the spec, the base and every change against the templates (the rig and wrap checks need the
    variant revisions stored, so they run only when the study is created)."""
    store = store or library_store(session, user)
    variants = _expand(spec.variants, spec.grid, include_baseline=True)
    brought = _new_library_specs(store, spec.library)
    base = _load_base(store, spec.base.assembly, spec.base.revision)
    variants = _prepare(store, base, variants, [s.name for s in brought if s.type == "material"])
    n_jobs = len(variants) * len(spec.speeds_kmh)
    hard_limit = StudyLimits.of().max_jobs
    return {
        "over_hard_limit": n_jobs > hard_limit,
        "hard_limit": hard_limit,
        "name": spec.name,
        "base_assembly": base.assembly,
        "base_revision": base.revision,
        "variants": [v.name for v in variants],
        "speeds_kmh": [float(s) for s in spec.speeds_kmh],
        "n_variants": len(variants),
        "n_jobs": n_jobs,
        "max_jobs": spec.max_jobs,
        "confirm_required": n_jobs > spec.max_jobs and not spec.confirm,
        "library_new": [s.name for s in brought],
    }


def extend_study(
    session: Session,
    study_id: int,
    extension: VariantsExtension,
    user: str,
    queue: JobQueue | None = None,
    store: bridge.SpecStore | None = None,
    limits: StudyLimits | None = None,
) -> Study:
    """Add variants and/or speeds: new variants run at every speed, new speeds for every variant. Commits."""
    limits = limits or StudyLimits.of()
    study = _study_to_run(session, study_id)
    if study.cancelled_at is not None:
        raise StudyConflictError(f"study {study_id} was cancelled; create a new study instead of extending it")
    new_speeds = [float(s) for s in extension.speeds_kmh if float(s) not in study.speeds_kmh]
    known = {v.name for v in study.variants}
    variants = _expand(extension.variants, extension.grid, include_baseline=False)
    clash = [v.name for v in variants if v.name in known]
    if clash:
        raise StudyInputError(f"variant(s) {', '.join(clash)} already exist in study {study_id}")
    if not variants and not new_speeds:
        raise StudyInputError("nothing to add: give new variants, a grid or new speeds_kmh")
    store = store or library_store(session, user)
    base = _load_base(store, study.base_assembly, study.base_revision)
    variants = _prepare(store, base, variants)
    n_new = len(variants) * (len(study.speeds_kmh) + len(new_speeds)) + len(study.variants) * len(new_speeds)
    # counted, not len(study.runs): loading that collection now would leave it stale after the new runs
    n_runs = session.scalar(select(func.count()).select_from(StudyRun).where(StudyRun.study_id == study.id))
    n_total = n_new + int(n_runs or 0)
    _check_size(n_new, 1, int(study.spec.get("max_jobs", 500)), extension.confirm, limits.max_jobs, n_total)
    planned = _materialise(store, base, variants)
    speeds = [*study.speeds_kmh, *new_speeds]
    settings = RunSettings.model_validate(study.settings)
    _check_runnable(session, planned, speeds, settings, limits)
    if new_speeds:
        existing = [_Planned(_as_variant(v), v.assembly, v.assembly_revision) for v in study.variants]
        _submit_speeds(session, study, existing, new_speeds, user, queue)
    study.speeds_kmh = speeds
    study.spec = {
        **study.spec,
        "extensions": [*study.spec.get("extensions", []), extension.model_dump(mode="json")],
    }
    _submit(session, study, planned, speeds, user, queue)
    return study


def _submit_speeds(
    session: Session,
    study: Study,
    existing: Sequence[_Planned],
    speeds: Sequence[float],
    user: str,
    queue: JobQueue | None,
) -> None:
    settings = RunSettings.model_validate(study.settings)
    rows = {v.name: v for v in study.variants}
    for plan in existing:
        for speed in speeds:
            request = job_request(plan.assembly, plan.revision, speed, settings)
            job = interface.submit(session, request, user, queue=queue, resolver=library_resolver)
            session.add(
                StudyRun(study_id=study.id, variant_id=rows[plan.variant.name].id, speed_kmh=speed, job_id=job.id)
            )


def _as_variant(row: StudyVariant) -> Variant:
    source = row.source if row.source in ("baseline", "explicit", "grid") else "explicit"
    return Variant(row.name, dict(row.changes), source)  # type: ignore[arg-type]


def cancel_study(session: Session, study_id: int, user: str) -> Study:
    """Cancel every unfinished job of the study. Commits."""
    study = _study_to_run(session, study_id)
    _cancel_jobs(session, [run.job_id for run in study.runs], user)
    study.cancelled_at = study.cancelled_at or datetime.now(UTC)
    session.commit()
    return study


def _cancel_jobs(session: Session, job_ids: Sequence[int], user: str) -> None:
    for job_id in job_ids:
        try:
            if interface.get(session, job_id).state not in FINAL_STATES:
                interface.cancel(session, job_id, user)
        except JobError as exc:  # 409: it finished meanwhile, nothing to cancel
            if exc.status_code != 409:
                raise


def _study_to_run(session: Session, study_id: int) -> Study:
    """A study the principal may run jobs in; the session's scope moves to the study's project, so the
    variant revisions and jobs it adds belong there too."""
    study = get_study(session, study_id)
    scope = scope_of(session)
    if not scope.can(RUN, study.project_id):
        raise StudyForbiddenError(f"study {study_id}: {scope.user} cannot run jobs in its project")
    bind_scope(session, replace(scope, project_id=study.project_id, explicit=True))
    return study


def _runnable_project(session: Session) -> int:
    try:
        return runnable_project(session)
    except JobError as exc:
        raise (StudyForbiddenError if exc.status_code == 403 else StudyNotFoundError)(str(exc)) from exc


def library_store(session: Session, user: str) -> bridge.SpecStore:
    from telasto.studies.library_store import LibraryStore

    return LibraryStore(session, user)


def _new_library_specs(store: bridge.SpecStore, specs: Sequence[dict[str, Any]]) -> list[Any]:
    try:
        return bridge.missing_specs(store, specs)
    except ValueError as exc:
        raise StudyInputError(str(exc)) from exc


def _load_base(store: bridge.SpecStore, name: str, revision: int | None) -> bridge.BaseDesign:
    from telasto.library.resolve import MissingSpecError

    which = f"'{name}'" + (f" revision {revision}" if revision is not None else "")
    try:
        return bridge.load_base(store, name, revision)
    except (MissingSpecError, LookupError) as exc:
        raise StudyNotFoundError(f"base assembly {which}: {exc}") from exc
    except ValueError as exc:
        raise StudyInputError(f"base assembly {which}: {exc}") from exc


def _expand(variants: Sequence[Any], grid: Sequence[Any], include_baseline: bool) -> list[Variant]:
    try:
        return expand(variants, grid, include_baseline=include_baseline)
    except VariantError as exc:
        raise StudyInputError(str(exc)) from exc


def _check_size(
    n_variants: int, n_speeds: int, max_jobs: int, confirm: bool, hard_limit: int, n_total: int | None = None
) -> None:
    """The study's own ``max_jobs`` (confirm lifts it) and the server's hard limit (nothing lifts it)."""
    from telasto.studies.variants import StudySizeError

    total = n_variants * n_speeds if n_total is None else n_total
    if total > hard_limit:
        raise StudyInputError(f"n_jobs: {total} jobs is more than the {hard_limit} this server allows per study")
    try:
        check_size(n_variants, n_speeds, max_jobs, confirm)
    except StudySizeError as exc:
        raise StudyConfirmError(str(exc), n_variants * n_speeds, max_jobs) from exc
