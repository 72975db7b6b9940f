"""The team-mode world on each database backend (``seeded_engine``: SQLite and PostgreSQL)."""

from __future__ import annotations

from pathlib import Path

import pytest
from sqlalchemy import Engine

from .world import World, build_world


@pytest.fixture
def world(seeded_engine: Engine, tmp_path: Path) -> World:
    return build_world(seeded_engine, tmp_path)
