"""Schemathesis fuzz of every operation of the OpenAPI schema with every check: the document tells the truth.

The schema comes from the app itself (``create_app(...).openapi()``, no database touched at import). Each
operation is called in-process (ASGI) against one app on a copy of the seeded SQLite database; neither the
embedded worker nor the viewer is started and the lifespan is replaced by a no-op (no reaper thread).

- Path parameters are sometimes swapped for names and ids that exist (seed designs, soils, example studies,
  two jobs made before the fuzz), so the fuzz reaches past the 404 into the item routes.
- Those two jobs are cancelled at once (a final state: their event streams end); afterwards the run resolver
  refuses every assembly, so fuzzed submissions are validated to the end of the settings but queue no rows
  and no simulation ever runs.
- Examples per operation are few and the run is derandomized: the module fits the default test run and a
  failure reproduces. ``TELASTO_FUZZ_EXAMPLES=200`` runs a deeper search by hand.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import AsyncIterator, Iterator
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Any

import pytest
import schemathesis
import yaml
from fastapi import FastAPI
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from schemathesis.specs.openapi.checks import negative_data_rejection, positive_data_acceptance
from telasto.api.app import create_app
from telasto.api.routers.jobs import get_resolver
from telasto.api.routers.study_examples import example_files, get_examples_dir
from telasto.config import Settings
from telasto.library.seed_files import SEED_DIR
from telasto.terra.soils import load_library
from telasto_jobs.errors import JobConflictError

# Examples per operation and generation mode (the coverage phase adds its boundary cases on top).
MAX_EXAMPLES = int(os.environ.get("TELASTO_FUZZ_EXAMPLES", "2"))
# Every check runs (status codes, content types, schemas, headers, positive and negative data, 405 + Allow,
# auth). One exception: these operations have rules beyond what JSON Schema states (a document's own syntax,
# cross-field or library rules), so a schema-valid request may be refused with 422 naming the rule; for them
# "valid data is accepted" cannot hold.
SEMANTIC_RULES = {
    **{
        f"{method} /api/{kind}{tail}": "a spec: references resolve in the library, templates check geometry"
        for kind in ("templates", "subsystems", "assemblies", "materials")
        for method, tail in (("POST", ""), ("PUT", "/{name}"))
    },
    "POST /api/import": "YAML or JSON text of specs or a bundle",
    "POST /api/jobs": "the window must lie in the run, end_time_s under the server's limit, known solver keys",
    "POST /api/ensembles": "a type-1 assembly of the library, speeds listed once, the window inside the run",
    "POST /api/studies": "YAML or JSON text of a study spec",
    "POST /api/studies/check": "YAML or JSON text of a study spec",
    "POST /api/studies/{study_id}/variants": "YAML or JSON text of variants",
    "POST /api/measurements": "CSV text with its columns and numbers",
    "POST /api/validation": "the runs and the measurement must overlap in speed and time",
    "POST /api/terra/track": "a soil that cannot carry the load is physically unusable",
    "POST /api/terra/curve": "a soil that cannot carry the load is physically unusable",
    "POST /api/terra/import": "an Adams .spf / .rdf file's own syntax",
    "GET /api/assemblies/{name}/vehicle-rig": "the named assembly must be a full vehicle (type 2 or 3)",
    "GET /api/assemblies/{name}/rig": "the named assembly must have a type-1 test rig",
}


# An unknown request header is ignored, as HTTP wants (proxies add their own); the stream is the one route that
# declares a header of its own, and the negative check counts an extra header beside it as invalid data.
IGNORED_HEADERS = {"GET /api/jobs/{job_id}/events"}


def excluded_checks(case: schemathesis.Case) -> list[Any]:
    """The checks an operation is exempt from (see ``SEMANTIC_RULES`` and ``IGNORED_HEADERS``)."""
    label = case.operation.label
    return [positive_data_acceptance] * (label in SEMANTIC_RULES) + [negative_data_rejection] * (
        label in IGNORED_HEADERS
    )


def fuzz_settings(folder: Path, **overrides: Any) -> Settings:
    """Embedded-mode settings in ``folder`` (no log-in): no worker, no viewer, no start-up migration or seeding."""
    return Settings(
        storage_dir=folder,
        database_url=f"sqlite:///{folder / 'telasto.db'}",
        embedded_worker=False,
        viewer_enabled=False,
        prepare_database=False,
        # submissions are refused by the resolver (no rows); the per-minute limit would stop them before the
        # settings are validated, and the limit itself is the access tests' subject
        max_submissions_per_minute=1_000_000,
        **overrides,
    )


@asynccontextmanager
async def _no_lifespan(app: FastAPI) -> AsyncIterator[None]:
    """The fuzzed app starts nothing (the real lifespan would start a reaper thread)."""
    yield


def build_app(folder: Path, **overrides: Any) -> FastAPI:
    """The app on ``folder`` (see ``fuzz_settings``), starting nothing."""
    app = create_app(fuzz_settings(folder, **overrides))
    app.router.lifespan_context = _no_lifespan
    return app


# The schema is the app's own; building an app is cheap and opens no database.
schema = schemathesis.openapi.from_dict(build_app(Path("/nonexistent-fuzz-dir")).openapi())


def _seed_names(kind: str) -> list[str]:
    paths = sorted((SEED_DIR / kind).glob("*.yaml"))
    return [str(yaml.safe_load(path.read_text(encoding="utf-8"))["name"]) for path in paths]


KNOWN_NAMES: dict[str, list[str]] = {
    **{kind: _seed_names(kind) for kind in ("templates", "subsystems", "assemblies", "materials")},
    "terra": sorted(load_library()),
    "studies": sorted(example_files(get_examples_dir())),
}
KNOWN_IDS = [1, 2]  # the two jobs made by the fixture; studies and measurements the fuzz itself creates


@schema.hook
def flatmap_path_parameters(context: schemathesis.HookContext, path_parameters: dict[str, Any] | None) -> Any:
    """Keep the generated value or take an existing name / id (only where the parameter was generated)."""
    if not path_parameters or context.operation is None:
        return st.just(path_parameters)
    kind = context.operation.path.split("/")[2]
    choices: dict[str, Any] = {}
    for key, value in path_parameters.items():
        known = KNOWN_NAMES.get(kind, []) if key == "name" else KNOWN_IDS if key.endswith(("_id", "revision")) else []
        choices[key] = st.sampled_from([value, *known])
    return st.fixed_dictionaries(choices)


def _refuse_runs(session: Any, assembly: str, revision: int | None) -> Any:
    """The fuzz's run resolver: every (already validated) submission stops here, before a row is written."""
    raise JobConflictError(f"assembly '{assembly[:40]}': the fuzz test accepts no runs")


