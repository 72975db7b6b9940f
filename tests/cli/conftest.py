"""Fixtures of the CLI tests: a private PostgreSQL schema, a private Redis queue name, a private config dir."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from testkit.postgres import private_queue, private_schema


@pytest.fixture(autouse=True)
def _private_config_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """``telasto login`` writes here, never into the user's real config directory; no server from outside."""
    config = tmp_path / "config"
    monkeypatch.setenv("TELASTO_CONFIG_DIR", str(config))
    monkeypatch.delenv("TELASTO_SERVER", raising=False)
    monkeypatch.delenv("TELASTO_TOKEN", raising=False)
    return config


@pytest.fixture(scope="module")
def cli_postgres_url() -> Iterator[str]:
    """A schema of its own in the shared ``test`` database, dropped afterwards (the server migrates it)."""
    with private_schema("telasto_cli") as (_schema, url):
        yield url


@pytest.fixture(scope="module")
def cli_queue_url() -> Iterator[str]:
    """A queue name of its own on the shared Redis; its keys are deleted afterwards."""
    with private_queue("telastocli") as url:
        yield url
