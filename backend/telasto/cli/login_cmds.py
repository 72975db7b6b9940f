"""``telasto login`` and ``telasto logout``: the server the client commands talk to, and its token.

``login --server URL`` checks the token against ``GET /api/auth/me`` before storing it (per server, in the
user's config directory, mode 0600; ``telasto.client.credentials``). ``TELASTO_SERVER`` + ``TELASTO_TOKEN``
do the same without a file.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from telasto.cli.errors import CliError
from telasto.cli.options import add_json, print_json


def _read_token(args: argparse.Namespace) -> str:
    if args.token_stdin:
        token = sys.stdin.readline().strip()
    else:
        import getpass

        token = getpass.getpass(f"API token for {args.server} (telasto tokens create NAME on the server): ").strip()
    if not token:
        raise CliError("token: empty")
    return token


def cmd_login(args: argparse.Namespace) -> int:
    from telasto.client.api import ApiClient
    from telasto.client.credentials import Server, normalise_url, save_login

    try:
        url = normalise_url(args.server)
    except ValueError as exc:
        raise CliError(f"--server: {exc}") from exc
    token = _read_token(args)
    with ApiClient(Server(url=url, token=token)) as client:
        me = client.get_json("/api/auth/me")
    path = save_login(url, token)
    print(f"logged in to {url} as {me.get('name', '?')}; token stored in {path}")
    return 0


def cmd_logout(args: argparse.Namespace) -> int:
    from telasto.client.credentials import forget

    forgotten = forget(args.server.rstrip("/") if args.server else None)
    print(f"logged out of {forgotten}" if forgotten else "not logged in")
    return 0


def cmd_whoami(args: argparse.Namespace) -> int:
    from telasto.cli.backends import select_backend
    from telasto.cli.remote_backend import RemoteBackend

    backend = select_backend()
    if not isinstance(backend, RemoteBackend):
        info: dict[str, Any] = {"server": None, "mode": "local"}
    else:
        info = {"server": backend.where, "mode": "remote", "me": backend.api.get_json("/api/auth/me")}
    if args.json:
        print_json(info)
    elif info["server"] is None:
        print("no server configured: commands work on this machine's database and queue")
    else:
        print(f"{info['server']} as {info['me'].get('name', '?')}")
    return 0


def register(sub: Any) -> None:  # sub: argparse._SubParsersAction
    login = sub.add_parser("login", help="store an API token for a server; client commands then go there")
    login.add_argument("--server", required=True, help="the server's base URL, e.g. https://telasto.example.org")
    login.add_argument("--token-stdin", action="store_true", help="read the token from stdin (else: a prompt)")
    login.set_defaults(func=cmd_login)
    logout = sub.add_parser("logout", help="forget a server's token (commands work locally again)")
    logout.add_argument("--server", default=None, help="the server to forget (default: the current one)")
    logout.set_defaults(func=cmd_logout)
    whoami = sub.add_parser("whoami", help="which server (or local) the client commands use, and as whom")
    add_json(whoami)
    whoami.set_defaults(func=cmd_whoami)
