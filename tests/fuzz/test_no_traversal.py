"""Hostile names (``../``, absolute paths, ``%2e%2e``, NUL, very long names) against the real endpoints and CLI.

Nothing a user names may reach a file outside the folder it belongs to: every answer is a 4xx (never a 5xx,
never a file's content), a spec or study named so is refused naming ``name``, and nothing is written.
See docs/security.md for the audit behind these tests.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any
from urllib.parse import quote

import pytest
from telasto.api.routers.study_examples import get_examples_dir
from telasto.cli import main
from telasto.config import get_settings
from telasto_jobs.storage import LocalResultStore
from testkit.app import app_on

HOSTILE = [
    "../../../../etc/passwd",
    "..\\..\\..\\windows\\win.ini",
    "/etc/passwd",
    "%2e%2e%2f%2e%2e%2fpyproject.toml",
    "..%c0%af..%c0%afetc",
    "a\x00b",
    "x" * 5000,
    "ünï/../../cødé",
    "~root/.ssh/id_rsa",
]
SECRETS = ("root:x:", "[project]", "[extensions]", "SECRET-MARKER")
NAMED_ROUTES = [
    "/api/templates/{}",
    "/api/templates/{}/export",
    "/api/subsystems/{}/revisions",
    "/api/materials/{}",
    "/api/assemblies/{}/rig",
    "/api/assemblies/{}/diff?from=1&to=1",
    "/api/terra/soils/{}",
    "/api/studies/examples/{}",
    "/static/{}",
    "/runs/{}",
    "/studies/{}",
]


def _safe(response: Any) -> None:
    """A refusal (4xx), no server error, and no file's content in the answer."""
    assert 400 <= response.status_code < 500, (response.status_code, response.text[:300])
    assert not any(marker in response.text for marker in SECRETS), response.text[:300]


@pytest.fixture
def examples_dir(tmp_path: Path) -> Path:
    """A study-examples folder with one example, and a secret next to it (outside the folder)."""
    folder = tmp_path / "examples"
    folder.mkdir()
    (folder / "ok.yaml").write_text("name: ok\n", encoding="utf-8")
    (tmp_path / "secret.yaml").write_text("SECRET-MARKER: 1\n", encoding="utf-8")
    return folder


@pytest.fixture
def api(seeded_sqlite_engine: Any, examples_dir: Path) -> Any:
    from fastapi.testclient import TestClient

    return TestClient(app_on(seeded_sqlite_engine, overrides={get_examples_dir: lambda: examples_dir}))


@pytest.mark.parametrize("name", HOSTILE, ids=lambda n: repr(n)[:24])
def test_hostile_names_in_paths_are_refused(api: Any, name: str) -> None:
    for route in NAMED_ROUTES:
        for encoded in (quote(name, safe=""), quote(name, safe="/%")):  # encoded once, and slashes left raw
            _safe(api.get(route.format(encoded)))


def test_study_example_outside_its_folder_is_not_read(api: Any) -> None:
    assert api.get("/api/studies/examples/ok").status_code == 200
    for name in ("../secret", "..%2fsecret", "../secret.yaml", str(get_examples_dir()), "/etc/passwd"):
        _safe(api.get(f"/api/studies/examples/{quote(name, safe='')}"))


@pytest.mark.parametrize("name", HOSTILE, ids=lambda n: repr(n)[:24])
def test_hostile_spec_names_are_refused_naming_the_field(api: Any, name: str) -> None:
    spec = api.get("/api/materials/rubber-on-steel").json()["spec"]
    before = api.get("/api/materials").json()["total"]
    created = api.post("/api/materials", json={**spec, "name": name})
    assert created.status_code == 422, created.text
    detail = created.json()["detail"]  # a NUL is refused before the spec is read (loc: body, name)
    assert detail[0]["loc"] in (["body", "name"], ["name"]), detail
    imported = api.post("/api/import", json={"telasto_bundle": 1, "specs": [{**spec, "name": name}]})
    assert imported.status_code == 422 and "name" in imported.text, imported.text
    assert api.get("/api/materials").json()["total"] == before  # nothing half-written


@pytest.mark.parametrize("name", ["../../x", "/abs", "a\x00b", "x" * 500])
def test_hostile_study_and_measurement_names(api: Any, name: str) -> None:
    study = {"name": name, "base": {"assembly": "thesis-sled-type1"}, "speeds_kmh": [20], "variants": []}
    checked = api.post("/api/studies/check", json=study)
    assert checked.status_code == 422 and "name" in checked.text, checked.text
    # A measurement's name is only ever data (a column value), never a path: stored or refused, never a 5xx.
    csv = "time_s,speed_kmh,torque_nm\n0,10,1\n1,10,1\n"
    measured = api.post("/api/measurements", json={"name": name, "csv": csv})
    assert measured.status_code in (201, 422), measured.text


def test_result_store_names_files_by_integer_id_only(tmp_path: Path) -> None:
    store = LocalResultStore(tmp_path / "results")
    for job_id, kind in [("../x", "series"), (-1, "series"), (True, "series"), (1, "../../x"), (1, "series/..")]:
        with pytest.raises(ValueError, match="job_id|kind"):
            store.put(job_id, kind, b"data")  # type: ignore[arg-type]
        with pytest.raises(ValueError, match="job_id|kind"):
            store.get(job_id, kind)  # type: ignore[arg-type]
    assert not (tmp_path / "results").exists()  # refused before anything was created
    store.put(3, "series", b"data")
    assert [p.name for p in (tmp_path / "results").iterdir()] == ["3.series.parquet"]


@pytest.fixture
def cli_db(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Any:
    monkeypatch.setenv("TELASTO_DATABASE_URL", f"sqlite:///{tmp_path / 'cli.db'}")
    get_settings.cache_clear()
    assert main(["db", "upgrade"]) == 0
    yield tmp_path
    get_settings.cache_clear()


@pytest.mark.parametrize("name", ["../../etc/passwd", "/etc/passwd", "x" * 300])
def test_cli_refuses_hostile_names(cli_db: Path, name: str, capsys: pytest.CaptureFixture[str]) -> None:
    spec = cli_db / "hostile.yaml"
    spec.write_text(f"name: '{name}'\ntype: material\ntemplate: friction_pair\n", encoding="utf-8")
    assert main(["import", str(spec)]) == 2
    assert "name" in capsys.readouterr().err
    assert main(["export", name]) == 2
    assert "nothing named" in capsys.readouterr().err
    assert main(["terra", "soils", name]) != 0
    assert "soil" in capsys.readouterr().err
    assert main(["terra", "import", str(cli_db / name.lstrip("/"))]) != 0
    assert "Traceback" not in capsys.readouterr().err
