"""Load the packaged seed library (``library/seed/**.yaml``) into the database, idempotently.

A seed spec is skipped when its item already holds a revision with the same content hash. A changed seed
(a new release, or a file in ``seed/calibrated/``) becomes a new revision only while the latest revision is
the seed's own: edits made by users are never buried under seed data.
"""

from __future__ import annotations

from pathlib import Path

from sqlalchemy import Engine, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from telasto.db.models_library import DesignItem, DesignRevision
from telasto.db.session import session_factory
from telasto.library import service
from telasto.library.bundle import KIND_ORDER
from telasto.library.resolve import StoredSpec
from telasto.library.seed_files import SEED_DIR, load_seed_library
from telasto.library.specs import KIND_OF_TYPE

SEED_USER = "seed"


def _ordered(specs: list[StoredSpec]) -> list[StoredSpec]:
    return sorted(specs, key=lambda s: (KIND_ORDER.index(KIND_OF_TYPE[s.spec.type]), s.spec.name, s.revision))


def _apply(session: Session, stored: StoredSpec) -> bool:
    """Store one seed revision if needed; True when something was written."""
    kind = KIND_OF_TYPE[stored.spec.type]
    item = session.scalar(select(DesignItem).where(DesignItem.kind == kind, DesignItem.name == stored.spec.name))
    if item is None:
        service.store_new(session, stored.spec, SEED_USER)
        return True
    hashes = set(session.scalars(select(DesignRevision.content_hash).where(DesignRevision.item_id == item.id)))
    if stored.content_hash in hashes:
        return False
    latest = service.get_revision(session, kind, item.name)
    if latest.created_by != SEED_USER:
        return False
    service.check_references(session, stored.spec)
    service.add_revision(session, item, stored.spec, SEED_USER)
    return True


def ensure_seeded(session: Session | Engine, seed_dir: Path = SEED_DIR) -> int:
    """Write the seed specs that are missing; returns how many revisions were added (0 when up to date).

    Takes a session, or an engine to open one on.
    """
    if isinstance(session, Engine):
        with session_factory(session)() as own_session:
            return ensure_seeded(own_session, seed_dir)
    written = 0
    try:
        for stored in _ordered(load_seed_library(seed_dir).all_specs()):
            if _apply(session, stored):
                session.flush()
                written += 1
        session.commit()
    except IntegrityError:
        # another process seeded at the same moment: its rows are as good as ours
        session.rollback()
        return 0
    except Exception:
        session.rollback()
        raise
    return written


def prepare_database(url: str) -> None:
    """Bring the database at ``url`` to the current schema with the built-in projects and designs (idempotent).

    The one start-up of every process that opens the database: the server and every CLI command, so that a
    new database sees the seed designs whichever command touches it first.
    """
    from telasto.auth.service import ensure_builtin_projects
    from telasto.db.session import make_engine, upgrade_database

    upgrade_database(url)
    engine = make_engine(url)
    try:
        with engine.begin() as connection:
            ensure_builtin_projects(connection)
        ensure_seeded(engine)
    finally:
        engine.dispose()
