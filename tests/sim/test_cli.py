"""``telasto simulate``: clear errors for bad input, JSON summary and time-series files for a short run."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest
from telasto.cli import main
from telasto.config import get_settings


@pytest.fixture(autouse=True)
def own_database(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    monkeypatch.setenv("TELASTO_DATABASE_URL", f"sqlite:///{tmp_path / 'telasto.db'}")
    get_settings.cache_clear()
    yield
    get_settings.cache_clear()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--speed-kmh", "fast"], "--speed-kmh"),
        (["--speed-kmh", "200"], "--speed-kmh"),
        (["--speed-kmh", "25", "--end-time", "-1"], "--end-time"),
        (["--speed-kmh", "25", "--end-time", "2", "--window", "1,3"], "--window"),
        (["--speed-kmh", "25", "--out", "x.txt"], "--out"),
    ],
)
def test_bad_options_exit_2_naming_the_option(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["simulate", "--assembly", "thesis-sled-type1", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("telasto: error: ") and message in err and "Traceback" not in err


def test_unknown_assembly_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "--assembly", "no-such-sled", "--speed-kmh", "10", "--end-time", "0.2"]) == 2
    assert "no-such-sled" in capsys.readouterr().err


def test_short_sweep_prints_json_and_writes_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "series.csv"
    rc = main(
        [
            "simulate",
            "--assembly",
            "thesis-sled-type1",
            "--speed-kmh",
            "10,20",
            "--end-time",
            "0.2",
            "--out",
            str(out),
            "--json",
        ]
    )
    summaries = json.loads(capsys.readouterr().out)
    assert rc == 0 and [s["speed_kmh"] for s in summaries] == [10, 20]
    for s in summaries:
        assert s["status"] == "succeeded" and s["steps"] > 100 and s["sim_time_s"] == pytest.approx(0.2, abs=1e-3)
        assert {"mean_torque_nm", "mean_speed_kmh", "power_w", "wall_time_s"} <= s.keys()
        assert 0.0 < s["build_cpu_s"] < s["cpu_time_s"]  # the build is part of the run's CPU time
        header = Path(s["out"]).read_text().splitlines()[0]
        assert header.startswith('"time_s","sprocket_torque_nm"')
