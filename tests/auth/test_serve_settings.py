"""``telasto serve --host/--port`` build the app's ``Settings`` (a non-local host turns team mode on).

Nothing binds a port here: ``uvicorn.run`` is replaced by a recorder of what it was given.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest
import uvicorn
from telasto.cli import CliError
from telasto.cli import main as cli_main
from telasto.cli.library_cmds import serve_settings
from telasto.config import Settings


def test_a_non_local_host_reaches_the_settings_and_means_team_mode(tmp_path: Path) -> None:
    base = Settings(storage_dir=tmp_path, max_study_jobs=7)
    settings = serve_settings("0.0.0.0", 8123, base)
    assert (settings.host, settings.port) == ("0.0.0.0", 8123)
    assert settings.auth_required
    assert settings.storage_dir == tmp_path and settings.max_study_jobs == 7  # the rest is kept
    assert not base.auth_required and base.host == "127.0.0.1"  # the base is not changed


def test_without_options_the_environment_decides(tmp_path: Path) -> None:
    settings = serve_settings(None, None, Settings(storage_dir=tmp_path, host="127.0.0.1", port=8555))
    assert (settings.host, settings.port, settings.auth_required) == ("127.0.0.1", 8555, False)
    assert serve_settings(None, 9000, Settings(storage_dir=tmp_path, host="10.1.2.3")).auth_required


def test_an_out_of_range_port_names_the_option(tmp_path: Path) -> None:
    with pytest.raises(CliError, match=r"^--port: "):
        serve_settings(None, 70000, Settings(storage_dir=tmp_path))


def test_serve_hands_uvicorn_an_app_made_with_those_settings(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    calls: list[tuple[Any, dict[str, Any]]] = []
    monkeypatch.setattr(uvicorn, "run", lambda app, **options: calls.append((app, options)))
    assert cli_main(["serve", "--host", "0.0.0.0", "--port", "8124"]) == 0
    [(app, options)] = calls
    assert (options["host"], options["port"]) == ("0.0.0.0", 8124)
    settings = app.state.settings
    assert isinstance(settings, Settings)
    assert (settings.host, settings.port, settings.auth_required) == ("0.0.0.0", 8124, True)
    assert "team mode" in capsys.readouterr().out


def test_several_processes_get_the_app_by_name_and_the_options_by_environment(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from telasto.cli import library_cmds

    calls: list[tuple[Any, dict[str, Any]]] = []
    prepared: list[str] = []
    monkeypatch.setattr(uvicorn, "run", lambda app, **options: calls.append((app, options)))
    monkeypatch.setattr(library_cmds, "_prepare_database", lambda settings: prepared.append(settings.database_kind))
    for key in ("TELASTO_HOST", "TELASTO_PORT", "TELASTO_API_PROCESSES", "TELASTO_PREPARE_DATABASE"):
        monkeypatch.setenv(key, "")  # recorded, so that what the command puts in is taken out after the test
        monkeypatch.delenv(key)
    base = Settings(storage_dir=tmp_path, database_url="postgresql+psycopg://u@db/x", embedded_worker=False)
    monkeypatch.setattr(library_cmds, "get_settings", lambda: base)
    assert cli_main(["serve", "--host", "0.0.0.0", "--port", "8125", "--processes", "3"]) == 0
    [(app, options)] = calls
    assert app == library_cmds.APP_FACTORY and options["factory"] and options["workers"] == 3
    assert prepared == ["postgresql"], "migrated and seeded once, before the processes start"
    assert {key: os.environ[key] for key in ("TELASTO_HOST", "TELASTO_PORT", "TELASTO_PREPARE_DATABASE")} == {
        "TELASTO_HOST": "0.0.0.0",
        "TELASTO_PORT": "8125",
        "TELASTO_PREPARE_DATABASE": "false",
    }
    child = Settings(storage_dir=tmp_path, database_url="postgresql+psycopg://u@db/x", embedded_worker=False)
    assert (child.host, child.port, child.api_processes, child.prepare_database) == ("0.0.0.0", 8125, 3, False)
