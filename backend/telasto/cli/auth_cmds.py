"""``telasto users``, ``telasto tokens`` and ``telasto projects``: team-mode accounts, API tokens and members.

They act as the server's administrator (no log-in: whoever can run them can read the database anyway) on the
database of the settings, upgrading it first. A token's secret is printed once; only its hash is stored.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import Any, TypeVar

from telasto.cli.errors import CliError
from telasto.cli.options import add_json, print_json
from telasto.config import get_settings

ROLE_CHOICES = ("owner", "member", "viewer")
T = TypeVar("T")


def _session() -> Any:
    from telasto.auth.service import ensure_builtin_projects
    from telasto.db.session import make_engine, session_factory, upgrade_database

    url = get_settings().resolved_database_url
    try:
        upgrade_database(url)
        engine = make_engine(url)
        with engine.begin() as connection:
            ensure_builtin_projects(connection)
    except Exception as exc:  # an unreachable or broken database is a user-facing error
        raise CliError(f"database {get_settings().database_kind}: {type(exc).__name__}: {exc}") from exc
    return session_factory(engine)()


def _call(function: Callable[..., T], *args: Any) -> T:
    from telasto.auth.service import AuthError

    try:
        return function(*args)
    except AuthError as exc:
        raise CliError(str(exc)) from exc


def _admin() -> Any:
    from telasto.auth.access import Principal

    return Principal(name="admin", everywhere=True)


def _password(args: argparse.Namespace) -> str | None:
    if args.password_stdin:
        return sys.stdin.readline().rstrip("\n")
    if args.prompt_password:
        import getpass

        return getpass.getpass(f"password for {args.name}: ")
    return None


def cmd_users_add(args: argparse.Namespace) -> int:
    from telasto.auth import service

    with _session() as session:
        _call(service.add_user, session, args.name, _password(args))
        if args.project:
            _call(service.set_member, session, _admin(), args.project, args.name, args.role)
    print(f"user {args.name} added" + (f" ({args.role} of {args.project})" if args.project else ""))
    return 0


def cmd_users_password(args: argparse.Namespace) -> int:
    from telasto.auth import service

    password = _password(args)
    if password is None:
        raise CliError("give --password-stdin or --prompt-password")
    with _session() as session:
        _call(service.set_password, session, args.name, password)
    print(f"password of {args.name} set")
    return 0


def cmd_tokens_create(args: argparse.Namespace) -> int:
    from telasto.auth import service

    with _session() as session:
        token, secret = _call(service.create_token, session, args.name, args.label, args.scope)
    what = f"token {token.id} for {args.name} ({args.label}, scope {args.scope})"
    print(f"{what}; keep it, it is not shown again:", file=sys.stderr)
    print(secret)
    return 0


def cmd_tokens_list(args: argparse.Namespace) -> int:
    from telasto.auth import service

    with _session() as session:
        user_id = _call(service.get_user, session, args.name).id if args.name else None
        rows = service.list_tokens(session, user_id)
    if args.json:
        print_json([_token_json(token, user) for token, user in rows])
        return 0
    for token, user in rows:
        state = f"revoked {token.revoked_at:%Y-%m-%d %H:%M}" if token.revoked_at else "active"
        line = f"{token.id:>5}  {user:<20} {token.label:<24} {token.scope:<5} {token.created_at:%Y-%m-%d %H:%M}"
        print(f"{line}  {state}")
    return 0


def _token_json(token: Any, user: str) -> dict[str, Any]:
    return {
        "id": token.id,
        "user": user,
        "label": token.label,
        "created_at": token.created_at.isoformat(),
        "revoked_at": token.revoked_at.isoformat() if token.revoked_at else None,
    }


def cmd_tokens_revoke(args: argparse.Namespace) -> int:
    from telasto.auth import service

    with _session() as session:
        _call(service.revoke_token, session, args.token_id)
    print(f"token {args.token_id} revoked")
    return 0


def cmd_audit(args: argparse.Namespace) -> int:
    from telasto.auth import audit

    with _session() as session:
        events = audit.all_events(session, max(1, args.limit))
    for event in events:
        who = event.user_name or "-"
        by = f" by {event.actor}" if event.actor else ""
        where = f" from {event.client}" if event.client else ""
        print(f"{event.at:%Y-%m-%d %H:%M:%S}  {event.event:<16} {who}{by}{where}  {event.detail}")
    return 0


def cmd_projects_create(args: argparse.Namespace) -> int:
    from telasto.auth import service

    with _session() as session:
        owner = _call(service.principal_of, session, _call(service.get_user, session, args.owner))
        _call(service.create_project, session, args.name, owner)
    print(f"project {args.name} created, owner {args.owner}")
    return 0


def cmd_projects_member(args: argparse.Namespace) -> int:
    from telasto.auth import service

    with _session() as session:
        if args.role == "none":
            _call(service.remove_member, session, _admin(), args.project, args.user)
        else:
            _call(service.set_member, session, _admin(), args.project, args.user, args.role)
    print(f"{args.user}: {args.role} of {args.project}")
    return 0


def cmd_projects_list(args: argparse.Namespace) -> int:
    from telasto.auth import service

    with _session() as session:
        projects: list[dict[str, Any]] = [
            {
                "name": view.project.name,
                "builtin": bool(view.project.builtin),
                "members": dict(service.members(session, view.project)),
            }
            for view in service.list_projects(session, _admin())
        ]
    if args.json:
        print_json(projects)
        return 0
    for project in projects:
        people = ", ".join(f"{user} ({role})" for user, role in project["members"].items())
        print(f"{project['name']:<24} {'built-in' if project['builtin'] else '':<9} {people}")
    return 0


def _password_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--password-stdin", action="store_true", help="read the password from stdin (one line)")
    group.add_argument("--prompt-password", action="store_true", help="ask for the password")


def register(sub: Any) -> None:  # sub: argparse._SubParsersAction
    users = sub.add_parser("users", help="team-mode users").add_subparsers(dest="users_command", required=True)
    add = users.add_parser("add", help="add a user (a password only for the browser log-in)")
    add.add_argument("name", help="the user's name (letters, digits, - and _)")
    _password_options(add)
    add.add_argument("--project", help="also make the user a member of this project")
    add.add_argument("--role", choices=ROLE_CHOICES, default="member", help="their role in --project (default member)")
    add.set_defaults(func=cmd_users_add)
    password = users.add_parser("password", help="set a user's password")
    password.add_argument("name", help="the user's name")
    _password_options(password)
    password.set_defaults(func=cmd_users_password)
    tokens = sub.add_parser("tokens", help="API tokens").add_subparsers(dest="tokens_command", required=True)
    create = tokens.add_parser("create", help="a new token for user NAME (printed once)")
    create.add_argument("name", help="the user the token acts as")
    create.add_argument("--label", default="cli", help="what the token is for (shown in `tokens list`)")
    create.add_argument(
        "--scope",
        choices=("full", "read"),
        default="full",
        help="read: a read-only token (dashboards); the API refuses its writes with 403",
    )
    create.set_defaults(func=cmd_tokens_create)
    listing = tokens.add_parser("list", help="tokens (of one user)")
    listing.add_argument("name", nargs="?", help="only this user's tokens")
    add_json(listing)
    listing.set_defaults(func=cmd_tokens_list)
    revoke = tokens.add_parser("revoke", help="revoke token ID (effective at the next request)")
    revoke.add_argument("token_id", type=int, help="the token's id (see `tokens list`)")
    revoke.set_defaults(func=cmd_tokens_revoke)
    _register_projects(sub)
    audit = sub.add_parser("audit", help="the audit log of auth events (log-ins, tokens, roles), newest first")
    audit.add_argument("--limit", type=int, default=50, help="how many events, newest first")
    audit.set_defaults(func=cmd_audit)


def _register_projects(sub: Any) -> None:
    projects = sub.add_parser("projects", help="projects and members")
    commands = projects.add_subparsers(dest="projects_command", required=True)
    create = commands.add_parser("create", help="a new project owned by OWNER")
    create.add_argument("name", help="the project's name")
    create.add_argument("--owner", required=True, help="the user who owns it")
    create.set_defaults(func=cmd_projects_create)
    member = commands.add_parser("member", help="give USER a ROLE in PROJECT (none: remove them)")
    member.add_argument("project", help="the project's name")
    member.add_argument("user", help="the user's name")
    member.add_argument("role", choices=(*ROLE_CHOICES, "none"), help="owner | member | viewer | none")
    member.set_defaults(func=cmd_projects_member)
    listing = commands.add_parser("list", help="every project with its members")
    add_json(listing)
    listing.set_defaults(func=cmd_projects_list)
