"""Migration 0004_teams upgrades an existing database on SQLite and PostgreSQL: seed designs go to the
built-in project, everything else to the default project; it downgrades and upgrades again cleanly."""

from __future__ import annotations

from collections.abc import Iterator
from datetime import UTC, datetime
from pathlib import Path

import pytest
from alembic import command
from sqlalchemy import Engine, text
from telasto.db.session import alembic_config, make_engine, upgrade_database
from testkit.postgres import POSTGRES_URL, private_schema

NOW = datetime(2026, 1, 2, tzinfo=UTC)


@pytest.fixture(params=["sqlite", pytest.param("postgres", marks=pytest.mark.postgres)])
def old_database(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[Engine]:
    """A database at 0003_studies (before teams), on each backend."""
    if request.param == "sqlite":
        engine = make_engine(f"sqlite:///{tmp_path / 'old.db'}")
        yield from _at_0003(engine)
        return
    with private_schema("t_mig") as (schema, _url):
        yield from _at_0003(make_engine(POSTGRES_URL, connect_args={"options": f"-csearch_path={schema}"}))


def _at_0003(engine: Engine) -> Iterator[Engine]:
    upgrade_database(engine, "0003_studies")
    yield engine
    engine.dispose()


def _insert_old_rows(engine: Engine) -> None:
    item = (
        "INSERT INTO design_items (kind, name, template, latest_revision, created_at, updated_at) "
        "VALUES (:k, :n, 'x', 1, :t, :t)"
    )
    revision = (
        "INSERT INTO design_revisions (item_id, revision, content_hash, spec, created_at, created_by) "
        "VALUES (:i, 1, 'h', '{}', :t, :by)"
    )
    job = (
        "INSERT INTO jobs (state, priority, assembly, revision, assembly_hash, settings, settings_hash, rig, "
        "progress, sim_time_s, submitted_by, created_at, enqueued_at, telasto_version, exudyn_version, attempts, "
        "max_attempts, cancel_requested, event_seq) VALUES ('succeeded', 0, 'mine', 1, 'h', '{}', 's', '{}', "
        "1, 1, 'alice', :t, :t, 'v', 'v', 1, 3, false, 0)"
    )
    study = (
        "INSERT INTO studies (name, description, base_assembly, base_revision, spec, settings, speeds_kmh, "
        "created_by, created_at) VALUES ('s', '', 'mine', 1, '{}', '{}', '[]', 'alice', :t)"
    )
    with engine.begin() as connection:
        connection.execute(text(item), {"k": "materials", "n": "seeded", "t": NOW})
        connection.execute(text(item), {"k": "materials", "n": "mine", "t": NOW})
        ids = dict(connection.execute(text("SELECT name, id FROM design_items")).all())
        connection.execute(text(revision), {"i": ids["seeded"], "t": NOW, "by": "seed"})
        connection.execute(text(revision), {"i": ids["mine"], "t": NOW, "by": "alice"})
        connection.execute(text(job), {"t": NOW})
        connection.execute(text(study), {"t": NOW})


def _projects_of(engine: Engine) -> dict[str, object]:
    with engine.connect() as connection:
        items = dict(connection.execute(text("SELECT name, project_id FROM design_items")).all())
        return {
            "items": items,
            "jobs": connection.execute(text("SELECT project_id FROM jobs")).scalars().all(),
            "studies": connection.execute(text("SELECT project_id FROM studies")).scalars().all(),
            "projects": connection.execute(text("SELECT id, name, builtin FROM projects ORDER BY id")).all(),
        }


def test_existing_rows_move_to_the_builtin_and_default_projects(old_database: Engine) -> None:
    _insert_old_rows(old_database)
    upgrade_database(old_database)
    moved = _projects_of(old_database)
    assert moved["items"] == {"seeded": 1, "mine": 2}
    assert moved["jobs"] == [2] and moved["studies"] == [2]
    assert [(pid, name, bool(builtin)) for pid, name, builtin in moved["projects"]] == [  # type: ignore[union-attr]
        (1, "builtin", True),
        (2, "default", False),
    ]
    with old_database.begin() as connection:  # the id sequence moved past the fixed ids
        connection.execute(
            text("INSERT INTO projects (name, builtin, created_by, created_at) VALUES ('new', false, 'x', :t)"),
            {"t": NOW},
        )
        assert connection.execute(text("SELECT id FROM projects WHERE name = 'new'")).scalar_one() == 3
        # names are unique per project now: the same name may live in two projects
        connection.execute(
            text(
                "INSERT INTO design_items (project_id, kind, name, template, latest_revision, "
                "created_at, updated_at) VALUES (3, 'materials', 'mine', 'x', 1, :t, :t)"
            ),
            {"t": NOW},
        )


def test_downgrade_and_upgrade_again(old_database: Engine) -> None:
    upgrade_database(old_database)
    url_config = alembic_config(old_database.url.render_as_string(hide_password=False))
    with old_database.begin() as connection:
        url_config.attributes["connection"] = connection
        command.downgrade(url_config, "0003_studies")
    upgrade_database(old_database)
    assert [row[1] for row in _projects_of(old_database)["projects"]] == ["builtin", "default"]  # type: ignore[union-attr]


def test_an_upgrade_from_an_older_revision_keeps_every_revision_and_run(tmp_path: Path) -> None:
    """From 0002 in one go (0003 runs first, in the same transaction): SQLite must not cascade-delete."""
    engine = make_engine(f"sqlite:///{tmp_path / 'older.db'}")
    upgrade_database(engine, "0002_jobs")
    with engine.begin() as connection:
        connection.execute(
            text(
                "INSERT INTO design_items (kind, name, template, latest_revision, created_at, "
                "updated_at) VALUES ('materials', 'm', 'x', 1, :t, :t)"
            ),
            {"t": NOW},
        )
        connection.execute(
            text(
                "INSERT INTO design_revisions (item_id, revision, content_hash, spec, created_at, "
                "created_by) VALUES (1, 1, 'h', '{}', :t, 'alice')"
            ),
            {"t": NOW},
        )
    upgrade_database(engine)
    with engine.connect() as connection:
        assert connection.execute(text("SELECT count(*) FROM design_revisions")).scalar_one() == 1
        assert connection.exec_driver_sql("PRAGMA foreign_keys").scalar() == 1
    engine.dispose()
