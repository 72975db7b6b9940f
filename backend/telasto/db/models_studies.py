"""Tables of design studies and measured data.

A study is a base assembly revision, its variants (each one an assembly revision in the library) and one run
per variant x speed (a job of the queue). The comparison is computed from the jobs' summaries when asked,
never stored, so it cannot go stale. A measurement keeps its series as little-endian float64 bytes (3 x N:
time, speed, sprocket torque) - compact, exact and independent of the database kind.
"""

from __future__ import annotations

from datetime import datetime
from typing import Any

from sqlalchemy import JSON, DateTime, Float, ForeignKey, Integer, LargeBinary, String, Text, UniqueConstraint
from sqlalchemy.orm import Mapped, mapped_column, relationship

from telasto.db.base import Base


class Study(Base):
    __tablename__ = "studies"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    name: Mapped[str] = mapped_column(String(120), index=True)
    project_id: Mapped[int] = mapped_column(ForeignKey("projects.id"), index=True, default=2)
    description: Mapped[str] = mapped_column(Text, default="")
    base_assembly: Mapped[str] = mapped_column(String(200))
    base_revision: Mapped[int] = mapped_column(Integer)
    spec: Mapped[dict[str, Any]] = mapped_column(JSON, doc="the study spec as submitted (extensions appended)")
    settings: Mapped[dict[str, Any]] = mapped_column(JSON, doc="RunSettings shared by every run")
    speeds_kmh: Mapped[list[float]] = mapped_column(JSON)
    created_by: Mapped[str] = mapped_column(String(200))
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
    cancelled_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)

    variants: Mapped[list[StudyVariant]] = relationship(
        back_populates="study", order_by="StudyVariant.position", cascade="all, delete-orphan"
    )
    runs: Mapped[list[StudyRun]] = relationship(back_populates="study", cascade="all, delete-orphan")


class StudyVariant(Base):
    __tablename__ = "study_variants"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    study_id: Mapped[int] = mapped_column(ForeignKey("studies.id", ondelete="CASCADE"), index=True)
    position: Mapped[int] = mapped_column(Integer)
    name: Mapped[str] = mapped_column(String(240))
    source: Mapped[str] = mapped_column(String(16), doc="baseline | explicit | grid")
    changes: Mapped[dict[str, Any]] = mapped_column(JSON)
    assembly: Mapped[str] = mapped_column(String(200))
    assembly_revision: Mapped[int] = mapped_column(Integer)

    study: Mapped[Study] = relationship(back_populates="variants")

    __table_args__ = (UniqueConstraint("study_id", "name", name="uq_study_variants_study_id_name"),)


class StudyRun(Base):
    __tablename__ = "study_runs"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    study_id: Mapped[int] = mapped_column(ForeignKey("studies.id", ondelete="CASCADE"), index=True)
    variant_id: Mapped[int] = mapped_column(ForeignKey("study_variants.id", ondelete="CASCADE"))
    speed_kmh: Mapped[float] = mapped_column(Float)
    job_id: Mapped[int] = mapped_column(ForeignKey("jobs.id"), index=True)

    study: Mapped[Study] = relationship(back_populates="runs")
    variant: Mapped[StudyVariant] = relationship()

    __table_args__ = (UniqueConstraint("variant_id", "speed_kmh", name="uq_study_runs_variant_id_speed_kmh"),)


class Measurement(Base):
    """A measured time series, torque already converted to the sprocket (thesis eq. 23 when engine side)."""

    __tablename__ = "measurements"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    name: Mapped[str] = mapped_column(String(200), index=True)
    description: Mapped[str] = mapped_column(Text, default="")
    sensor_side: Mapped[str] = mapped_column(String(16), doc="sprocket | engine")
    gear_ratio: Mapped[float | None] = mapped_column(Float, nullable=True)
    efficiency: Mapped[float | None] = mapped_column(Float, nullable=True)
    n_samples: Mapped[int] = mapped_column(Integer)
    t_start_s: Mapped[float] = mapped_column(Float)
    t_end_s: Mapped[float] = mapped_column(Float)
    series: Mapped[bytes] = mapped_column(LargeBinary, doc="float64 LE, 3 x n_samples: time_s, speed_kmh, torque")
    created_by: Mapped[str] = mapped_column(String(200))
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
