"""``telasto serve``, ``telasto db upgrade``, ``telasto import``, ``telasto export`` and ``telasto list``.

``import``, ``export`` and ``list`` go through a ``Backend`` (``telasto.cli.backends``): with a server configured,
its API (as the token's user); else the database of the settings (``TELASTO_DATABASE_URL`` or the embedded
SQLite file), migrated and seeded first, as the administrator in one project (``--project``, default
``default``): names resolve there, then in ``builtin``, exactly as for the API's ``?project=``; other projects'
items are neither seen nor touched. ``db upgrade`` migrates and seeds (``telasto.library.seed.prepare_database``).
``serve --host/--port/--processes`` go into the app's ``Settings`` (a non-local ``--host`` turns team mode on;
``--processes N`` runs N uvicorn processes on the port, team mode only, the database prepared once before).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from telasto.cli.backends import select_backend
from telasto.cli.errors import CliError
from telasto.cli.local_backend import KIND_CHOICES
from telasto.cli.options import add_json, print_json
from telasto.config import Settings, get_settings

OPTION_OF_FIELD = {"api_processes": "processes"}  # the settings field -> its ``telasto serve`` option
APP_FACTORY = "telasto.api.app:create_app"  # what each server process imports (uvicorn's --workers need a name)


def serve_settings(
    host: str | None, port: int | None, base: Settings | None = None, processes: int | None = None
) -> Settings:
    """The settings ``telasto serve`` builds the app with: ``base`` (the environment's) with ``--host``,
    ``--port`` and ``--processes`` put in, so team-mode detection (``Settings.auth_required``) sees the real
    bind address."""
    from pydantic import ValidationError

    base = base or get_settings()
    values = base.model_dump()
    options = (("host", host), ("port", port), ("api_processes", processes))
    values.update({key: value for key, value in options if value is not None})
    try:
        settings = Settings.model_validate(values)
    except ValidationError as exc:
        problem = exc.errors()[0]
        field = ".".join(str(part) for part in problem["loc"]) or "settings"
        raise CliError(f"--{OPTION_OF_FIELD.get(field, field)}: {problem['msg']}") from exc
    check_processes(settings)
    return settings


def check_processes(settings: Settings) -> None:
    """Several server processes share one database and queue: only team mode's PostgreSQL is made for that
    (SQLite takes one writer at a time), and each process would start an embedded worker of its own."""
    if settings.api_processes == 1:
        return
    if settings.database_kind == "sqlite":
        raise CliError("--processes: more than one server process needs team mode's PostgreSQL (TELASTO_DATABASE_URL)")
    if settings.embedded_worker:
        raise CliError(
            "--processes: more than one server process needs TELASTO_EMBEDDED_WORKER=false "
            "(each would start a worker; run the workers with `telasto worker`)"
        )


def cmd_serve(args: argparse.Namespace) -> int:
    import uvicorn

    from telasto.api.app import create_app

    settings = serve_settings(args.host, args.port, processes=args.processes)
    mode = "team mode (log-in required)" if settings.auth_required else "embedded mode"
    count = f" · {settings.api_processes} processes" if settings.api_processes > 1 else ""
    print(f"telasto on http://{settings.host}:{settings.port} · {mode}{count}", flush=True)
    if settings.api_processes == 1:
        uvicorn.run(create_app(settings), host=settings.host, port=settings.port, log_level="info")
        return 0
    if settings.prepare_database:  # once, here: the processes would each migrate and seed at the same moment
        _prepare_database(settings)
    os.environ.update(process_environment(settings))
    uvicorn.run(
        APP_FACTORY,
        factory=True,
        workers=settings.api_processes,
        host=settings.host,
        port=settings.port,
        log_level="info",
    )
    return 0


def process_environment(settings: Settings) -> dict[str, str]:
    """What the server processes read their settings from, on top of this one's environment (they import the
    app and build it from ``Settings()``): the options given here, and no second migration and seeding."""
    return {
        "TELASTO_HOST": settings.host,
        "TELASTO_PORT": str(settings.port),
        "TELASTO_API_PROCESSES": str(settings.api_processes),
        "TELASTO_PREPARE_DATABASE": "false",
    }


def _prepare_database(settings: Settings) -> None:
    from telasto.library.seed import prepare_database

    try:
        prepare_database(settings.resolved_database_url)
    except Exception as exc:
        raise CliError(f"serve: the database could not be prepared: {type(exc).__name__}: {exc}") from exc


def cmd_db_upgrade(args: argparse.Namespace) -> int:
    from telasto.db.session import upgrade_database
    from telasto.library.seed import prepare_database

    url = get_settings().resolved_database_url
    try:
        # head: also the built-in projects and designs, as every other command and the server see them
        prepare_database(url) if args.revision == "head" else upgrade_database(url, args.revision)
    except Exception as exc:
        raise CliError(f"db upgrade failed: {type(exc).__name__}: {exc}") from exc
    print(f"database ({get_settings().database_kind}) at revision {args.revision}")
    return 0


def cmd_import(args: argparse.Namespace) -> int:
    path = Path(args.file)
    if not path.is_file():
        raise CliError(f"FILE: no such file: {path}")
    result = select_backend().import_specs(path.read_bytes(), args.user, args.project)
    if args.json:
        print_json(result)
        return 0
    for item in result["items"]:
        print(f"{item['status']:9} {item['kind'][:-1]:10} {item['name']} (revision {item['revision']})")
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    text = select_backend().export_spec(args.kind, args.name, args.format, args.revision, args.project)
    if args.output:
        Path(args.output).write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 0


def cmd_list(args: argparse.Namespace) -> int:
    page = select_backend().list_specs(args.kind, args.q, args.template, args.project)
    if args.json:
        print_json(page)
        return 0
    for row in page["items"]:
        print(f"{row['name']:34} rev {row['revision']:<3} {row['template']:18} {row['created_by']}")
    return 0


PROJECT_HELP = "the project to work in (names resolve there, then in 'builtin'); default: 'default'"


def _add_io_commands(sub: Any) -> None:
    importer = sub.add_parser("import", help="import a spec or bundle (JSON or YAML) into the library")
    importer.add_argument("file", metavar="FILE", help="a spec, a list of specs or a bundle (.yaml or .json)")
    importer.add_argument("--user", default="cli", help="recorded as the author of new revisions (locally)")
    importer.add_argument("--project", default=None, help=PROJECT_HELP)
    add_json(importer)
    importer.set_defaults(func=cmd_import)
    exporter = sub.add_parser("export", help="export a spec with everything it references")
    exporter.add_argument("name", metavar="NAME", help="the item's name")
    exporter.add_argument("--kind", choices=KIND_CHOICES, help="the item's kind (needed only when NAME is ambiguous)")
    exporter.add_argument("--format", choices=("yaml", "json"), default="yaml", help="file format (default yaml)")
    exporter.add_argument("--revision", type=int, default=None, help="the revision (default: latest)")
    exporter.add_argument("--output", "-o", default=None, help="file to write (default: standard output)")
    exporter.add_argument("--project", default=None, help=PROJECT_HELP)
    exporter.set_defaults(func=cmd_export)
    lister = sub.add_parser("list", help="list the latest revisions of one kind")
    lister.add_argument("kind", metavar="KIND", choices=KIND_CHOICES, help=" | ".join(KIND_CHOICES))
    lister.add_argument("--q", default=None, help="part of the name")
    lister.add_argument("--template", default=None, help="template kind")
    lister.add_argument("--project", default=None, help=PROJECT_HELP)
    add_json(lister)
    lister.set_defaults(func=cmd_list)


def register(sub: Any) -> None:  # sub: argparse._SubParsersAction
    serve = sub.add_parser("serve", help="run the web server (and, embedded, a worker and the 3D view)")
    serve.add_argument("--host", default=None, help="bind address (default TELASTO_HOST; non-local: team mode)")
    serve.add_argument("--port", type=int, default=None, help="HTTP port (default TELASTO_PORT)")
    serve.add_argument(
        "--processes",
        type=int,
        default=None,
        help="server processes on the port (default TELASTO_API_PROCESSES, 1; more: team mode only)",
    )
    serve.set_defaults(func=cmd_serve)
    db = sub.add_parser("db", help="database maintenance")
    db_sub = db.add_subparsers(dest="db_command", required=True)
    upgrade = db_sub.add_parser("upgrade", help="apply the migrations (Alembic) up to REVISION")
    upgrade.add_argument("revision", nargs="?", default="head", help="Alembic revision (default head: also seed)")
    upgrade.set_defaults(func=cmd_db_upgrade)
    _add_io_commands(sub)
