"""The calibration search and the calibrated spec it writes (no simulation: a stand-in torque law)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from telasto.calibrate import TARGET_TORQUE_NM, FitRecord, fit_track_tension, write_calibration
from telasto.library.seed_files import load_spec_file
from testkit.rigs import thesis_like_rig


def test_secant_search_finds_the_tension_of_a_linear_torque_law() -> None:
    calls: list[float] = []

    def torque(tension_n: float) -> float:  # stand-in: 8 Nm at zero tension, 0.02 Nm per N
        calls.append(tension_n)
        return 8.0 + 0.02 * tension_n

    tension, trace = fit_track_tension(thesis_like_rig(), evaluate=torque)
    assert tension == pytest.approx((TARGET_TORQUE_NM - 8.0) / 0.02, rel=1e-9)
    assert len(calls) == 3 and trace[-1][1] == pytest.approx(TARGET_TORQUE_NM)


def test_a_torque_that_does_not_rise_with_tension_is_refused() -> None:
    with pytest.raises(RuntimeError, match="does not rise"):
        fit_track_tension(thesis_like_rig(), evaluate=lambda tension_n: 30.0 - 0.001 * tension_n)


def test_written_revision_is_a_valid_library_spec_with_its_fit_record(tmp_path: Path) -> None:
    record = FitRecord(
        "subsystems.x.parameters.track_tension_n",
        123.4,
        12.673,
        12.7,
        25.0,
        (6.0, 9.0),
        9.0,
        "2026-01-01T00:00:00+00:00",
        "python -m telasto.calibrate",
        [(1000.0, 49.0)],
    )
    path = write_calibration(record, tmp_path)
    spec = load_spec_file(path)
    assert spec.parameters["track_tension_n"].value == pytest.approx(123.4)
    assert "12.673" in (spec.parameters["track_tension_n"].estimate or "")
    saved = json.loads((tmp_path / "fit-record.json").read_text())
    assert saved["achieved_torque_nm"] == 12.7 and saved["evaluations"][0]["track_tension_n"] == 1000.0


def test_written_revision_carries_the_tension_span_the_target_uncertainty_allows(tmp_path: Path) -> None:
    """Slope 0.02 Nm/N and a +-2.1 % target of 12.673 Nm: +-0.267 Nm / 0.02 = +-13.3 N around the fit."""
    trace = [(158.2, 12.82), (151.0, 12.676)]
    record = FitRecord(
        "subsystems.x.parameters.track_tension_n",
        151.0,
        12.673,
        12.676,
        25.0,
        (6.0, 9.0),
        9.0,
        "2026-01-01T00:00:00+00:00",
        "python -m telasto.calibrate",
        trace,
    )
    span = load_spec_file(write_calibration(record, tmp_path)).parameters["track_tension_n"].range
    assert span is not None
    half_width = 12.673 * 0.02 / 0.95 / ((12.82 - 12.676) / 7.2)
    assert span.low == pytest.approx(151.0 - half_width, abs=0.06)
    assert span.high == pytest.approx(151.0 + half_width, abs=0.06)