def _make_cancelled_jobs(app: FastAPI, count: int) -> None:
    """Submit ``count`` short runs of a seed assembly and cancel them (final: their event streams end)."""
    client = TestClient(app)
    for _ in range(count):
        body = {"assembly": "thesis-sled-type1", "speed_kmh": 20.0, "end_time_s": 1.0, "reuse": False}
        submitted = client.post("/api/jobs", json=body)
        assert submitted.status_code == 202, submitted.text
        cancelled = client.post(f"/api/jobs/{submitted.json()['id']}/cancel")
        assert cancelled.status_code == 200, cancelled.text


@pytest.fixture(scope="module")
def fuzz_app(_seeded_sqlite_file: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[FastAPI]:
    """One app for the module on a private copy of the seeded database."""
    folder = tmp_path_factory.mktemp("fuzz")
    shutil.copyfile(_seeded_sqlite_file, folder / "telasto.db")
    app = build_app(folder)
    _make_cancelled_jobs(app, len(KNOWN_IDS))
    app.dependency_overrides[get_resolver] = lambda: _refuse_runs
    yield app
    engine: Any = getattr(app.state, "engine", None)
    if engine is not None:
        engine.dispose()


@schema.parametrize()
@settings(
    max_examples=MAX_EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large],
)
def test_openapi_operation(case: schemathesis.Case, fuzz_app: FastAPI) -> None:
    """Any generated request (valid or not): never a server error; a declared answer matches its schema."""
    case.call_and_validate(app=fuzz_app, excluded_checks=excluded_checks(case), timeout=30)
