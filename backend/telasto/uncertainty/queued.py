"""Ensembles through the job queue (issue 17.2): every sample x speed is a job; a report from their summaries.

With a calibration, each sample first runs at the measured speed with two tensions (its nominal and 15 %
more); once both are done the tension that meets the measured torque is interpolated on that line (torque is
near linear in the tension, docs/validation.md) and the sample's runs are queued with it. The CLI re-fits by
a secant search to a tolerance instead; here one step, and the report shows each sample's achieved torque at
the measured speed when that speed is among the ensemble's. Reading the report moves a calibrated ensemble on
once its calibration runs are done (one request wins, by a conditional update).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import telasto_jobs.interface as interface
from sqlalchemy import update
from sqlalchemy.orm import Session
from telasto_jobs.interface import JobCreate, JobError, JobInputError, JobNotFoundError, ResolvedRun, utcnow

from telasto.auth.access import READ, RUN, scope_of
from telasto.calibrate import MIN_TENSION_N, with_track_tension
from telasto.db.models_jobs import FINAL_STATES, Job
from telasto.db.models_uncertainty import Ensemble
from telasto.library.canonical import combined_hash
from telasto.library.resolve import ResolutionError, resolve_assembly
from telasto.library.service import DatabaseSource
from telasto.library.specs.common import ValueRange
from telasto.library.to_rig import rig_from_resolved
from telasto.sim_contract.rig import Type1Rig
from telasto.uncertainty.predict import Calibration, RunPlan, SampleOutcome, build_tasks
from telasto.uncertainty.ranges import apply_values
from telasto.uncertainty.report import ensemble_report
from telasto.uncertainty.sampling import Dimension

SECOND_TENSION_FACTOR = 1.15
RUN_FIELDS = ("mean_torque_nm", "power_w", "mean_speed_kmh", "cpu_time_s", "cause", "steady")


def create_ensemble(session: Session, request: Any, user: str, queue: Any = None, max_jobs: int = 500) -> Ensemble:
    """Draw the samples and queue the first jobs (calibration runs, or every run); commits.

    ``request`` is an ``EnsembleCreate``. Refusals (unknown assembly, not type 1, too many jobs) come
    before anything is queued.
    """
    project_id = interface.runnable_project(session)
    source = DatabaseSource(session)
    try:
        resolved = resolve_assembly(source, request.assembly, request.revision)
    except ResolutionError as exc:
        raise JobNotFoundError(f"assembly {request.assembly!r}: {exc}") from exc
    if resolved.rig != "type1":
        raise JobInputError("assembly", f"ensembles run type-1 assemblies; {request.assembly!r} is {resolved.rig}")
    calibration = _calibration(request)
    _check_settings(request)
    n_jobs = request.samples * (len(request.speeds_kmh) + (2 if calibration else 0))
    if n_jobs > max_jobs:
        raise JobInputError("samples", f"{n_jobs} jobs is more than the {max_jobs} this server allows at once")
    plan = RunPlan(end_time_s=request.end_time_s, window_s=tuple(request.window_s))  # type: ignore[arg-type]
    try:
        dims, matrix, tasks = build_tasks(
            source, resolved, request.speeds_kmh, request.samples, request.seed, plan, calibration
        )
    except ValueError as exc:  # ResolutionError or a rig the sim refuses: the design, not a crash
        raise JobInputError("assembly", f"{request.assembly!r} cannot be sampled: {exc}") from exc
    ensemble = Ensemble(
        project_id=project_id,
        assembly=request.assembly,
        revision=resolved.revision,
        request=request.model_dump(mode="json"),
        dimensions=[_dim_dict(d) for d in dims],
        matrix=matrix.tolist(),
        stage="calibrating" if calibration else "running",
        runs=[],
        created_by=user,
        created_at=utcnow(),
    )
    session.add(ensemble)
    session.commit()
    runs: list[dict[str, Any]] = []
    try:
        for task in tasks:
            x0 = task.rig.tensioner.target_tension_n
            if calibration is not None:
                for tension in (x0, x0 * SECOND_TENSION_FACTOR):
                    runs.append(
                        _queue_run(
                            session,
                            ensemble,
                            task.rig,
                            task.index,
                            calibration.speed_kmh,
                            tension,
                            "calibration",
                            user,
                            queue,
                        )
                    )
            else:
                runs += [
                    _queue_run(session, ensemble, task.rig, task.index, s, x0, "run", user, queue)
                    for s in request.speeds_kmh
                ]
    except JobError:  # nothing half-made stays behind: cancel what was queued, drop the ensemble
        session.rollback()
        _withdraw(session, ensemble, runs, user)
        raise
    ensemble.runs = runs
    session.commit()
    return ensemble


def _check_settings(request: Any) -> None:
    """The server's end-time limit and the simulation's own settings check, for every speed (names the field)."""
    interface.check_end_time(request.end_time_s, None)
    for speed in request.speeds_kmh:
        body = JobCreate(
            assembly=request.assembly, speed_kmh=speed, end_time_s=request.end_time_s, window_s=tuple(request.window_s)
        )
        interface.validate_sim_settings(body.sim_settings())


def _withdraw(session: Session, ensemble: Ensemble, runs: Sequence[dict[str, Any]], user: str) -> None:
    for run in runs:
        try:
            interface.cancel(session, run["job_id"], user)
        except JobError:  # already final (a reused result): nothing to cancel
            session.rollback()
    session.delete(session.get(Ensemble, ensemble.id))
    session.commit()


def _calibration(request: Any) -> Calibration | None:
    target = request.calibrate_to
    return None if target is None else Calibration(speed_kmh=target.speed_kmh, torque_nm=target.torque_nm)


def _dim_dict(dim: Dimension) -> dict[str, Any]:
    return {"name": dim.name, "nominal": dim.nominal, **dim.span.model_dump(mode="json")}


def _dimension(data: dict[str, Any]) -> Dimension:
    span = ValueRange.model_validate({k: v for k, v in data.items() if k not in ("name", "nominal")})
    return Dimension(data["name"], data["nominal"], span)


def _queue_run(
    session: Session,
    ensemble: Ensemble,
    rig: Type1Rig,
    sample: int,
    speed: float,
    tension_n: float,
    phase: str,
    user: str,
    queue: Any,
) -> dict[str, Any]:
    """Queue one run of a sample rig at a tension; its hash covers the sample and the tension (reuse-safe)."""
    digest = combined_hash([rig.assembly_hash, f"track_tension_n={tension_n!r}"])
    run_rig = with_track_tension(rig, tension_n).model_copy(update={"assembly_hash": digest})
    resolved = ResolvedRun(rig=run_rig.model_dump(mode="json"), revision=ensemble.revision, assembly_hash=digest)
    body = ensemble.request
    end_time_s, window_s, solver = body["end_time_s"], tuple(body["window_s"]), body.get("solver")
    warm = body.get("warm_start")
    if warm is not None:  # continue from the variant's nominal steady state at this speed (sim/warm_start.py)
        start = end_time_s + warm["settle_s"]
        end_time_s, window_s = start + warm["average_s"], (start, start + warm["average_s"])
        source = {"from_rig": warm["from_rig"], "from_end_time_s": body["end_time_s"]}
        solver = {**(solver or {}), "warm_start": source}
    job_request = JobCreate(
        assembly=ensemble.assembly,
        revision=ensemble.revision,
        speed_kmh=speed,
        end_time_s=end_time_s,
        window_s=window_s,
        priority=body.get("priority", 0),
        solver=solver,
    )
    job = interface.submit(session, job_request, user, queue=queue, resolver=lambda *_: resolved)
    return {"sample": sample, "speed_kmh": speed, "phase": phase, "tension_n": tension_n, "job_id": job.id}


def get_ensemble(session: Session, ensemble_id: int) -> Ensemble:
    ensemble = session.get(Ensemble, ensemble_id, populate_existing=True)
    if ensemble is None or not scope_of(session).can(READ, ensemble.project_id):
        raise JobNotFoundError(f"ensemble {ensemble_id} does not exist")
    return ensemble


def _jobs(session: Session, runs: Sequence[dict[str, Any]]) -> dict[int, Job]:
    ids = [run["job_id"] for run in runs]
    return {job.id: job for job in session.query(Job).filter(Job.id.in_(ids)).populate_existing()} if ids else {}


def advance(session: Session, ensemble: Ensemble, user: str, queue: Any = None) -> None:
    """Once every calibration run is final: interpolate each sample's tension and queue its runs. Commits.

    Only a reader who may run jobs moves it on (the jobs are the creator's, ``submitted_by``). A study's
    ensembles move on together (``uncertainty.study.advance_study``): the variants reuse the baseline's fits."""
    if ensemble.study_id is not None:
        from telasto.db.models_studies import Study
        from telasto.uncertainty.study import advance_study

        study = session.get(Study, ensemble.study_id)
        if study is not None:
            advance_study(session, study, user, queue)
        return
    fits = calibration_fits(session, ensemble)
    if fits is None or not claim(session, ensemble, "calibrating", "running"):
        return
    runs = list(ensemble.runs)
    for index, rig in enumerate(sample_rigs(session, ensemble)):
        tension = fits[index]
        if tension is not None:
            runs += [
                _queue_run(session, ensemble, rig, index, s, tension, "run", ensemble.created_by, queue)
                for s in ensemble.request["speeds_kmh"]
            ]
    ensemble.runs = runs
    session.commit()


def calibration_fits(session: Session, ensemble: Ensemble) -> list[float | None] | None:
    """Each sample's fitted tension (N; None where its fit failed) once every calibration run is final and the
    reader may run jobs; None before (or for a reader who may not move it on)."""
    if ensemble.stage != "calibrating" or not scope_of(session).can(RUN, ensemble.project_id):
        return None
    jobs = _jobs(session, ensemble.runs)
    if any(jobs[run["job_id"]].state not in FINAL_STATES for run in ensemble.runs):
        return None
    target = ensemble.request["calibrate_to"]["torque_nm"]
    return [
        fitted_tension(_calibration_points(ensemble.runs, jobs, index), target) for index in range(len(ensemble.matrix))
    ]


def claim(session: Session, ensemble: Ensemble, stage: str, new_stage: str) -> bool:
    """Move the ensemble from ``stage`` to ``new_stage`` by a conditional update; False if another request did."""
    claimed = session.execute(
        update(Ensemble).where(Ensemble.id == ensemble.id, Ensemble.stage == stage).values(stage=new_stage)
    )
    session.commit()
    session.refresh(ensemble)
    return getattr(claimed, "rowcount", 0) == 1


def sample_rigs(session: Session, ensemble: Ensemble) -> list[Type1Rig]:
    """The sample rigs again, from the pinned revision and the stored matrix (no redraw)."""
    resolved = resolve_assembly(DatabaseSource(session), ensemble.assembly, ensemble.revision)
    names = [d["name"] for d in ensemble.dimensions]
    held = set(ensemble.request.get("held") or ())
    return [
        rig_from_resolved(apply_values(resolved, {n: v for n, v in zip(names, row, strict=True) if n not in held}))
        for row in ensemble.matrix
    ]


def _calibration_points(runs: Sequence[dict[str, Any]], jobs: dict[int, Job], sample: int) -> list[tuple[float, float]]:
    points = []
    for run in runs:
        job = jobs[run["job_id"]]
        if run["phase"] == "calibration" and run["sample"] == sample and job.state == "succeeded":
            torque = (job.summary or {}).get("mean_torque_nm")
            if torque is not None:
                points.append((float(run["tension_n"]), float(torque)))
    return points


def fitted_tension(points: Sequence[tuple[float, float]], target_nm: float) -> float | None:
    """The tension (N) where the line through two (tension, torque) points meets the target; None if none."""
    if len(points) != 2 or points[0][0] == points[1][0]:
        return None
    (xa, ta), (xb, tb) = points
    slope = (tb - ta) / (xb - xa)
    if not slope > 0:
        return None
    return max(xb + (target_nm - tb) / slope, MIN_TENSION_N)


def _outcomes(ensemble: Ensemble, jobs: dict[int, Job]) -> list[SampleOutcome]:
    outcomes = [SampleOutcome(index) for index in range(len(ensemble.matrix))]
    calibrated = ensemble.request.get("calibrate_to") is not None
    for run in ensemble.runs:
        job = jobs[run["job_id"]]
        outcome = outcomes[run["sample"]]
        if run["phase"] == "calibration":
            summary = job.summary or {}
            if job.state == "succeeded" and summary.get("mean_torque_nm") is not None:
                outcome.calibration_trace.append((run["tension_n"], float(summary["mean_torque_nm"])))
            continue
        if calibrated:
            outcome.fitted_tension_n = run["tension_n"]
        if job.state in FINAL_STATES:
            summary = job.summary or {}
            outcome.runs[run["speed_kmh"]] = {"status": job.state, **{k: summary.get(k) for k in RUN_FIELDS}}
    for outcome in outcomes:
        if calibrated and ensemble.stage == "running" and outcome.fitted_tension_n is None:
            outcome.error = f"calibration: no tension from {outcome.calibration_trace or 'failed runs'}"
    return outcomes


def report(session: Session, ensemble: Ensemble) -> dict[str, Any]:
    """The ensemble's answer so far (``ensemble_report``) with its job counts and stage."""
    jobs = _jobs(session, ensemble.runs)
    states: dict[str, int] = {}
    for job in jobs.values():
        states[job.state] = states.get(job.state, 0) + 1
    body = ensemble.request
    pending = sum(1 for run in ensemble.runs if jobs[run["job_id"]].state not in FINAL_STATES)
    expected = len(ensemble.matrix) * len(body["speeds_kmh"])
    header = {
        "id": ensemble.id,
        "assembly": ensemble.assembly,
        "revision": ensemble.revision,
        "samples": body["samples"],
        "seed": body["seed"],
        "calibrate_to": body.get("calibrate_to"),
        "end_time_s": body["end_time_s"],
        "window_s": body["window_s"],
        "stage": ensemble.stage,
        "jobs": states,
        "complete": ensemble.stage == "running" and pending == 0,
        "runs_expected": expected,
        "created_by": ensemble.created_by,
        "runs": ensemble.runs,
    }
    dims = [_dimension(d) for d in ensemble.dimensions]
    matrix = np.asarray(ensemble.matrix, dtype=float).reshape(len(ensemble.matrix), len(dims))
    outcomes = _outcomes(ensemble, jobs)
    result = ensemble_report(header, dims, matrix, outcomes, body["speeds_kmh"], body.get("include_unsteady", False))
    for entry in result["speeds"]:  # runs still queued or running are pending, not failed
        waiting = sum(1 for o in outcomes if entry["speed_kmh"] not in o.runs and o.error is None)
        entry["n_pending"] = waiting
        entry["n_failed"] -= waiting
    return result
