"""The same schemathesis fuzz in team mode (``auth=required``): a logged-in owner of project ``fz``.

Team mode runs code embedded mode never does: the token lookup on every request, project scoping of lists,
look-ups and new items (``?project=``), members and tokens. The fuzzer's user owns ``fz`` (made through the
API); ``project`` is sometimes swapped for ``fz``, ``builtin`` or ``default`` (where the user is no member).
A fresh token per operation: a fuzzed logout or token revocation must not blind the operations after it.
Only the examples and fuzzing phases: the boundary values of the coverage phase are the embedded run's subject
(tests/fuzz/test_openapi_fuzz.py).
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import schemathesis
from fastapi import FastAPI
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from sqlalchemy import Engine
from telasto.api.routers.jobs import get_resolver
from telasto.auth import service
from telasto.db.session import make_engine, session_factory

from .test_openapi_fuzz import KNOWN_NAMES, _refuse_runs, build_app, excluded_checks

MAX_EXAMPLES = int(os.environ.get("TELASTO_FUZZ_EXAMPLES", "2"))
USER = "fuzzer"
PROJECTS = ["fz", "builtin", "default"]

schema = schemathesis.openapi.from_dict(build_app(Path("/nonexistent-fuzz-dir"), auth="required").openapi())
# No coverage phase here: its boundary values are the embedded run's subject; this run varies who asks and where.
schema.config.phases.update(phases=["examples", "fuzzing"])


@schema.hook
def flatmap_query(context: schemathesis.HookContext, query: dict[str, Any] | None) -> Any:
    """Keep the generated ``project`` or name one that exists (the user owns ``fz``)."""
    if not query or "project" not in query:
        return st.just(query)
    return st.sampled_from([query["project"], *PROJECTS]).map(lambda project: {**query, "project": project})


@schema.hook
def flatmap_path_parameters(context: schemathesis.HookContext, path_parameters: dict[str, Any] | None) -> Any:
    """An existing design or soil name now and then (ids stay generated: they may be the fuzzer's tokens)."""
    if not path_parameters or context.operation is None or "name" not in path_parameters:
        return st.just(path_parameters)
    known = KNOWN_NAMES.get(context.operation.path.split("/")[2], [])
    return st.sampled_from([path_parameters["name"], *known]).map(lambda name: {**path_parameters, "name": name})


@pytest.fixture(scope="module")
def team_db(_seeded_sqlite_file: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Path, Engine]]:
    """A private copy of the seeded database holding the user ``fuzzer``, and an engine on it."""
    folder = tmp_path_factory.mktemp("fuzz-team")
    shutil.copyfile(_seeded_sqlite_file, folder / "telasto.db")
    engine = make_engine(f"sqlite:///{folder / 'telasto.db'}")
    with session_factory(engine)() as session:
        service.add_user(session, USER)
    yield folder, engine
    engine.dispose()


def _new_token(engine: Engine) -> str:
    with session_factory(engine)() as session:
        _token, secret = service.create_token(session, USER, "fuzz")
        return secret


@pytest.fixture(scope="module")
def team_app(team_db: tuple[Path, Engine]) -> Iterator[FastAPI]:
    """The app in team mode, the fuzzer owning project ``fz`` (made through the API)."""
    folder, engine = team_db
    app = build_app(folder, auth="required")
    app.dependency_overrides[get_resolver] = lambda: _refuse_runs
    owner = TestClient(app, headers={"Authorization": f"Bearer {_new_token(engine)}"})
    made = owner.post("/api/projects", json={"name": "fz"})
    assert made.status_code == 201, made.text
    yield app
    state_engine: Any = getattr(app.state, "engine", None)
    if state_engine is not None:
        state_engine.dispose()


@pytest.fixture
def token(team_db: tuple[Path, Engine]) -> str:
    """A fresh token per operation."""
    return _new_token(team_db[1])


@schema.parametrize()
@settings(
    max_examples=MAX_EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.filter_too_much,
        HealthCheck.data_too_large,
        HealthCheck.function_scoped_fixture,
    ],
)
def test_openapi_operation_in_team_mode(case: schemathesis.Case, team_app: FastAPI, token: str) -> None:
    """Any generated request of a logged-in owner: never a server error; a declared answer matches its schema."""
    headers = {"Authorization": f"Bearer {token}"}
    # the schema's app: the auth check re-sends the request without (and with a wrong) token to the same app
    case.operation.schema.app = team_app
    case.call_and_validate(app=team_app, headers=headers, excluded_checks=excluded_checks(case), timeout=30)
