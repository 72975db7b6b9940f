"""What one viewer client asked to see, read from the path (or query) of its websocket request.

The pages embed the view as ``/viewer/job/<id>/`` or ``/viewer/assembly/<name>[/<revision>]/``; the viser
client opens its websocket on that same path, so the server learns the client's choice from the request path.
``?job=`` / ``?assembly=&revision=`` queries are understood too (direct use of the viser port).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal
from urllib.parse import parse_qs, urlsplit

import viser

NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,119}$")


@dataclass(frozen=True)
class Selection:
    """A job to replay or follow, an assembly to show and edit, or nothing chosen yet."""

    kind: Literal["job", "assembly", "none"] = "none"
    name: str = ""
    revision: int | None = None
    project: str | None = None  # where an assembly's name resolves (``?project=``); None: the default


def parse_selection(request_path: str) -> Selection:
    """``/job/12``, ``/assembly/thesis_sled/3``, ``/?job=12`` -> a :class:`Selection`; else none."""
    parts = urlsplit(request_path)
    segments = [s for s in parts.path.split("/") if s]
    if segments and segments[0] == "viewer":
        segments = segments[1:]  # the same-origin relay may pass its own prefix through
    query = {k: v[-1] for k, v in parse_qs(parts.query).items()}
    if len(segments) >= 2 and segments[0] in ("job", "assembly"):
        kind, name, rest = segments[0], segments[1], segments[2:]
        revision = rest[0] if rest else None
    elif "job" in query:
        kind, name, revision = "job", query["job"], None
    elif "assembly" in query:
        kind, name, revision = "assembly", query["assembly"], query.get("revision")
    else:
        return Selection()
    if not NAME.match(name) or (revision is not None and not revision.isdigit()):
        return Selection()
    project = query.get("project")
    project = project if project and NAME.match(project) else None
    return Selection(kind, name, int(revision) if revision else None, project)  # type: ignore[arg-type]


def client_request_path(server: viser.ViserServer, client_id: int) -> str:
    """The path of the websocket request that opened ``client_id``.

    viser does not expose the request on its public ClientHandle, so this reads its connection table; if viser
    changes that, clients get "/" and choose in the GUI instead (tests/viewer pin this behaviour).
    """
    try:
        connection = server._websock_server._live_connections[client_id]  # noqa: SLF001 - see docstring
        request = connection.request
    except (AttributeError, KeyError):
        return "/"
    return str(request.path) if request is not None else "/"
