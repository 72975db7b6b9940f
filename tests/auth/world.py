"""A team-mode world for the access tests: users with each role, a project full of items, a client per user.

Project ``p1``: owner ``olga``, member ``mia``, viewer ``vic``; ``nora`` owns only ``p2`` (a real user who
is no member of p1); ``rex`` was a member of p1 whose token is revoked. Every kind of item exists in p1:
a copy of a seed template, subsystem, assembly and material, a finished job with results, a study.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from fastapi import FastAPI
from fastapi.testclient import TestClient
from sqlalchemy import Engine, update
from sqlalchemy.orm import Session
from telasto.api.app import create_app
from telasto.api.deps import get_engine
from telasto.auth import service
from telasto.auth.access import Principal
from telasto.config import Settings
from telasto.db.models_jobs import Job, JobResult
from telasto.db.models_studies import Study
from telasto.db.session import session_factory
from telasto_jobs.db import utcnow
from telasto_jobs.queue import make_queue
from telasto_jobs.storage import encode_poses, encode_series

ROLES = ("owner", "member", "viewer", "outsider", "anonymous", "revoked")
USERS = {"owner": "olga", "member": "mia", "viewer": "vic", "outsider": "nora", "revoked": "rex"}
KINDS = ("templates", "subsystems", "assemblies", "materials")
SEED_OF_KIND = {
    "templates": "rig-type1",
    "subsystems": "thesis-sled-sprocket",
    "assemblies": "thesis-sled-type1",
    "materials": "rubber-on-asphalt",
}
ADMIN = Principal(name="admin", everywhere=True)
RUN = {"speed_kmh": 20.0, "end_time_s": 1.0, "reuse": False}


def team_app(engine: Engine, tmp_path: Path, **overrides: Any) -> FastAPI:
    """The real app in team mode (``auth=required``) on ``engine``, with a queue under ``tmp_path``."""
    settings = Settings(
        storage_dir=tmp_path,
        auth="required",
        prepare_database=False,
        viewer_enabled=False,
        embedded_worker=False,
        **overrides,
    )
    app = create_app(settings)
    app.dependency_overrides[get_engine] = lambda: engine
    app.state.telasto_jobs_queue = make_queue(settings)
    return app


@dataclass
class World:
    app: FastAPI
    engine: Engine
    tokens: dict[str, str] = field(default_factory=dict)  # role -> secret
    job_id: int = 0
    study_id: int = 0

    def client(self, role: str) -> TestClient:
        headers = {"Authorization": f"Bearer {self.tokens[role]}"} if role in self.tokens else {}
        return TestClient(self.app, headers=headers, follow_redirects=False)

    def session(self) -> Session:
        return session_factory(self.engine)()

    def name(self, kind: str) -> str:
        return f"p1-{kind}"

    def spec_copy(self, kind: str, name: str | None = None) -> dict[str, Any]:
        """A p1 item's spec under a new name (unique by default)."""
        owner = self.client("owner")
        spec = dict(owner.get(f"/api/{kind}/{self.name(kind)}", params={"project": "p1"}).json()["spec"])
        spec["name"] = name or f"x{uuid.uuid4().hex[:10]}"
        return spec

    def new_item(self, kind: str) -> str:
        spec = self.spec_copy(kind)
        response = self.client("owner").post(f"/api/{kind}", params={"project": "p1"}, json=spec)
        assert response.status_code == 201, response.text
        return str(spec["name"])

    def new_job(self) -> int:
        body = {**RUN, "assembly": self.name("assemblies")}
        response = self.client("owner").post("/api/jobs", params={"project": "p1"}, json=body)
        assert response.status_code == 202, response.text
        return int(response.json()["id"])

    def new_study(self) -> int:
        """A copy of the p1 study (its row only: enough to read, extend or cancel)."""
        with self.session() as session:
            source = session.get(Study, self.study_id)
            assert source is not None
            copy = Study(
                project_id=source.project_id,
                name=f"s{uuid.uuid4().hex[:8]}",
                description="",
                base_assembly=source.base_assembly,
                base_revision=source.base_revision,
                spec=source.spec,
                settings=source.settings,
                speeds_kmh=list(source.speeds_kmh),
                created_by="olga",
                created_at=source.created_at,
            )
            session.add(copy)
            session.commit()
            return copy.id

    def new_user(self) -> str:
        name = f"u{uuid.uuid4().hex[:10]}"
        with self.session() as session:
            service.add_user(session, name)
        return name

    def new_member(self) -> str:
        name = self.new_user()
        with self.session() as session:
            service.set_member(session, ADMIN, "p1", name, "viewer")
        return name

    def own_token_id(self, role: str) -> int:
        with self.session() as session:
            token, _secret = service.create_token(session, USERS.get(role, "olga"), "spare")
            return token.id


def build_world(engine: Engine, tmp_path: Path, **overrides: Any) -> World:
    """Users, memberships and p1's items (made through the API as p1's owner)."""
    world = World(app=team_app(engine, tmp_path, **overrides), engine=engine)
    with world.session() as session:
        for user in USERS.values():
            service.add_user(session, user, "correct horse")
        service.create_project(session, "p1", service.principal_of(session, service.get_user(session, "olga")))
        service.create_project(session, "p2", service.principal_of(session, service.get_user(session, "nora")))
        for user, role in (("mia", "member"), ("vic", "viewer"), ("rex", "member")):
            service.set_member(session, ADMIN, "p1", user, role)
        for role, user in USERS.items():
            world.tokens[role] = service.create_token(session, user, "test")[1]
        service.revoke_token(session, service.list_tokens(session, service.get_user(session, "rex").id)[0][0].id)
    _fill_project(world)
    return world


def _fill_project(world: World) -> None:
    owner = world.client("owner")
    for kind in KINDS:  # subsystems and assemblies still name the built-in specs they use
        spec = dict(owner.get(f"/api/{kind}/{SEED_OF_KIND[kind]}").json()["spec"])
        spec["name"] = world.name(kind)
        response = owner.post(f"/api/{kind}", params={"project": "p1"}, json=spec)
        assert response.status_code == 201, response.text
    world.job_id = world.new_job()
    _finish(world, world.job_id)
    study = {
        "name": "p1-study",
        "base": {"assembly": world.name("assemblies")},
        "speeds_kmh": [20],
        "settings": {"end_time_s": 1.0, "window_s": [0.5, 1.0]},
    }
    response = owner.post("/api/studies", params={"project": "p1"}, json=study)
    assert response.status_code == 201, response.text
    world.study_id = int(response.json()["id"])


def _finish(world: World, job_id: int) -> None:
    """Mark the job succeeded with small stored results (no simulation needed to test access)."""
    series = encode_series({"time_s": np.arange(3.0), "sprocket_torque_nm": np.ones(3)})
    poses = encode_poses(np.arange(2.0), np.zeros((2, 4, 3)))
    with world.session() as session:
        session.execute(
            update(Job).where(Job.id == job_id).values(state="succeeded", progress=1.0, finished_at=utcnow())
        )
        session.add(JobResult(job_id=job_id, series_parquet=series, poses_parquet=poses, created_at=utcnow()))
        session.commit()
