"""Teams: users, API tokens, projects and members; every design item, job and study belongs to a project.

Existing rows move to a project: the seed designs (written by ``seed``) to the built-in project (id 1),
everything else to the default project (id 2). Design names become unique per project.

Revision ID: 0004_teams
Revises: 0003_studies
"""

from __future__ import annotations

from datetime import UTC, datetime

import sqlalchemy as sa
from alembic import op

revision = "0004_teams"
down_revision = "0003_studies"
branch_labels = None
depends_on = None

TZ = sa.DateTime(timezone=True)
BUILTIN_ID, DEFAULT_ID = 1, 2
SEED_USER = "seed"  # telasto.library.seed.SEED_USER, frozen here as migrations must not import app code


def _sqlite_foreign_keys(on: bool) -> None:
    """Switch SQLite's foreign-key enforcement (a no-op inside a transaction, so end the open one first).

    Batch mode copies a table and drops the old one; with foreign keys on, that drop cascades and would
    delete every design revision and study run. This makes the SQLite upgrade commit in three steps."""
    bind = op.get_bind()
    raw = bind.connection.dbapi_connection
    if raw is not None and raw.in_transaction:
        raw.commit()
    bind.exec_driver_sql(f"PRAGMA foreign_keys={'ON' if on else 'OFF'}")
    if bool(bind.exec_driver_sql("PRAGMA foreign_keys").scalar()) != on:
        raise RuntimeError("could not switch SQLite foreign keys; run 'telasto db upgrade' on its own")


def upgrade() -> None:
    sqlite = op.get_bind().dialect.name == "sqlite"
    if sqlite:
        _sqlite_foreign_keys(False)
    _create_auth_tables()
    _create_projects()
    with op.batch_alter_table("design_items") as batch:
        batch.add_column(sa.Column("project_id", sa.Integer(), nullable=False, server_default=str(DEFAULT_ID)))
        batch.create_foreign_key("fk_design_items_project_id_projects", "projects", ["project_id"], ["id"])
        batch.drop_constraint("uq_design_items_kind", type_="unique")
        batch.create_unique_constraint("uq_design_items_project_id", ["project_id", "kind", "name"])
        batch.create_index("ix_design_items_project_id", ["project_id"])
    _move_seed_items()
    with op.batch_alter_table("jobs") as batch:
        batch.add_column(sa.Column("project_id", sa.Integer(), nullable=False, server_default=str(DEFAULT_ID)))
        batch.add_column(sa.Column("cancelled_by", sa.String(200), nullable=True))
        batch.add_column(sa.Column("cancelled_at", TZ, nullable=True))
        batch.create_index("ix_jobs_project_id", ["project_id"])
    with op.batch_alter_table("studies") as batch:
        batch.add_column(sa.Column("project_id", sa.Integer(), nullable=False, server_default=str(DEFAULT_ID)))
        batch.create_foreign_key("fk_studies_project_id_projects", "projects", ["project_id"], ["id"])
        batch.create_index("ix_studies_project_id", ["project_id"])
    if sqlite:
        problems = op.get_bind().exec_driver_sql("PRAGMA foreign_key_check").fetchall()
        if problems:
            raise RuntimeError(f"foreign keys broken by the upgrade: {problems[:5]}")
        _sqlite_foreign_keys(True)


