"""Comparison statistics on synthetic summaries with hand-computed expectations."""

from __future__ import annotations

import math

import pytest
from telasto.studies.compare import RunRecord, compare, format_table, is_significant, relative_change, to_csv


def _run(variant: str, speed: float, torque: float, spread: float, power: float | None = None) -> RunRecord:
    summary = {
        "mean_torque_nm": torque,
        "torque_spread_nm": spread,
        "power_w": power,
        "mean_speed_kmh": speed,
    }
    return RunRecord(variant, speed, "succeeded", summary, job_id=f"{variant}@{speed}")


def test_relative_change_hand_computed() -> None:
    # 9.0 +- 0.1 against 10.0 +- 0.1: -10 %; s = 0.9 * sqrt((0.1/9)^2 + (0.1/10)^2) = 0.013454 -> 1.35 %
    change, sigma = relative_change(9.0, 0.1, 10.0, 0.1)
    assert change == pytest.approx(-0.10)
    assert sigma == pytest.approx(0.9 * math.sqrt((0.1 / 9) ** 2 + (0.1 / 10) ** 2))
    assert sigma == pytest.approx(0.01345, abs=5e-5)


def test_compare_table_ranking_and_significance() -> None:
    records = [
        _run("baseline", 25, 10.0, 0.1, 200.0),
        _run("small", 25, 9.0, 0.1, 180.0),
        _run("noise", 25, 10.05, 0.1, 201.0),  # 0.5 % change, noise ~1.4 %: not significant
        RunRecord("pending", 25, "running", None, "p"),
    ]
    table = compare(records, ["baseline", "small", "noise", "pending"], [25])
    rows = {r.variant: r for r in table.rows}
    assert rows["small"].torque_change_pct == pytest.approx(-10.0)
    assert rows["small"].torque_change_sigma_pct == pytest.approx(1.345, abs=0.005)
    assert rows["small"].significant is True
    assert rows["noise"].significant is False
    assert rows["baseline"].torque_change_pct == pytest.approx(0.0)
    assert rows["pending"].mean_torque_nm is None and rows["pending"].significant is None
    assert rows["small"].power_change_pct == pytest.approx(-10.0)
    assert rows["small"].power_sigma_w == pytest.approx(180.0 * 0.1 / 9.0)
    assert rows["small"].rank_at_speed == 1 and rows["noise"].rank_at_speed == 3
    assert [e["variant"] for e in table.ranking] == ["small", "baseline", "noise", "pending"]
    assert table.ranking[-1]["rank"] is None


def test_significance_needs_known_uncertainty() -> None:
    assert is_significant(-0.1, None) is None
    assert is_significant(-0.1, 0.05, k=2.0) is False
    assert is_significant(-0.1, 0.04, k=2.0) is True


def test_subwindow_means_give_the_spread() -> None:
    base = RunRecord("baseline", 10, "succeeded", {"mean_torque_nm": 10.0, "torque_subwindow_means_nm": [9.9, 10.1]})
    other = RunRecord("v", 10, "succeeded", {"mean_torque_nm": 11.0, "torque_subwindow_means_nm": [10.8, 11.2]})
    rows = {r.variant: r for r in compare([base, other], ["baseline", "v"], [10]).rows}
    assert rows["baseline"].torque_sigma_nm == pytest.approx(math.sqrt(0.02))
    assert rows["v"].torque_sigma_nm == pytest.approx(math.sqrt(0.08))


def test_curves_and_csv() -> None:
    records = [_run("baseline", s, 10.0 + s / 10, 0.1, 100.0 * s) for s in (50, 10, 25)]
    records += [_run("v", s, 9.0 + s / 10, 0.1, 90.0 * s) for s in (25, 10)]
    table = compare(records, ["baseline", "v"], [10, 25, 50])
    curve = table.curves[1]
    assert curve["variant"] == "v" and curve["speed_kmh"] == [10.0, 25.0]
    assert curve["mean_torque_nm"] == pytest.approx([10.0, 11.5])
    lines = to_csv(table).splitlines()
    assert lines[0].startswith("variant,speed_kmh,state,job_id,mean_torque_nm")
    assert len(lines) == 1 + 5
    assert lines[1].split(",")[:2] == ["baseline", "10"]
    assert table.to_dict()["rows"][0]["variant"] == "baseline"


def test_format_table_keeps_whole_names() -> None:
    long_name = "sprocket=9T-104mm,wheels=big-rear,rail=ptfe-uhmwpe"
    records = [_run("baseline", 25, 10.0, 0.1, 200.0), _run(long_name, 25, 9.0, 0.1, 180.0)]
    lines = format_table(compare(records, ["baseline", long_name], [25])).splitlines()
    assert lines[0].split()[:3] == ["variant", "v", "km/h"]
    assert lines[2].startswith("baseline ") and lines[2].rstrip().endswith("0.00   1.41")  # no mark
    assert lines[3].startswith(long_name) and lines[3].rstrip().endswith("-10.00   1.35 yes")


def _budget(motor: float, bending: float, rail: float, kinetic: float = 0.0) -> dict[str, object]:
    mech = {"belt_bending": bending, "rail:friction": rail}
    return {
        "motor_w": motor,
        "mechanisms_w": mech,
        "stored_change_w": kinetic,
        "remainder_w": motor - bending - rail - kinetic,
    }


def test_comparison_says_which_mechanisms_a_variant_changed_and_by_how_many_watts() -> None:
    base, low_friction = _run("baseline", 25, 10.0, 0.1, 200.0), _run("ptfe", 25, 9.0, 0.1, 180.0)
    assert base.summary is not None and low_friction.summary is not None
    base.summary["loss_budget"] = _budget(200.0, 120.0, 78.0)  # type: ignore[index]
    low_friction.summary["loss_budget"] = _budget(180.0, 121.0, 57.0)  # type: ignore[index]
    rows = {r.variant: r for r in compare([base, low_friction], ["baseline", "ptfe"], [25]).rows}
    change = rows["ptfe"].loss_change_w
    assert change is not None
    assert list(change)[:2] == ["rail:friction", "motor"]  # largest change first
    assert change["rail:friction"] == pytest.approx(-21.0)
    assert change["belt_bending"] == pytest.approx(1.0)
    assert change["remainder"] == pytest.approx(0.0)
    assert rows["baseline"].loss_change_w is None  # the baseline against itself is no comparison
    assert "ptfe @ 25 km/h: motor -20.0 = rail:friction -21.0, belt_bending +1.0" in format_table(
        compare([base, low_friction], ["baseline", "ptfe"], [25])
    )
