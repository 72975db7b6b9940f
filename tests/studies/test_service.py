"""Studies through the real library service and job queue (SQLite, jobs run here by a stand-in runner)."""

from __future__ import annotations

import math

import pytest
from sqlalchemy.orm import Session, sessionmaker
from telasto.studies import service, views
from telasto.studies.spec import StudySpec, VariantsExtension
from telasto_jobs import interface
from telasto_jobs.queue import JobQueue
from testkit.stand_in import run_jobs

SPEC = {
    "name": "small",
    "base": {"assembly": "thesis-sled-type1"},
    "speeds_kmh": [10, 25],
    "settings": {"end_time_s": 1.0, "window_s": [0.5, 1.0]},
    "grid": [{"axis": "sprocket", "parameter": "sprocket.teeth", "values": [8, 9]}],
}


def _job_count(session: Session) -> int:
    return interface.list_jobs(session, limit=1)[1]


def test_create_run_and_compare(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    with sessions() as session:
        study = service.create_study(session, StudySpec.model_validate(SPEC), "alice", queue=queue)
        assert [v.name for v in study.variants] == ["baseline", "sprocket=9"]  # 8 = the base: dropped
        assert len(study.runs) == 4
        job_ids = [run.job_id for run in study.runs]
        assert views.study_view(session, study)["progress"]["state"] == "queued"
    assert run_jobs(sessions, job_ids) == ["succeeded"] * 4
    with sessions() as session:
        view = views.study_view(session, service.get_study(session, study.id))
    assert view["progress"] == {
        "state": "finished",
        "total": 4,
        "counts": {"succeeded": 4},
        "fraction": 1.0,
        "finished": 4,
    }
    rows = {(r["variant"], r["speed_kmh"]): r for r in view["comparison"]["rows"]}
    # the stand-in torque is proportional to the sprocket's pitch radius p / (2 sin(pi/N)) (plus 0.05 Nm per km/h)
    r8, r9 = (0.07264 / (2 * math.sin(math.pi / n)) / 0.092 for n in (8, 9))
    expected = 100 * ((10 * r9 + 0.5) / (10 * r8 + 0.5) - 1)
    assert rows[("sprocket=9", 10.0)]["torque_change_pct"] == pytest.approx(expected, rel=1e-6)
    assert rows[("sprocket=9", 10.0)]["significant"] is True
    assert view["comparison"]["ranking"][0]["variant"] == "baseline"
    assert view["url"] == f"/studies/{study.id}" and view["variants"][1]["assembly"].startswith("thesis-sled-type1.v")


def test_bad_variant_is_refused_before_anything_is_queued(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    bad = {**SPEC, "variants": [{"name": "huge", "changes": {"sprocket.teeth": 90}}]}
    with sessions() as session:
        with pytest.raises(service.StudyInputError, match="variant 'huge': sprocket.teeth: 90"):
            service.create_study(session, StudySpec.model_validate(bad), "alice", queue=queue)
        typo = {**SPEC, "variants": [{"name": "typo", "changes": {"sprocket.teth": 9}}]}
        with pytest.raises(service.StudyInputError, match="variant 'typo': sprocket.teth: .*no parameter 'teth'"):
            service.create_study(session, StudySpec.model_validate(typo), "alice", queue=queue)
        with pytest.raises(service.StudyNotFoundError, match="ghost"):
            service.create_study(session, StudySpec.model_validate({**SPEC, "base": {"assembly": "ghost"}}), "a")
        assert _job_count(session) == 0 and service.list_studies(session)[1] == 0


def test_size_limit_needs_confirm(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    big = {**SPEC, "max_jobs": 3}
    with sessions() as session:
        with pytest.raises(service.StudyInputError, match="4 jobs .* limit of 3.*confirm"):
            service.create_study(session, StudySpec.model_validate(big), "alice", queue=queue)
        assert _job_count(session) == 0
        study = service.create_study(session, StudySpec.model_validate({**big, "confirm": True}), "a", queue=queue)
        assert len(study.runs) == 4


def test_cancel_and_extend(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    with sessions() as session:
        study = service.create_study(session, StudySpec.model_validate(SPEC), "alice", queue=queue)
        extension = VariantsExtension.model_validate(
            {
                "variants": [{"name": "7T", "changes": {"sprocket.teeth": 7}}],
                "speeds_kmh": [50],
            }
        )
        study = service.extend_study(session, study.id, extension, "alice", queue=queue)
        assert sorted(study.speeds_kmh) == [10.0, 25.0, 50.0]
        assert len(study.runs) == 3 * 3
        with pytest.raises(service.StudyInputError, match="already exist"):
            service.extend_study(session, study.id, extension, "alice", queue=queue)
        first = study.runs[0].job_id
    run_jobs(sessions, [first])
    with sessions() as session:
        study = service.cancel_study(session, study.id, "alice")
        progress = views.study_view(session, study)["progress"]
        assert progress["state"] == "cancelled"
        assert progress["counts"] == {"succeeded": 1, "cancelled": 8}
        with pytest.raises(service.StudyConflictError):
            service.extend_study(session, study.id, extension, "alice", queue=queue)


def test_variant_that_cannot_wrap_is_refused(sessions: sessionmaker[Session], queue: JobQueue) -> None:
    short = {**SPEC, "variants": [{"name": "short-track", "changes": {"track.n_segments": 30}}]}
    with sessions() as session:
        with pytest.raises(service.StudyInputError, match="variant 'short-track': the track cannot be wrapped"):
            service.create_study(session, StudySpec.model_validate(short), "alice", queue=queue)
        assert _job_count(session) == 0 and service.list_studies(session)[1] == 0
