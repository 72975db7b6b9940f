"""``/api/ensembles``: queue a calibrated ensemble of the type-1 rig and read its report (docs/uncertainty.md).

Thin: parse, call ``telasto.uncertainty.queued``, shape the answer; queue errors become 4xx naming the field.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from fastapi.encoders import jsonable_encoder

from telasto.api.deps import CurrentUser, SessionDep, SettingsDep, SubmissionRate
from telasto.api.one_hop import OneHopRoute
from telasto.api.routers.studies import QueueDep
from telasto.api.schemas_common import IdPath
from telasto.api.schemas_ensembles import EnsembleCreate, EnsemblePublic
from telasto.api.schemas_errors import SUBMIT, errors
from telasto.studies.queries import get_study
from telasto.uncertainty import queued
from telasto.uncertainty import study as study_robust

router = APIRouter(tags=["ensembles"], route_class=OneHopRoute)


def _public(report: dict[str, Any]) -> EnsemblePublic:
    return EnsemblePublic(
        id=int(report["id"]), stage=str(report["stage"]), complete=bool(report["complete"]), report=report
    )


@router.post(
    "/api/ensembles", status_code=202, response_model=EnsemblePublic, dependencies=[SubmissionRate], responses=SUBMIT
)
def create_ensemble(
    body: EnsembleCreate, session: SessionDep, user: CurrentUser, settings: SettingsDep, queue: QueueDep
) -> EnsemblePublic:
    """Draw the samples and queue their runs (calibration runs first when ``calibrate_to`` is given)."""
    ensemble = queued.create_ensemble(session, body, user, queue=queue, max_jobs=settings.max_study_jobs)
    return _public(queued.report(session, ensemble))


@router.get("/api/ensembles/{ensemble_id}", response_model=EnsemblePublic, responses=errors(404, 409, 422))
def read_ensemble(ensemble_id: IdPath, session: SessionDep, user: CurrentUser, queue: QueueDep) -> EnsemblePublic:
    """The report so far; a calibrated ensemble whose calibration runs are done queues its runs here."""
    ensemble = queued.get_ensemble(session, ensemble_id)
    queued.advance(session, ensemble, user, queue=queue)
    return _public(queued.report(session, ensemble))


@router.get("/api/studies/{study_id:int}/robust", responses=errors(404, 409, 422))
def robust_comparison(study_id: IdPath, session: SessionDep, user: CurrentUser, queue: QueueDep) -> dict[str, Any]:
    """A study with ``uncertainty``: per variant and speed the paired power change, P(cheaper), the ranking.

    With ``calibrate_to``, a read after the baseline's calibration runs queues every sample run here."""
    study = get_study(session, study_id)
    study_robust.advance_study(session, study, user, queue=queue)
    return jsonable_encoder(study_robust.robust_comparison(session, study))
