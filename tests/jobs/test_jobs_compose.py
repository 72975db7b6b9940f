"""docker-compose.yml (no Docker engine here): its structure, health checks and that it runs our commands."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml
from telasto.cli import build_parser

COMPOSE = Path(__file__).resolve().parents[2] / "docker-compose.yml"


@pytest.fixture(scope="module")
def services() -> dict[str, Any]:
    document = yaml.safe_load(COMPOSE.read_text())
    assert set(document["volumes"]) >= {"pgdata", "redisdata", "results"}
    return dict(document["services"])


def test_the_team_topology_is_there(services: dict[str, Any]) -> None:
    assert set(services) == {"api", "worker", "postgres", "redis"}
    for name, service in services.items():
        assert service["healthcheck"]["test"][0] in ("CMD", "CMD-SHELL"), name
    assert services["worker"]["deploy"]["replicas"] >= 2
    assert services["api"]["depends_on"]["postgres"]["condition"] == "service_healthy"
    assert services["worker"]["depends_on"]["api"]["condition"] == "service_healthy"
    assert any(volume.startswith("pgdata:") for volume in services["postgres"]["volumes"])


def test_api_and_workers_share_one_team_configuration(services: dict[str, Any]) -> None:
    api, worker = services["api"]["environment"], services["worker"]["environment"]
    for key in ("TELASTO_DATABASE_URL", "TELASTO_QUEUE_URL"):
        assert api[key] == worker[key]
    assert (
        api["TELASTO_DATABASE_URL"].startswith("postgresql+psycopg://") and "@postgres:" in api["TELASTO_DATABASE_URL"]
    )
    assert worker["TELASTO_QUEUE_URL"].startswith("redis://redis:")
    assert worker["TELASTO_EMBEDDED_WORKER"] == "false"


@pytest.mark.parametrize("service", ["api", "worker"])
def test_services_run_real_telasto_commands(services: dict[str, Any], service: str) -> None:
    command = services[service]["command"]
    assert command[0] == "telasto"
    args = build_parser().parse_args(command[1:])  # the very command line a developer would type
    assert callable(args.func)
    assert args.command == {"api": "serve", "worker": "worker"}[service]


REPO = COMPOSE.parent
DOCKERFILE = REPO / "Dockerfile"


def test_the_image_comes_from_a_dockerfile_with_a_dockerignore() -> None:
    build = yaml.safe_load(COMPOSE.read_text())["x-telasto"]["build"]
    assert build == {"context": ".", "dockerfile": "Dockerfile"} and DOCKERFILE.is_file()
    ignored = set((REPO / ".dockerignore").read_text().split())
    assert {".git", ".venv", ".env", "storage", "frontend/node_modules"} <= ignored  # no data, no secrets
    text = DOCKERFILE.read_text()
    copied = {line.split()[1] for line in text.splitlines() if line.startswith("COPY ") and len(line.split()) == 3}
    assert {"backend", "jobs", "frontend", "examples"} <= copied  # frontend, examples: package data (setup.py)
    assert not [line for line in text.splitlines() if line.startswith("RUN") and "npm" in line]  # uPlot is committed


def test_the_image_warms_the_numba_kernels_it_ships() -> None:
    import importlib

    text = DOCKERFILE.read_text()
    modules = [part.split()[0] for part in text.split("python -m ")[1:]]
    assert set(modules) >= {"telasto.sim.track_kernel", "telasto.sim.vehicle.snow_kernel"}
    for name in modules:
        assert callable(importlib.import_module(name).warm_up), name  # what `python -m` runs
    assert "NUMBA_CACHE_DIR" in text and text.index("USER telasto") < text.index("telasto.sim.track_kernel")


def test_secrets_come_from_the_env_file(services: dict[str, Any]) -> None:
    import re

    text = COMPOSE.read_text()
    assert "environment" not in services["postgres"]  # its user and password come from .env only
    assert ":${POSTGRES_PASSWORD:?" in services["api"]["environment"]["TELASTO_DATABASE_URL"]  # not written here
    referenced = set(re.findall(r"\$\{([A-Z_]+)", text))
    example = dict(
        line.split("=", 1) for line in (REPO / ".env.example").read_text().splitlines() if line and line[0] != "#"
    )
    assert referenced <= set(example), referenced - set(example)
    for name in ("postgres", "api", "worker"):
        assert services[name]["env_file"] == ".env", name
    assert ".env" in (REPO / ".gitignore").read_text().split()


def test_team_mode_has_the_3d_view(services: dict[str, Any]) -> None:
    assert services["api"]["environment"]["TELASTO_VIEWER_ENABLED"] == "true"


def test_the_worker_health_check_asks_the_worker(services: dict[str, Any]) -> None:
    test = services["worker"]["healthcheck"]["test"]
    assert test[:2] == ["CMD", "telasto"]
    args = build_parser().parse_args(test[2:])
    assert args.command == "worker" and args.health is True


def test_the_first_users_creation_is_documented_and_runs() -> None:
    marker = "docker compose exec api telasto users add"
    for document in (COMPOSE, REPO / "README.md"):
        lines = [line for line in document.read_text().splitlines() if marker in line]
        assert lines, document
        command = lines[0].split("docker compose exec api telasto ", 1)[1].split("#")[0].split()
        args = build_parser().parse_args(command)
        assert args.users_command == "add" and args.project == "default"
