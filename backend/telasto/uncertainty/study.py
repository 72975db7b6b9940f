"""Robust study comparisons (issue 17.3): every variant on the baseline's samples, judged sample by sample.

The baseline's ranged estimates are drawn once (Latin hypercube); each variant runs every sample with the
same values (common random numbers), except the values the variant sets itself (its own change wins) or
no longer has (e.g. a replaced material). For each variant and speed the change in power at equal track
speed - energy per distance - is reported with its 90 % interval and the probability that the variant costs
less; the ranking is by that power change, not by torque (a larger sprocket needs more torque for less power).

With ``calibrate_to`` the tension is not sampled: each baseline sample first runs at the measured speed at two
tensions, its tension is interpolated to the measured torque (``queued.fitted_tension``), and the baseline and
every variant run that sample with that tension - the calibration constrains the sled's unknowns, not the
design. A variant that sets the tension itself keeps its own. Until the fits are in, the variants' ensembles
wait (stage ``waiting``); reading the robust comparison (or an ensemble of the study) moves them on.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from sqlalchemy.orm import Session
from telasto_jobs.interface import utcnow

from telasto.db.models_jobs import FINAL_STATES, Job
from telasto.db.models_studies import Study
from telasto.db.models_uncertainty import Ensemble
from telasto.library.resolve import ResolvedAssembly, resolve_assembly
from telasto.library.service import DatabaseSource
from telasto.library.to_rig import rig_from_resolved
from telasto.studies.spec import UncertaintySpec
from telasto.uncertainty.ensemble import band, paired_change
from telasto.uncertainty.predict import TENSION_PATH
from telasto.uncertainty.queued import (
    SECOND_TENSION_FACTOR,
    _dim_dict,
    _jobs,
    _queue_run,
    calibration_fits,
    claim,
    sample_rigs,
)
from telasto.uncertainty.ranges import ensemble_dimensions, ranged_values
from telasto.uncertainty.report import usable
from telasto.uncertainty.sampling import Dimension, latin_hypercube
from telasto.uncertainty.sensitivity import rank_influences

BASELINE = "baseline"
TOP_DRIVERS = 5
FITTED_TENSION = "fitted track_tension_n"


def held_by_variant(
    source: DatabaseSource, base: ResolvedAssembly, variant: ResolvedAssembly, dims: Sequence[Dimension]
) -> list[str]:
    """Sampled values the variant keeps at its own number: it changed them, or it has no such value."""
    own = {dim.name: dim.nominal for dim in ranged_values(source, variant)}
    return [dim.name for dim in dims if dim.name not in own or own[dim.name] != dim.nominal]


def queue_study_ensembles(
    session: Session,
    study: Study,
    variants: Sequence[tuple[str, str, int]],
    spec: UncertaintySpec,
    user: str,
    queue: Any = None,
) -> list[Ensemble]:
    """One ensemble per (variant name, assembly, revision), all on one sample matrix; queues and commits.

    Without a calibration every run is queued now; with one only the baseline's calibration runs."""
    source = DatabaseSource(session)
    base = resolve_assembly(source, study.base_assembly, study.base_revision)
    calibrated = spec.calibrate_to is not None
    fitted = frozenset({TENSION_PATH}) if calibrated else frozenset()  # fitted per sample, not sampled
    dims = ensemble_dimensions(source, base, rig_from_resolved, fitted)
    matrix = latin_hypercube(dims, spec.samples, spec.seed)
    ensembles = []
    for name, assembly, revision in variants:
        resolved = resolve_assembly(source, assembly, revision)
        held = held_by_variant(source, base, resolved, dims)
        if calibrated and _sets_own_tension(source, base, resolved):
            held.append(TENSION_PATH)
        stage = "running" if not calibrated else "calibrating" if name == BASELINE else "waiting"
        ensemble = Ensemble(
            project_id=study.project_id,
            assembly=assembly,
            revision=revision,
            request=_request(study, spec, (assembly, revision), resolved, held),
            dimensions=[_dim_dict(d) for d in dims],
            matrix=matrix.tolist(),
            stage=stage,
            runs=[],
            created_by=user,
            created_at=utcnow(),
            study_id=study.id,
            variant=name,
        )
        session.add(ensemble)
        session.commit()
        ensemble.runs = _first_runs(session, ensemble, queue)
        session.commit()
        ensembles.append(ensemble)
    return ensembles


