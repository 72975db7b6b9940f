"""``telasto serve --host/--port`` build the app's ``Settings`` (a non-local host turns team mode on).

Nothing binds a port here: ``uvicorn.run`` is replaced by a recorder of what it was given.
"""

from __future__ import annotations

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
