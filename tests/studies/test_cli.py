"""``telasto study ...`` and ``telasto measured ...`` against a fresh embedded database."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from sqlalchemy.orm import Session, sessionmaker
from telasto.cli import main
from telasto.cli.study_cmds import follow
from telasto.studies import service
from testkit.stand_in import run_jobs

STUDY = {
    "name": "cli-small",
    "base": {"assembly": "thesis-sled-type1"},
    "speeds_kmh": [10, 25],
    "settings": {"end_time_s": 1.0, "window_s": [0.5, 1.0]},
    "grid": [{"axis": "teeth", "options": [{"name": "9T", "changes": {"sprocket.teeth": 9}}]}],
}


def _write(tmp_path: Path, data: object, name: str = "study.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_run_show_export_cancel(
    sessions: sessionmaker[Session], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["study", "run", str(_write(tmp_path, STUDY)), "--no-follow"]) == 0
    out = capsys.readouterr().out
    study_id = int(re.search(r"study (\d+) 'cli-small': 4 jobs queued", out).group(1))  # type: ignore[union-attr]
    with sessions() as session:
        job_ids = [run.job_id for run in service.get_study(session, study_id).runs]
    run_jobs(sessions, job_ids)
    assert follow(study_id, 0.2) == "finished"
    assert main(["study", "list"]) == 0
    assert f"{study_id} cli-small" in capsys.readouterr().out
    assert main(["study", "show", str(study_id)]) == 0
    shown = capsys.readouterr().out
    assert "finished, 4/4 jobs done" in shown and "teeth=9T" in shown and "baseline" in shown
    target = tmp_path / "cmp.csv"
    assert main(["study", "export", str(study_id), "--format", "csv", "-o", str(target)]) == 0
    assert target.read_text().count("\n") == 5
    assert main(["study", "export", str(study_id), "--format", "json"]) == 0
    assert '"baseline": "baseline"' in capsys.readouterr().out
    assert main(["study", "cancel", str(study_id)]) == 0
    assert "cancelled" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("data", "args", "fragment"),
    [
        ({**STUDY, "speeds_kmh": "fast"}, [], "speeds_kmh: Input should be a valid list"),
        ({**STUDY, "max_jobs": 3}, [], "limit of 3; confirm with 'confirm: true' (CLI: --yes)"),
        (
            {**STUDY, "variants": [{"name": "x", "changes": {"track.n_segments": 3}}]},
            [],
            "variant 'x': track",
        ),
        ([1, 2], [], "a study file is a mapping"),
    ],
)
def test_run_errors_exit_2(
    sessions: sessionmaker[Session],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    data: object,
    args: list[str],
    fragment: str,
) -> None:
    assert main(["study", "run", str(_write(tmp_path, data)), "--no-follow", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("telasto: error: ") and fragment in err
    with sessions() as session:
        assert service.list_studies(session)[1] == 0


def test_yes_confirms_a_large_study(sessions: sessionmaker[Session], tmp_path: Path) -> None:
    path = _write(tmp_path, {**STUDY, "max_jobs": 3})
    assert main(["study", "run", str(path), "--no-follow", "--yes"]) == 0
    with sessions() as session:
        assert service.list_studies(session)[1] == 1


def test_measured_import(sessions: sessionmaker[Session], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "run25.csv"
    path.write_text("time_s,speed_kmh,torque_nm\n" + "".join(f"{t},25,27\n" for t in range(10)))
    argv = [
        "measured",
        "import",
        str(path),
        "--sensor-side",
        "engine",
        "--gear-ratio",
        "2",
        "--efficiency",
        "0.95",
    ]
    assert main(argv) == 0
    assert "51.3000 Nm at the sprocket" in capsys.readouterr().out  # thesis 7.5.3: 27 * 2 * 0.95
    assert main(["measured", "list"]) == 0
    assert "run25" in capsys.readouterr().out
    path.write_text("time_s,speed_kmh,torque_nm\n0,25,27\n1,25,abc\n")
    assert main(["measured", "import", str(path)]) == 2
    assert "line 3: torque_nm 'abc' is not a number" in capsys.readouterr().err
    assert main(["study", "show", "42"]) == 2
    assert "study 42 does not exist" in capsys.readouterr().err