def _request(
    study: Study, spec: UncertaintySpec, name: tuple[str, int], resolved: ResolvedAssembly, held: list[str]
) -> dict[str, Any]:
    settings = study.settings
    warm = None
    if spec.warm_start is not None:  # the variant's own nominal rig gives the steady state (same topology)
        warm = {
            **spec.warm_start.model_dump(mode="json"),
            "from_rig": rig_from_resolved(resolved).model_dump(mode="json"),
        }
    return {
        "assembly": name[0],
        "revision": name[1],
        "speeds_kmh": list(study.speeds_kmh),
        "warm_start": warm,
        "samples": spec.samples,
        "seed": spec.seed,
        "include_unsteady": False,
        "calibrate_to": None if spec.calibrate_to is None else spec.calibrate_to.model_dump(mode="json"),
        "end_time_s": settings["end_time_s"],
        "window_s": settings["window_s"],
        "priority": settings.get("priority", 0),
        "solver": settings.get("solver"),
        "held": held,
    }


def _first_runs(session: Session, ensemble: Ensemble, queue: Any) -> list[dict[str, Any]]:
    """Every run (no calibration), the baseline's two calibration runs per sample, or nothing (waiting)."""
    if ensemble.stage == "waiting":
        return []
    user, runs = ensemble.created_by, []
    target = ensemble.request["calibrate_to"]
    for index, rig in enumerate(sample_rigs(session, ensemble)):
        x0 = rig.tensioner.target_tension_n
        if target is not None:
            runs += [
                _queue_run(session, ensemble, rig, index, target["speed_kmh"], x, "calibration", user, queue)
                for x in (x0, x0 * SECOND_TENSION_FACTOR)
            ]
        else:
            runs += [
                _queue_run(session, ensemble, rig, index, speed, x0, "run", user, queue)
                for speed in ensemble.request["speeds_kmh"]
            ]
    return runs


def _sets_own_tension(source: DatabaseSource, base: ResolvedAssembly, variant: ResolvedAssembly) -> bool:
    """True when the variant's static track tension differs from the baseline's (or it has none)."""

    def tension(resolved: ResolvedAssembly) -> float | None:
        return next((d.nominal for d in ranged_values(source, resolved) if d.name == TENSION_PATH), None)

    return tension(variant) is None or tension(variant) != tension(base)


def advance_study(session: Session, study: Study, user: str, queue: Any = None) -> None:
    """Once the baseline's calibration runs are final: queue the baseline's and every variant's runs, each
    sample at the baseline sample's fitted tension (a variant holding its own tension keeps it). Commits;
    a no-op before, for a reader who may not run jobs, and for the request that loses the claim."""
    ensembles = {e.variant: e for e in session.query(Ensemble).filter(Ensemble.study_id == study.id)}
    base = ensembles.get(BASELINE)
    if base is None:
        return
    fits = calibration_fits(session, base)
    if fits is None or not claim(session, base, "calibrating", "running"):
        return
    for ensemble in [base] + [e for name, e in ensembles.items() if name != BASELINE]:
        if ensemble is not base and not claim(session, ensemble, "waiting", "running"):
            continue
        held = set(ensemble.request.get("held") or ())
        runs = list(ensemble.runs)
        for index, rig in enumerate(sample_rigs(session, ensemble)):
            tension = rig.tensioner.target_tension_n if TENSION_PATH in held else fits[index]
            if tension is not None:
                runs += [
                    _queue_run(session, ensemble, rig, index, speed, tension, "run", ensemble.created_by, queue)
                    for speed in ensemble.request["speeds_kmh"]
                ]
        ensemble.runs = runs
        session.commit()


def _per_sample(ensemble: Ensemble, jobs: dict[int, Job], speed: float, key: str) -> np.ndarray:
    """``key`` per sample at ``speed``: NaN where the run is unfinished, failed or unsteady."""
    values = np.full(len(ensemble.matrix), np.nan)
    for run in ensemble.runs:
        job = jobs[run["job_id"]]
        if run["speed_kmh"] == speed and job.state in FINAL_STATES:
            summary = {"status": job.state, **(job.summary or {})}
            if usable(summary, include_unsteady=False) and summary.get(key) is not None:
                values[run["sample"]] = float(summary[key])
    return values


