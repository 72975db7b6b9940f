"""Models and migrations agree, revisions are immutable, seeding is idempotent: on SQLite and PostgreSQL."""

from __future__ import annotations

import pytest
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlalchemy import Engine
from sqlalchemy.orm import Session
from telasto.db.models import Base
from telasto.library import service
from telasto.library.errors import ConflictError, InvalidSpecError
from telasto.library.seed import ensure_seeded
from telasto.library.seed_files import load_seed_library
from telasto.library.to_rig import thesis_type1_rig

LIBRARY_TABLES = {"design_items", "design_revisions", "design_references"}


def _differences(engine: Engine) -> list[object]:
    with engine.connect() as connection:
        context = MigrationContext.configure(connection, opts={"compare_type": True})
        return list(compare_metadata(context, Base.metadata))


def test_migrations_match_the_models(engine: Engine) -> None:
    assert _differences(engine) == []


def test_seed_is_idempotent_and_matches_the_files(session: Session) -> None:
    files = load_seed_library()
    written = ensure_seeded(session)
    assert written == len(files.all_specs())
    assert ensure_seeded(session) == 0
    for stored in files.all_specs():
        kind = {"template": "templates", "subsystem": "subsystems", "assembly": "assemblies"}.get(
            stored.spec.type, "materials"
        )
        row = service.get_revision(session, kind, stored.spec.name, stored.revision)
        assert row.content_hash == stored.content_hash


def test_rig_from_database_equals_rig_from_files(seeded_session: Session) -> None:
    assert service.load_rig(seeded_session, "thesis-sled-type1") == thesis_type1_rig()


def _latest_sprocket(session: Session) -> dict[str, object]:
    return dict(service.get_revision(session, "subsystems", "thesis-sled-sprocket").spec)


def test_update_makes_a_new_revision_and_stale_base_is_409(seeded_session: Session) -> None:
    spec = _latest_sprocket(seeded_session)
    spec["parameters"] = {"teeth": {"value": 9, "estimate": "test"}}
    row = service.update(seeded_session, "subsystems", "thesis-sled-sprocket", 1, spec, "alice")
    assert row.revision == 2 and row.created_by == "alice"
    assert service.load_rig(seeded_session, "thesis-sled-type1").sprocket.teeth == 9
    assert service.load_rig(seeded_session, "thesis-sled-type1") != thesis_type1_rig()
    spec["parameters"] = {"teeth": {"value": 10, "estimate": "test"}}
    with pytest.raises(ConflictError, match="stale"):
        service.update(seeded_session, "subsystems", "thesis-sled-sprocket", 1, spec, "bob")
    assert [r.revision for r in service.list_revisions(seeded_session, "subsystems", "thesis-sled-sprocket")] == [1, 2]
    first = service.get_revision(seeded_session, "subsystems", "thesis-sled-sprocket", 1)
    assert first.spec.get("parameters") == {}  # revision 1 untouched
    changes = service.diff(seeded_session, "subsystems", "thesis-sled-sprocket", 1, 2)
    assert changes == [{"path": "parameters.teeth", "from": None, "to": {"value": 9.0, "estimate": "test"}}]


def test_out_of_bounds_value_is_rejected_and_nothing_stored(seeded_session: Session) -> None:
    spec = _latest_sprocket(seeded_session)
    spec["parameters"] = {"pitch_radius_mm": {"value": 0.0, "estimate": "zero radius"}}
    with pytest.raises(InvalidSpecError, match="parameters.pitch_radius_mm"):
        service.update(seeded_session, "subsystems", "thesis-sled-sprocket", 1, spec, "alice")
    assert len(service.list_revisions(seeded_session, "subsystems", "thesis-sled-sprocket")) == 1


def test_delete_refuses_while_referenced(seeded_session: Session) -> None:
    with pytest.raises(ConflictError, match="thesis-sled"):
        service.delete(seeded_session, "subsystems", "thesis-sled-track")
    service.delete(seeded_session, "assemblies", "thesis-sled")
    service.delete(seeded_session, "assemblies", "thesis-sled-snow")
    service.delete(seeded_session, "assemblies", "thesis-sled-type1")
    service.delete(seeded_session, "subsystems", "thesis-sled-track")
    assert service.list_latest(seeded_session, "assemblies").total == 0


def test_export_to_an_empty_database_keeps_hashes(seeded_session: Session, sqlite_engine: Engine) -> None:
    from telasto.db.session import session_factory
    from telasto.library import exchange

    text = exchange.export_text(seeded_session, "assemblies", "thesis-sled", "yaml")
    with session_factory(sqlite_engine)() as empty:
        outcomes = exchange.import_text(empty, text, "importer")
        assert {outcome.status for outcome in outcomes} == {"created"}
        for outcome in outcomes:
            original = service.get_revision(seeded_session, outcome.kind, outcome.name)
            assert outcome.content_hash == original.content_hash
        assert service.list_latest(empty, "assemblies").total == 1
