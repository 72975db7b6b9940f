"""The read side of studies: one study, the list, its runs with their jobs, progress and comparison.

Access follows the session's ``telasto.auth.access.Scope``: a study of a project the principal cannot read does
not exist (404).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import telasto_jobs.interface as interface
from sqlalchemy import func, select
from sqlalchemy.orm import Session

from telasto.auth.access import READ, scope_of
from telasto.db.models_studies import Study, StudyRun
from telasto.studies.compare import Comparison, RunRecord, compare
from telasto.studies.errors import StudyNotFoundError

FINAL_STATES = frozenset({"succeeded", "failed", "diverged", "cancelled"})


def get_study(session: Session, study_id: int) -> Study:
    """The study, if it exists and the session's principal may read its project (404 otherwise)."""
    study = session.get(Study, study_id)
    if study is None or not scope_of(session).can(READ, study.project_id):
        raise StudyNotFoundError(f"study {study_id} does not exist")
    return study


def list_studies(session: Session, limit: int = 50, offset: int = 0) -> tuple[list[Study], int]:
    """Studies of the named project, else of every project the principal can read; newest first."""
    scope = scope_of(session)
    if scope.explicit and scope.project_id is None:
        raise StudyNotFoundError(f"project: no project named '{scope.project_name}'")
    readable = [scope.project_id] if scope.explicit and scope.project_id else scope.readable()
    where = [Study.project_id.in_(readable)] if readable is not None else []
    total = int(session.execute(select(func.count()).select_from(Study).where(*where)).scalar_one())
    page = session.execute(select(Study).where(*where).order_by(Study.id.desc()).limit(limit).offset(offset)).scalars()
    return list(page), total


def run_records(session: Session, study: Study) -> list[tuple[StudyRun, Any]]:
    """Each run with its job row (through the jobs interface)."""
    return [(run, interface.get(session, run.job_id)) for run in study.runs]


def progress(study: Study, jobs: Sequence[Any]) -> dict[str, Any]:
    """The study's progress as a whole: counts per state and the mean job progress."""
    counts: dict[str, int] = {}
    for job in jobs:
        counts[job.state] = counts.get(job.state, 0) + 1
    finished = sum(counts.get(s, 0) for s in FINAL_STATES)
    fraction = (
        sum(1.0 if j.state in FINAL_STATES else float(j.progress or 0) for j in jobs) / len(jobs) if jobs else 1.0
    )
    if study.cancelled_at is not None:
        state = "cancelled"
    elif finished == len(jobs):
        state = "finished"
    else:
        state = "running" if counts.get("running") or finished else "queued"
    return {"state": state, "total": len(jobs), "counts": counts, "fraction": fraction, "finished": finished}


def comparison(study: Study, records: Sequence[tuple[StudyRun, Any]], significance_k: float = 1.0) -> Comparison:
    runs = [RunRecord(run.variant.name, run.speed_kmh, job.state, job.summary, str(job.id)) for run, job in records]
    return compare(runs, [v.name for v in study.variants], study.speeds_kmh, significance_k=significance_k)
