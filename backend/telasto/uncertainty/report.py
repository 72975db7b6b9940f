"""An ensemble's answer: per speed the torque and power bands and the inputs that drive them (JSON-ready).

Only succeeded runs whose window is steady enter a band (``include_unsteady`` lets the others in, flagged);
the counts of failed and unsteady runs are reported beside every band, never silently dropped.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict
from typing import Any

import numpy as np

from telasto.uncertainty.ensemble import band
from telasto.uncertainty.predict import SampleOutcome
from telasto.uncertainty.sampling import Dimension
from telasto.uncertainty.sensitivity import rank_influences

TOP_INFLUENCES = 8
FITTED_TENSION = "fitted track_tension_n (calibration)"


def usable(run: dict[str, Any] | None, include_unsteady: bool) -> bool:
    """A run that may enter a band: succeeded with a torque, and steady unless unsteady runs are allowed."""
    if run is None or run.get("status") != "succeeded" or run.get("mean_torque_nm") is None:
        return False
    return include_unsteady or bool((run.get("steady") or {}).get("steady"))


def column(outcomes: Sequence[SampleOutcome], speed: float, key: str, include_unsteady: bool) -> np.ndarray:
    """``key`` of every sample's run at ``speed`` (NaN where the run is not usable), in sample order."""
    values = []
    for outcome in outcomes:
        run = outcome.runs.get(speed)
        values.append(float(run[key]) if run is not None and usable(run, include_unsteady) else math.nan)
    return np.asarray(values)


def _band_fields(values: np.ndarray, stem: str) -> dict[str, float | None]:
    if not np.isfinite(values).any():
        return {f"median_{stem}": None, f"p05_{stem}": None, f"p95_{stem}": None}
    result = band(values)
    return {f"median_{stem}": result.median, f"p05_{stem}": result.p05, f"p95_{stem}": result.p95}


def speed_entry(
    speed: float,
    outcomes: Sequence[SampleOutcome],
    names: Sequence[str],
    inputs: np.ndarray,
    include_unsteady: bool,
) -> dict[str, Any]:
    """The bands at one speed, counts of what was left out, and the influence ranking of the power."""
    torque = column(outcomes, speed, "mean_torque_nm", include_unsteady)
    power = column(outcomes, speed, "power_w", include_unsteady)
    runs = [o.runs.get(speed) for o in outcomes]
    failed = sum(1 for run in runs if run is None or run.get("status") != "succeeded")
    unsteady = sum(1 for run in runs if usable(run, True) and not usable(run, False))
    ranked = rank_influences(names, inputs, power)[:TOP_INFLUENCES]
    return {
        "speed_kmh": speed,
        **_band_fields(torque, "torque_nm"),
        **_band_fields(power, "power_w"),
        "n_used": int(np.isfinite(power).sum()),
        "n_failed": failed,
        "n_unsteady": unsteady,
        "unsteady_included": include_unsteady,
        "sensitivity": [
            {"parameter": i.name, "rank_correlation": round(i.rank_correlation, 4), "share": round(i.share, 4)}
            for i in ranked
        ],
    }


def inputs_of(
    dimensions: Sequence[Dimension], matrix: np.ndarray, outcomes: Sequence[SampleOutcome]
) -> tuple[list[str], np.ndarray]:
    """The sampled columns plus, when calibrated, each sample's fitted tension (an input the fit chose)."""
    names = [dim.name for dim in dimensions]
    fitted = [o.fitted_tension_n for o in outcomes]
    if any(value is not None for value in fitted):
        column_values = np.asarray([math.nan if v is None else v for v in fitted])
        return [*names, FITTED_TENSION], np.column_stack([matrix, column_values]) if names else column_values[:, None]
    return names, matrix


def ensemble_report(
    header: dict[str, Any],
    dimensions: Sequence[Dimension],
    matrix: np.ndarray,
    outcomes: Sequence[SampleOutcome],
    speeds: Sequence[float],
    include_unsteady: bool = False,
) -> dict[str, Any]:
    """The whole answer: header (assembly, seed, ...), sampled parameters, per-speed entries, per-sample detail."""
    names, inputs = inputs_of(dimensions, matrix, outcomes)
    return {
        **header,
        "parameters": [
            {
                "name": d.name,
                "nominal": d.nominal,
                "low": d.span.low,
                "high": d.span.high,
                "distribution": d.span.distribution,
            }
            for d in dimensions
        ],
        "speeds": [speed_entry(s, outcomes, names, inputs, include_unsteady) for s in speeds],
        "samples_detail": [
            {
                "index": o.index,
                "values": {d.name: float(matrix[o.index, j]) for j, d in enumerate(dimensions)},
                **{k: v for k, v in asdict(o).items() if k != "index"},
            }
            for o in outcomes
        ],
    }
