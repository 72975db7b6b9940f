"""``telasto predict`` and its engine on the seeded type-1 sled, kept tiny (sub-second runs, 1-3 samples)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from telasto.cli import main
from telasto.library.resolve import resolve_assembly
from telasto.library.seed_files import load_seed_library
from telasto.uncertainty.predict import TENSION_PATH, Calibration, RunPlan, build_tasks, run_sample

SHORT = RunPlan(end_time_s=0.6, window_s=(0.3, 0.6))


@pytest.fixture(scope="module")
def sled():  # type: ignore[no-untyped-def]
    library = load_seed_library()
    return library, resolve_assembly(library, "thesis-sled-type1")


def test_the_same_seed_builds_the_same_sample_rigs_and_another_seed_others(sled) -> None:  # type: ignore[no-untyped-def]
    library, resolved = sled
    dims, matrix, tasks = build_tasks(library, resolved, [25.0], 4, 5, SHORT)
    _, again, tasks_again = build_tasks(library, resolved, [25.0], 4, 5, SHORT)
    _, other, _ = build_tasks(library, resolved, [25.0], 4, 6, SHORT)
    assert np.array_equal(matrix, again) and not np.array_equal(matrix, other)
    assert [t.rig for t in tasks] == [t.rig for t in tasks_again]
    assert len({t.rig.assembly_hash for t in tasks}) == 4  # each sample is its own design
    assert TENSION_PATH in [d.name for d in dims]


def test_calibrating_leaves_the_tension_to_the_fit_and_the_fit_reaches_the_target(sled) -> None:  # type: ignore[no-untyped-def]
    """One sample, 1 s runs at 25 km/h (torque ~11 Nm at the calibrated 151 N): re-fit to 11.6 Nm."""
    library, resolved = sled
    plan = RunPlan(end_time_s=1.0, window_s=(0.7, 1.0))
    calibration = Calibration(speed_kmh=25.0, torque_nm=11.6, tolerance_nm=0.1)
    dims, _, tasks = build_tasks(library, resolved, [25.0], 1, 3, plan, calibration)
    assert TENSION_PATH not in [d.name for d in dims]
    outcome = run_sample(tasks[0])
    assert outcome.error is None and outcome.fitted_tension_n is not None
    assert outcome.runs[25.0]["mean_torque_nm"] == pytest.approx(11.6, abs=0.1)
    assert outcome.fitted_tension_n > 151.0  # more torque needs more tension (friction scales with it)
    assert outcome.runs[25.0] is not None and len(outcome.calibration_trace) >= 2


def test_predict_prints_bands_and_flags_unsteady_windows(capsys: pytest.CaptureFixture[str]) -> None:
    argv = [
        "predict",
        "--assembly",
        "thesis-sled-type1",
        "--speed-kmh",
        "25",
        "--samples",
        "3",
        "--seed",
        "2",
        "--end-time",
        "0.6",
        "--window",
        "0.3,0.6",
    ]
    assert main(argv) == 0
    (strict,) = json.loads(capsys.readouterr().out)["speeds"]
    assert strict["n_unsteady"] == 3 and strict["n_used"] == 0 and strict["median_torque_nm"] is None
    assert main([*argv, "--include-unsteady"]) == 0
    report = json.loads(capsys.readouterr().out)
    (entry,) = report["speeds"]
    assert entry["n_used"] == 3 and entry["p05_torque_nm"] <= entry["median_torque_nm"] <= entry["p95_torque_nm"]
    assert entry["p05_power_w"] <= entry["median_power_w"] <= entry["p95_power_w"]
    assert len(entry["sensitivity"]) > 0 and len(report["samples_detail"]) == 3


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--samples", "0"], "--samples: must be 1..1000"),
        (["--samples", "2", "--calibrate-to", "25"], "--calibrate-to: expected SPEED:TORQUE_NM"),
        (["--samples", "2", "--workers", "0"], "--workers: must be >= 1"),
    ],
)
def test_bad_options_are_named(extra: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["predict", "--assembly", "thesis-sled-type1", "--speed-kmh", "25", *extra]) == 2
    assert message in capsys.readouterr().err


def test_the_same_sample_runs_bit_identically_so_an_identical_variant_differs_by_zero(sled) -> None:  # type: ignore[no-untyped-def]
    """Common random numbers on the real simulation: the paired change of a design with itself is exactly 0."""
    from telasto.uncertainty.ensemble import paired_change

    library, resolved = sled
    plan = RunPlan(end_time_s=0.3, window_s=(0.15, 0.3))
    _, _, tasks = build_tasks(library, resolved, [25.0], 2, 9, plan)
    first = [run_sample(task).runs[25.0]["power_w"] for task in tasks]
    again = [run_sample(task).runs[25.0]["power_w"] for task in tasks]
    assert first[0] != first[1]  # two different samples
    change = paired_change(first, again)
    assert (change.change.p05, change.change.p95, change.verdict) == (0.0, 0.0, "equal")
