"""The real telasto app for the uvicorn subprocess of the team-mode tests.

Assemblies named in ``rigs.KNOWN_ASSEMBLIES`` resolve to the small fake rig (their names steer the fake
runner); every other name goes through the real design library (seeded by the app's start-up).
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI
from telasto.api.app import create_app
from telasto.jobs_glue import library_resolver
from telasto_jobs.resolve import ResolvedRun

from .rigs import KNOWN_ASSEMBLIES, fake_resolver


def mixed_resolver(session: Any, assembly: str, revision: int | None) -> ResolvedRun:
    if assembly in KNOWN_ASSEMBLIES:
        return fake_resolver(session, assembly, revision)
    return library_resolver(session, assembly, revision)


def create_test_app() -> FastAPI:
    app = create_app()
    # app.state, not app.dependency_overrides: with any override set FastAPI re-inspects every dependency on
    # every request, which the load benchmark (this app) would measure instead of the app a team runs
    app.state.job_resolver = mixed_resolver
    return app
