"""Tables of the design library: named items, their immutable revisions, and what each revision references.

An item (kind + name) has revisions 1..n; a revision is never changed, an edit adds one. ``content_hash`` is
the sha256 of the canonical JSON of the spec (``telasto.library.canonical``). An item belongs to a project
(``telasto.db.models_auth``); its name is unique within that project. ``design_references`` lists, per
revision, the specs it names (kind + name), so that a delete can refuse while anything refers to the item.
"""

from __future__ import annotations

from datetime import datetime
from typing import Any

from sqlalchemy import JSON, DateTime, ForeignKey, Integer, String, UniqueConstraint
from sqlalchemy.orm import Mapped, mapped_column, relationship

from telasto.auth.constants import DEFAULT_PROJECT_ID
from telasto.db.base import Base

KIND_LENGTH = 16
NAME_LENGTH = 120


class DesignItem(Base):
    __tablename__ = "design_items"
    __table_args__ = (UniqueConstraint("project_id", "kind", "name"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    project_id: Mapped[int] = mapped_column(
        ForeignKey("projects.id"), index=True, default=DEFAULT_PROJECT_ID, doc="names are unique per project"
    )
    kind: Mapped[str] = mapped_column(String(KIND_LENGTH), doc="templates|subsystems|assemblies|materials")
    name: Mapped[str] = mapped_column(String(NAME_LENGTH), index=True)
    template: Mapped[str] = mapped_column(String(40), doc="template kind of the latest revision")
    latest_revision: Mapped[int] = mapped_column(Integer)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
    updated_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))

    revisions: Mapped[list[DesignRevision]] = relationship(
        back_populates="item",
        cascade="all, delete-orphan",
        passive_deletes=True,
        order_by="DesignRevision.revision",
    )


class DesignRevision(Base):
    __tablename__ = "design_revisions"
    __table_args__ = (UniqueConstraint("item_id", "revision"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    item_id: Mapped[int] = mapped_column(ForeignKey("design_items.id", ondelete="CASCADE"), index=True)
    revision: Mapped[int] = mapped_column(Integer)
    content_hash: Mapped[str] = mapped_column(String(64), index=True)
    spec: Mapped[dict[str, Any]] = mapped_column(JSON)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
    created_by: Mapped[str] = mapped_column(String(200))

    item: Mapped[DesignItem] = relationship(back_populates="revisions")
    references: Mapped[list[DesignReference]] = relationship(
        back_populates="revision_row", cascade="all, delete-orphan", passive_deletes=True
    )


class DesignReference(Base):
    """Revision ``revision_id`` names the spec ``kind``/``name`` (a template, subsystem or material)."""

    __tablename__ = "design_references"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    revision_id: Mapped[int] = mapped_column(ForeignKey("design_revisions.id", ondelete="CASCADE"), index=True)
    kind: Mapped[str] = mapped_column(String(KIND_LENGTH), index=True)
    name: Mapped[str] = mapped_column(String(NAME_LENGTH), index=True)

    revision_row: Mapped[DesignRevision] = relationship(back_populates="references")
