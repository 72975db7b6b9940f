"""Import (``POST /api/import`` and ``telasto import``) looks names up in the requested project only.

An item named like one of another project is created in the requested project; the other project's item is
neither revised nor reported. Own items are revised or left unchanged, built-in ones stay read-only.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from sqlalchemy import Engine, select
from telasto.auth import service
from telasto.cli import main as cli_main
from telasto.config import get_settings
from telasto.db.models_auth import Project
from telasto.db.models_library import DesignItem

from .world import ADMIN, World, build_world

P1, P2 = {"project": "p1"}, {"project": "p2"}


@pytest.fixture
def world(seeded_sqlite_engine: Engine, tmp_path: Path) -> World:
    return build_world(seeded_sqlite_engine, tmp_path)


def _import(world: World, role: str, spec: dict[str, Any], params: dict[str, str] | None = None) -> Any:
    return world.client(role).post("/api/import", params=params, content=json.dumps(spec))


def _items_named(world: World, name: str) -> dict[str, int]:
    """Project name -> latest revision of every item called ``name`` (read from the database)."""
    with world.session() as session:
        rows = session.execute(
            select(Project.name, DesignItem.latest_revision)
            .join(Project, Project.id == DesignItem.project_id)
            .where(DesignItem.name == name)
        )
        return {project: revision for project, revision in rows}


def _changed(spec: dict[str, Any], mu: float) -> dict[str, Any]:
    return {**spec, "mu_static": {**spec["mu_static"], "value": mu}}


def test_a_name_of_another_project_is_created_in_the_requested_one(world: World) -> None:
    name = world.name("materials")  # exists in p1 only; nora owns p2 and is no member of p1
    spec = world.spec_copy("materials", name)
    first = _import(world, "outsider", spec, P2)
    assert first.status_code == 200, first.text
    assert [(i["name"], i["status"], i["revision"]) for i in first.json()["items"]] == [(name, "created", 1)]
    again = _import(world, "outsider", _changed(spec, 0.95), P2)
    assert [(i["status"], i["revision"]) for i in again.json()["items"]] == [("revised", 2)]
    assert _items_named(world, name) == {"p1": 1, "p2": 2}  # p1's item untouched
    own = world.client("owner").get(f"/api/materials/{name}", params=P1).json()
    assert own["revision"] == 1 and own["spec"]["mu_static"]["value"] == spec["mu_static"]["value"]
    theirs = world.client("outsider").get(f"/api/materials/{name}", params=P2).json()
    assert theirs["spec"]["mu_static"]["value"] == 0.95


def test_the_default_project_does_not_reach_into_other_projects(world: World) -> None:
    """No ``?project=``: the default project (nora is made a member of it), never p1 where the name lives."""
    name = world.name("materials")
    with world.session() as session:
        service.set_member(session, ADMIN, "default", "nora", "member")
    response = _import(world, "outsider", _changed(world.spec_copy("materials", name), 0.5))
    assert response.status_code == 200, response.text
    assert response.json()["items"][0]["status"] == "created"
    assert _items_named(world, name) == {"p1": 1, "default": 1}


def test_members_revise_their_own_items_and_others_get_no_answer(world: World) -> None:
    name = world.name("materials")
    spec = world.spec_copy("materials", name)
    unchanged = _import(world, "member", spec, P1)
    assert unchanged.json()["items"][0]["status"] == "unchanged"
    revised = _import(world, "member", _changed(spec, 0.85), P1)
    assert [(i["status"], i["revision"]) for i in revised.json()["items"]] == [("revised", 2)]
    assert _import(world, "viewer", _changed(spec, 0.8), P1).status_code == 403
    hidden = _import(world, "outsider", _changed(spec, 0.8), P1)
    assert hidden.status_code == 404 and "project" in hidden.text and name not in hidden.text
    assert _items_named(world, name) == {"p1": 2}


def test_a_builtin_name_stays_read_only_for_a_project_member(world: World) -> None:
    builtin = world.client("outsider").get("/api/materials/rubber-on-asphalt").json()["spec"]
    response = _import(world, "outsider", _changed(builtin, 0.99), P2)
    assert response.status_code == 403 and "read-only" in response.text
    assert _items_named(world, "rubber-on-asphalt") == {"builtin": 1}


def test_cli_import_creates_in_the_named_project_only(
    world: World, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    name = world.name("materials")
    bundle = tmp_path / "material.json"
    bundle.write_text(json.dumps(_changed(world.spec_copy("materials", name), 0.6)), encoding="utf-8")
    monkeypatch.setenv("TELASTO_DATABASE_URL", world.engine.url.render_as_string(hide_password=False))
    get_settings.cache_clear()
    try:
        assert cli_main(["import", str(bundle)]) == 0  # the default project
        assert cli_main(["import", str(bundle), "--project", "p2"]) == 0
        assert cli_main(["import", str(bundle), "--project", "p2"]) == 0
        assert cli_main(["import", str(bundle), "--project", "nowhere"]) == 2
    finally:
        get_settings.cache_clear()
    out = capsys.readouterr()
    assert [line.split()[0] for line in out.out.splitlines()] == ["created", "created", "unchanged"]
    assert "--project: no project named 'nowhere'" in out.err
    assert _items_named(world, name) == {"p1": 1, "default": 1, "p2": 1}
