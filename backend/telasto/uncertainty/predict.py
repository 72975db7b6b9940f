"""Calibrated ensemble predictions of the type-1 rig: N Latin hypercube samples, each (optionally) re-fitted
to a measured point, run at every speed; bands and sensitivities per speed (docs/uncertainty.md).

The calibration constraint keeps the band honest: every sample is a model that still reproduces the
measurement (its static track tension re-fitted by ``telasto.calibrate.fit_track_tension``), so the band
shows what the measurement leaves open, not what it already rules out.
"""

from __future__ import annotations

import concurrent.futures as futures
import multiprocessing
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from telasto.calibrate import fit_track_tension, with_track_tension
from telasto.library.resolve import ResolvedAssembly, SpecSource
from telasto.library.to_rig import rig_from_resolved
from telasto.sim.run import simulate
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings
from telasto.uncertainty.ranges import apply_values, ensemble_dimensions
from telasto.uncertainty.sampling import Dimension, latin_hypercube
from telasto.uncertainty.steady import window_steadiness

TENSION_PATH = "subsystems.rear_suspension.parameters.track_tension_n"
RUN_KEYS = ("status", "mean_torque_nm", "power_w", "mean_speed_kmh", "cpu_time_s", "cause")


@dataclass(frozen=True)
class Calibration:
    """Re-fit each sample's static track tension so that it gives ``torque_nm`` at ``speed_kmh``."""

    speed_kmh: float
    torque_nm: float
    tolerance_nm: float = 0.15
    max_evaluations: int = 5


@dataclass(frozen=True)
class RunPlan:
    """Settings shared by every run of the ensemble (the speed comes per run)."""

    end_time_s: float = 9.0
    window_s: tuple[float, float] = (6.0, 9.0)
    solver: dict[str, Any] = field(default_factory=dict)

    def settings(self, speed_kmh: float) -> SimSettings:
        return SimSettings(speed_kmh=speed_kmh, end_time_s=self.end_time_s, window_s=self.window_s, **self.solver)


@dataclass(frozen=True)
class SampleTask:
    index: int
    rig: Type1Rig
    speeds_kmh: tuple[float, ...]
    plan: RunPlan
    calibration: Calibration | None = None


@dataclass
class SampleOutcome:
    index: int
    runs: dict[float, dict[str, Any]] = field(default_factory=dict)
    fitted_tension_n: float | None = None
    calibration_trace: list[tuple[float, float]] = field(default_factory=list)
    error: str | None = None


def run_summary(rig: Type1Rig, plan: RunPlan, speed_kmh: float) -> dict[str, Any]:
    """One run's summary subset and its steady-window verdict (``telasto.uncertainty.steady``)."""
    result = simulate(rig, plan.settings(speed_kmh))
    summary = {key: result.summary.get(key) for key in RUN_KEYS}
    summary["status"] = result.status
    steady = result.summary.get("steady")  # telasto.sim.run adds it; computed here for a summary without
    if steady is None and result.status == "succeeded":
        steady = window_steadiness(result.series, plan.window_s, speed_kmh).as_dict()
    summary["steady"] = steady if result.status == "succeeded" else None
    return summary


def run_sample(task: SampleTask) -> SampleOutcome:
    """Calibrate (when asked) and run one sample at every speed; a failed fit is the sample's ``error``."""
    outcome = SampleOutcome(task.index)
    rig = task.rig
    cached: dict[float, dict[str, Any]] = {}
    if task.calibration is not None:
        try:
            rig, cached = _calibrated(task, outcome)
        except RuntimeError as exc:
            outcome.error = f"calibration: {exc}"
            return outcome
    for speed in task.speeds_kmh:
        reuse = task.calibration is not None and speed == task.calibration.speed_kmh
        outcome.runs[speed] = cached[rig.tensioner.target_tension_n] if reuse else run_summary(rig, task.plan, speed)
    return outcome


def _calibrated(task: SampleTask, outcome: SampleOutcome) -> tuple[Type1Rig, dict[float, dict[str, Any]]]:
    calibration = task.calibration
    assert calibration is not None
    cached: dict[float, dict[str, Any]] = {}

    def torque(tension_n: float) -> float:
        summary = run_summary(with_track_tension(task.rig, tension_n), task.plan, calibration.speed_kmh)
        cached[tension_n] = summary
        if summary["status"] != "succeeded" or summary["mean_torque_nm"] is None:
            raise RuntimeError(f"run at {tension_n:.1f} N {summary['status']}: {summary['cause']}")
        return float(summary["mean_torque_nm"])

    x0 = task.rig.tensioner.target_tension_n
    tension, trace = fit_track_tension(
        task.rig,
        evaluate=torque,
        start=(x0, x0 * 1.15),
        target_nm=calibration.torque_nm,
        tolerance_nm=calibration.tolerance_nm,
        max_evaluations=calibration.max_evaluations,
    )
    outcome.fitted_tension_n, outcome.calibration_trace = tension, trace
    return with_track_tension(task.rig, tension), cached


def run_tasks(
    tasks: Sequence[SampleTask], workers: int = 1, on_done: Callable[[SampleOutcome], None] | None = None
) -> list[SampleOutcome]:
    """Run the samples, in this process (``workers`` 1) or a spawned process pool; in index order."""
    outcomes: list[SampleOutcome] = []
    if workers <= 1:
        for task in tasks:
            outcomes.append(run_sample(task))
            if on_done:
                on_done(outcomes[-1])
        return outcomes
    context = multiprocessing.get_context("spawn")  # a fresh interpreter: no forked Exudyn or numba state
    with futures.ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        for outcome in pool.map(run_sample, tasks):
            outcomes.append(outcome)
            if on_done:
                on_done(outcome)
    return sorted(outcomes, key=lambda o: o.index)


def sample_matrix_values(names: Sequence[str], matrix: np.ndarray, index: int) -> dict[str, float]:
    return {name: float(matrix[index, j]) for j, name in enumerate(names)}


def build_tasks(
    source: SpecSource,
    resolved: ResolvedAssembly,
    speeds_kmh: Sequence[float],
    samples: int,
    seed: int,
    plan: RunPlan,
    calibration: Calibration | None = None,
) -> tuple[list[Dimension], np.ndarray, list[SampleTask]]:
    """The sampled values (the tension is fitted, not sampled, when calibrating), their matrix and the tasks."""
    exclude = frozenset({TENSION_PATH}) if calibration is not None else frozenset()
    dimensions = ensemble_dimensions(source, resolved, rig_from_resolved, exclude)
    matrix = latin_hypercube(dimensions, samples, seed)
    names = [dim.name for dim in dimensions]
    tasks = [
        SampleTask(
            i,
            rig_from_resolved(apply_values(resolved, sample_matrix_values(names, matrix, i))),
            tuple(speeds_kmh),
            plan,
            calibration,
        )
        for i in range(samples)
    ]
    return dimensions, matrix, tasks
