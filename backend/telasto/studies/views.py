"""The JSON a client sees of a study (progress, variants, comparison, links) and of a validation."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import telasto_jobs.interface as interface
from sqlalchemy.orm import Session
from telasto_jobs.interface import as_utc

from telasto.db.models_studies import Study
from telasto.studies import measurement_service as measurements
from telasto.studies import service


def page_url(study_id: int) -> str:
    return f"/studies/{study_id}"


def study_summary(session: Session, study: Study, records: Sequence[Any] | None = None) -> dict[str, Any]:
    records = service.run_records(session, study) if records is None else records
    return {
        "id": study.id,
        "name": study.name,
        "description": study.description,
        "base_assembly": study.base_assembly,
        "base_revision": study.base_revision,
        "speeds_kmh": list(study.speeds_kmh),
        "n_variants": len(study.variants),
        "created_by": study.created_by,
        "created_at": as_utc(study.created_at),
        "cancelled_at": as_utc(study.cancelled_at),
        "progress": service.progress(study, [job for _, job in records]),
        "url": page_url(study.id),
    }


def study_view(session: Session, study: Study, significance_k: float = 1.0) -> dict[str, Any]:
    """Everything the study page needs: summary, variants with their job ids, the comparison, links."""
    records = service.run_records(session, study)
    jobs_of: dict[int, dict[str, int]] = {}
    for run, job in records:
        jobs_of.setdefault(run.variant_id, {})[f"{run.speed_kmh:g}"] = int(job.id)
    variants = [
        {
            "name": v.name,
            "source": v.source,
            "changes": dict(v.changes),
            "assembly": v.assembly,
            "assembly_revision": v.assembly_revision,
            "jobs": jobs_of.get(v.id, {}),
        }
        for v in study.variants
    ]
    base = f"/api/studies/{study.id}"
    return {
        **study_summary(session, study, records),
        "settings": dict(study.settings),
        "variants": variants,
        "comparison": service.comparison(study, records, significance_k).to_dict(),
        "links": {
            "self": base,
            "page": page_url(study.id),
            "csv": f"{base}/comparison.csv",
            "json": f"{base}/comparison.json",
            "cancel": f"{base}/cancel",
            "extend": f"{base}/variants",
        },
    }


def validation(
    session: Session,
    measurement_id: int,
    job_ids: Sequence[int],
    study_id: int | None,
    windows_s: Sequence[tuple[float, float]],
) -> dict[str, Any]:
    """Errors of runs (given jobs and/or all runs of a study) against a stored measurement."""
    row = measurements.get_measurement(session, measurement_id)
    points = measurements.measured_points(row, list(windows_s) or None)
    variant_of: dict[int, str] = {}
    ids = list(job_ids)
    if study_id is not None:
        study = service.get_study(session, study_id)
        for run in study.runs:
            variant_of[run.job_id] = run.variant.name
            if run.job_id not in ids:
                ids.append(run.job_id)
    runs = []
    for job_id in ids:
        job = interface.get(session, job_id)
        speed = (job.settings or {}).get("speed_kmh")
        summary = job.summary
        runs.append(measurements.RunForValidation(job.id, job.state, None if speed is None else float(speed), summary))
    results = measurements.validate_runs(points, runs)
    for entry in results:
        if entry["job_id"] in variant_of:
            entry["variant"] = variant_of[entry["job_id"]]
    return {"measurement_id": row.id, "measured": [p.__dict__ for p in points], "runs": results}