def _create_auth_tables() -> None:
    op.create_table(
        "users",
        sa.Column("id", sa.Integer(), primary_key=True, autoincrement=True),
        sa.Column("name", sa.String(200), nullable=False),
        sa.Column("password_hash", sa.String(300), nullable=True),
        sa.Column("created_at", TZ, nullable=False),
        sa.PrimaryKeyConstraint("id", name="pk_users"),
        sa.UniqueConstraint("name", name="uq_users_name"),
    )
    op.create_table(
        "api_tokens",
        sa.Column("id", sa.Integer(), primary_key=True, autoincrement=True),
        sa.Column("user_id", sa.Integer(), nullable=False),
        sa.Column("token_hash", sa.String(64), nullable=False),
        sa.Column("label", sa.String(120), nullable=False),
        sa.Column("created_at", TZ, nullable=False),
        sa.Column("revoked_at", TZ, nullable=True),
        sa.PrimaryKeyConstraint("id", name="pk_api_tokens"),
        sa.ForeignKeyConstraint(["user_id"], ["users.id"], ondelete="CASCADE", name="fk_api_tokens_user_id_users"),
        sa.UniqueConstraint("token_hash", name="uq_api_tokens_token_hash"),
    )
    op.create_index("ix_api_tokens_user_id", "api_tokens", ["user_id"])
    op.create_table(
        "projects",
        sa.Column("id", sa.Integer(), primary_key=True, autoincrement=True),
        sa.Column("name", sa.String(120), nullable=False),
        sa.Column("builtin", sa.Boolean(), nullable=False),
        sa.Column("created_by", sa.String(200), nullable=False),
        sa.Column("created_at", TZ, nullable=False),
        sa.PrimaryKeyConstraint("id", name="pk_projects"),
        sa.UniqueConstraint("name", name="uq_projects_name"),
    )
    op.create_table(
        "project_members",
        sa.Column("id", sa.Integer(), primary_key=True, autoincrement=True),
        sa.Column("project_id", sa.Integer(), nullable=False),
        sa.Column("user_id", sa.Integer(), nullable=False),
        sa.Column("role", sa.String(16), nullable=False),
        sa.PrimaryKeyConstraint("id", name="pk_project_members"),
        sa.ForeignKeyConstraint(
            ["project_id"], ["projects.id"], ondelete="CASCADE", name="fk_project_members_project_id_projects"
        ),
        sa.ForeignKeyConstraint(["user_id"], ["users.id"], ondelete="CASCADE", name="fk_project_members_user_id_users"),
        sa.UniqueConstraint("project_id", "user_id", name="uq_project_members_project_id"),
    )
    op.create_index("ix_project_members_project_id", "project_members", ["project_id"])
    op.create_index("ix_project_members_user_id", "project_members", ["user_id"])


def _create_projects() -> None:
    """The built-in and the default project, with fixed ids (the models and services name them)."""
    projects = sa.table(
        "projects",
        sa.column("id", sa.Integer()),
        sa.column("name", sa.String()),
        sa.column("builtin", sa.Boolean()),
        sa.column("created_by", sa.String()),
        sa.column("created_at", TZ),
    )
    now = datetime.now(UTC)
    op.bulk_insert(
        projects,
        [
            {"id": BUILTIN_ID, "name": "builtin", "builtin": True, "created_by": SEED_USER, "created_at": now},
            {"id": DEFAULT_ID, "name": "default", "builtin": False, "created_by": SEED_USER, "created_at": now},
        ],
    )
    if op.get_bind().dialect.name == "postgresql":  # explicit ids leave the serial behind: move it on
        op.execute("SELECT setval(pg_get_serial_sequence('projects', 'id'), 2)")


def _move_seed_items() -> None:
    """Items whose first revision the seed loader wrote are the built-in designs."""
    op.execute(
        sa.text(
            "UPDATE design_items SET project_id = :builtin WHERE id IN ("
            "SELECT item_id FROM design_revisions WHERE revision = 1 AND created_by = :seed)"
        ).bindparams(builtin=BUILTIN_ID, seed=SEED_USER)
    )


def downgrade() -> None:
    sqlite = op.get_bind().dialect.name == "sqlite"
    if sqlite:
        _sqlite_foreign_keys(False)
    with op.batch_alter_table("studies") as batch:
        batch.drop_index("ix_studies_project_id")
        batch.drop_constraint("fk_studies_project_id_projects", type_="foreignkey")
        batch.drop_column("project_id")
    with op.batch_alter_table("jobs") as batch:
        batch.drop_index("ix_jobs_project_id")
        batch.drop_column("cancelled_at")
        batch.drop_column("cancelled_by")
        batch.drop_column("project_id")
    with op.batch_alter_table("design_items") as batch:
        batch.drop_index("ix_design_items_project_id")
        batch.drop_constraint("uq_design_items_project_id", type_="unique")
        batch.create_unique_constraint("uq_design_items_kind", ["kind", "name"])
        batch.drop_constraint("fk_design_items_project_id_projects", type_="foreignkey")
        batch.drop_column("project_id")
    for table in ("project_members", "projects", "api_tokens", "users"):
        op.drop_table(table)
    if sqlite:
        _sqlite_foreign_keys(True)