def _change_entry(
    name: str, speed: float, base: np.ndarray, var: np.ndarray, dims: Sequence[str], matrix: np.ndarray
) -> dict[str, Any]:
    both = np.isfinite(base) & np.isfinite(var)
    entry: dict[str, Any] = {
        "variant": name,
        "speed_kmh": speed,
        "n_pairs": int(both.sum()),
        "n_left_out": int(both.size - both.sum()),
    }
    if not both.any():
        return {**entry, "verdict": None, "reason": "no pair of finished, steady runs yet"}
    change = paired_change(base, var)
    relative = change.relative
    drivers = rank_influences(dims, matrix[both], (var - base)[both])[:TOP_DRIVERS]
    return {
        **entry,
        "median_change_w": change.change.median,
        "p05_change_w": change.change.p05,
        "p95_change_w": change.change.p95,
        "median_change_pct": None if relative is None else 100 * relative.median,
        "p05_change_pct": None if relative is None else 100 * relative.p05,
        "p95_change_pct": None if relative is None else 100 * relative.p95,
        "p_cheaper": change.p_cheaper,
        "p_dearer": change.p_dearer,
        "verdict": change.verdict,
        "drivers": [{"parameter": d.name, "rank_correlation": round(d.rank_correlation, 4)} for d in drivers],
    }


def _baseline_band(ensemble: Ensemble, jobs: dict[int, Job], speed: float) -> dict[str, Any]:
    out: dict[str, Any] = {"speed_kmh": speed}
    for key, stem in (("mean_torque_nm", "torque_nm"), ("power_w", "power_w")):
        values = _per_sample(ensemble, jobs, speed, key)
        if np.isfinite(values).any():
            b = band(values)
            out.update({f"median_{stem}": b.median, f"p05_{stem}": b.p05, f"p95_{stem}": b.p95})
    return out


def robust_comparison(session: Session, study: Study) -> dict[str, Any]:
    """Per variant and speed the paired power change, P(cheaper), its drivers; the ranking by power."""
    ensembles = {e.variant: e for e in session.query(Ensemble).filter(Ensemble.study_id == study.id)}
    if BASELINE not in ensembles:
        return {"study_id": study.id, "uncertainty": None, "changes": [], "ranking": []}
    base = ensembles[BASELINE]
    jobs = _jobs(session, [run for e in ensembles.values() for run in e.runs])
    names = [d["name"] for d in base.dimensions]
    matrix = np.asarray(base.matrix, dtype=float).reshape(len(base.matrix), len(names))
    calibrate_to = base.request.get("calibrate_to")
    if calibrate_to is not None:  # the fitted tension is one more input of the drivers (it is not sampled)
        names, matrix = [*names, FITTED_TENSION], np.column_stack([matrix, fitted_tensions(base)])
    changes = []
    for name, ensemble in ensembles.items():
        if name == BASELINE:
            continue
        for speed in study.speeds_kmh:
            base_p, var_p = (_per_sample(e, jobs, speed, "power_w") for e in (base, ensemble))
            changes.append(_change_entry(str(name), speed, base_p, var_p, names, matrix))
    pending = sum(1 for job in jobs.values() if job.state not in FINAL_STATES)
    return {
        "study_id": study.id,
        "samples": base.request["samples"],
        "seed": base.request["seed"],
        "calibrate_to": calibrate_to,
        "stages": {str(name): e.stage for name, e in ensembles.items()},
        "fitted_tension_n": None if calibrate_to is None else _finite_list(fitted_tensions(base)),
        "rank_by": "power at equal track speed (energy per distance), median paired change",
        "complete": pending == 0,
        "pending_jobs": pending,
        "baseline_band": [_baseline_band(base, jobs, speed) for speed in study.speeds_kmh],
        "changes": changes,
        "ranking": _ranking(changes),
    }


def fitted_tensions(base: Ensemble) -> np.ndarray:
    """Per baseline sample the tension (N) its runs were queued with; NaN before the fit or where it failed."""
    values = np.full(len(base.matrix), np.nan)
    for run in base.runs:
        if run["phase"] == "run":
            values[run["sample"]] = float(run["tension_n"])
    return values


def _finite_list(values: np.ndarray) -> list[float | None]:
    return [float(v) if np.isfinite(v) else None for v in values]


def _ranking(changes: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Variants by their mean (over speeds) median relative power change, cheapest first."""
    by_variant: dict[str, list[float]] = {}
    for entry in changes:
        if entry.get("median_change_pct") is not None:
            by_variant.setdefault(entry["variant"], []).append(entry["median_change_pct"])
    ranked = sorted(by_variant.items(), key=lambda item: float(np.mean(item[1])))
    return [
        {"variant": name, "mean_median_power_change_pct": float(np.mean(v)), "speeds": len(v)} for name, v in ranked
    ]
