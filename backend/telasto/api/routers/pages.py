"""The workbench pages (plain HTML + small JS modules), their static assets and the same-origin 3D relay.

Pages: ``/`` (design library), ``/runs``, ``/runs/{id}``, ``/compare``, ``/studies``, ``/studies/{id}`` (a
friendly 404 page for an unknown study), ``/ensembles/{id}`` (a prediction band), ``/validation``, ``/terra``.
Assets are served from ``config.static_dir()``: ``frontend/static`` of the checkout, packaged as
``telasto/frontend/static`` (the vendored uPlot refreshed by ``frontend/build.sh``; no CDN).
``/viewer/...`` relays HTTP and the websocket (with its ``viser-v<version>`` subprotocol) to the viser server,
so the 3D view has the app's origin; the view's selection travels in the path: ``/viewer/job/<id>/``,
``/viewer/assembly/<name>/``.
"""

from __future__ import annotations

import asyncio
import contextlib
import html
import re
from functools import cache
from pathlib import Path
from string import Template
from typing import Any
from urllib.parse import quote

import httpx
import websockets
from fastapi import APIRouter, HTTPException, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, HTMLResponse, RedirectResponse, Response

from telasto import __version__
from telasto.api.deps import ReadingEngineDep, engine_of, request_token
from telasto.api.one_hop import OneHopRoute
from telasto.api.page_access import PageLogin, PagePrincipal, can_see, connection_principal
from telasto.auth.constants import USER_HEADER
from telasto.config import get_settings, static_dir

router = APIRouter(include_in_schema=False, route_class=OneHopRoute)

API_DIR = Path(__file__).resolve().parents[1]
STATIC_DIR = static_dir()  # the browser app's source, frontend/static (see setup.py)
TEMPLATE_DIR = API_DIR / "templates"  # server-side HTML, rendered here: it stays beside the code that fills it

PAGES: dict[str, tuple[str, str]] = {  # page key -> (title, nav label)
    "library": ("Design library", "Library"),
    "runs": ("Runs", "Runs"),
    "run": ("Run", ""),
    "compare": ("Compare runs", "Compare"),
    "terra": ("Terramechanics", "Terramechanics"),
    "studies": ("Design studies", "Studies"),
    "study": ("Study", ""),
    "ensemble": ("Prediction", ""),
    "validation": ("Validation", "Validation"),
    "notfound": ("Not found", ""),
    "login": ("Log in", ""),
}
PARENT = {"run": "runs", "study": "studies", "ensemble": "runs"}  # a detail page marks its list in the nav
SAFE_SEGMENT = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,119}$")
CURRENT = ' aria-current="page"'
NAV = (
    ("library", "/"),
    ("runs", "/runs"),
    ("compare", "/compare"),
    ("studies", "/studies"),
    ("validation", "/validation"),
    ("terra", "/terra"),
)


@cache
def template(name: str) -> Template:
    """``templates/<name>.html``, read once per process (package files: they change with a new install)."""
    return Template((TEMPLATE_DIR / f"{name}.html").read_text(encoding="utf-8"))


def render_page(page: str, **values: str) -> str:
    """The page body ``templates/<page>.html`` inside ``templates/layout.html``; values are plain text.

    No I/O (the templates are read once), so the pages without a database check are ``async``: a sync
    route is a thread-pool hop, a wait for a thread and the GIL under load."""
    title = PAGES[page][0]
    current = PARENT.get(page, page)
    nav = "".join(f'<a href="{href}"{CURRENT if key == current else ""}>{PAGES[key][1]}</a>' for key, href in NAV)
    body = template(page).safe_substitute(values)
    return template("layout").safe_substitute(title=title, nav=nav, content=body, page=page, version=__version__)


# Pages need a log-in in team mode (a redirect to /login); the static assets do not (the log-in page uses them).
pages = APIRouter(dependencies=[PageLogin], route_class=OneHopRoute)


@pages.get("/", response_class=HTMLResponse)
async def library_page() -> str:
    return render_page("library")


@pages.get("/runs", response_class=HTMLResponse)
async def runs_page() -> str:
    return render_page("runs")


@pages.get("/runs/{job_id}", response_class=HTMLResponse)
def run_page(job_id: str, principal: PagePrincipal, engine: ReadingEngineDep) -> HTMLResponse:
    """The run's page; an id that is not a run this principal can read gets the friendly 404 page."""
    if not job_id.isdigit() or len(job_id) > 12 or can_see(engine, principal, "job", job_id) is False:
        return not_found_page(f"There is no run {job_id[:40]}.", "/runs", "all runs")
    return HTMLResponse(render_page("run", job_id=job_id))


@pages.get("/compare", response_class=HTMLResponse)
async def compare_page() -> str:
    return render_page("compare")


@pages.get("/studies", response_class=HTMLResponse)
async def studies_page() -> str:
    return render_page("studies")


@pages.get("/studies/{study_id}", response_class=HTMLResponse)
def study_page(study_id: str, principal: PagePrincipal, engine: ReadingEngineDep) -> HTMLResponse:
    """The study's page at its stable URL; an id that is not a readable study gets a friendly 404 page."""
    if not study_id.isdigit() or len(study_id) > 12 or can_see(engine, principal, "study", study_id) is False:
        return not_found_page(f"There is no study {study_id[:40]}.", "/studies", "all studies")
    return HTMLResponse(render_page("study", study_id=study_id))


@pages.get("/ensembles/{ensemble_id}", response_class=HTMLResponse)
def ensemble_page(ensemble_id: str, principal: PagePrincipal, engine: ReadingEngineDep) -> HTMLResponse:
    """An ensemble's prediction band (docs/uncertainty.md); an id that is not a readable ensemble gets a 404."""
    readable = ensemble_id.isdigit() and len(ensemble_id) <= 12
    if not readable or can_see(engine, principal, "ensemble", ensemble_id) is False:
        return not_found_page(f"There is no ensemble {ensemble_id[:40]}.", "/runs", "runs")
    return HTMLResponse(render_page("ensemble", ensemble_id=ensemble_id))


def not_found_page(message: str, back_href: str, back_label: str) -> HTMLResponse:
    """A 404 in the workbench's own layout, with a way back (values are escaped)."""
    body = render_page(
        "notfound", message=html.escape(message), back_href=html.escape(back_href), back_label=html.escape(back_label)
    )
    return HTMLResponse(body, status_code=404)


@pages.get("/validation", response_class=HTMLResponse)
async def validation_page() -> str:
    return render_page("validation")


@pages.get("/terra", response_class=HTMLResponse)
async def terra_page() -> str:
    return render_page("terra")


@router.get("/static/{path:path}")
def static_file(path: str) -> FileResponse:
    """A file under ``STATIC_DIR`` (``frontend/static``); paths leaving that folder are refused."""
    try:
        target = (STATIC_DIR / path).resolve()
        found = target.is_file() and STATIC_DIR.resolve() in target.parents
    except (ValueError, OSError):  # a NUL byte or a name longer than the file system allows: not a file here
        found = False
    if not found:
        raise HTTPException(status_code=404, detail="no such file")  # the app's handler gives it the one shape
    return FileResponse(target, headers={"Cache-Control": "no-cache"})


# --- the 3D view relay ------------------------------------------------------------------------------------
def viewer_address(app: Any) -> tuple[str, int]:
    """Host and port of the viser server.

    The running viewer's handle when the app keeps it (``app.state.viewer``), otherwise the configured
    ``viewer_port`` (viser may have moved on to the next free port, so the handle is the truth)."""
    handle = getattr(app.state, "viewer", None)
    settings = getattr(app.state, "settings", None) or get_settings()
    host = settings.host if settings.host not in ("0.0.0.0", "::", "") else "127.0.0.1"
    if handle is not None:
        return host, int(handle.port)
    return host, settings.viewer_port


@pages.get("/viewer")
def viewer_root() -> RedirectResponse:
    return RedirectResponse("/viewer/")


@pages.get("/viewer/{path:path}")
async def viewer_http(path: str, request: Request, principal: PagePrincipal, engine: ReadingEngineDep) -> Response:
    """The viser client page; a selection (``job/<id>``, ``assembly/<name>``, ``?job=``) becomes its socket.

    The client page itself is always served at ``/viewer/``; the selection travels in the websocket URL
    (``?websocket=ws://<this host>/viewer/job/<id>``), which the client opens and the relay passes on.
    """
    selection = _selection_path(path, request)
    project = _selection_project(request.query_params.get("project"))
    if selection and _selection_visible(engine, principal, selection, project) is False:
        return not_found_page("There is nothing to view at this address.", "/runs", "all runs")
    if selection:
        scheme = "wss" if request.url.scheme == "https" else "ws"
        socket_url = f"{scheme}://{request.headers.get('host', request.url.netloc)}/viewer/{selection}"
        socket_url += f"?project={project}" if project else ""
        return RedirectResponse(f"/viewer/?websocket={quote(socket_url, safe=':/')}")
    asset = path if "." in path.rsplit("/", 1)[-1] else ""
    host, port = viewer_address(request.app)
    try:
        async with httpx.AsyncClient(timeout=10.0) as client:
            upstream = await client.get(f"http://{host}:{port}/{asset}")
    except httpx.HTTPError:
        return HTMLResponse(_viewer_down_page(), status_code=503)
    headers = {"Cache-Control": "no-cache"}
    return Response(
        upstream.content, upstream.status_code, headers=headers, media_type=upstream.headers.get("content-type")
    )


def _selection_path(path: str, request: Request) -> str:
    """``job/7`` / ``assembly/demo/2`` from the path or the ``job``/``assembly``/``revision`` query, or ''."""
    parts = [p for p in path.split("/") if p]
    if len(parts) >= 2 and parts[0] in ("job", "assembly") and all(SAFE_SEGMENT.match(p) for p in parts):
        return "/".join(parts[:3])
    query = request.query_params
    for kind in ("job", "assembly"):
        value = query.get(kind, "")
        if SAFE_SEGMENT.match(value):
            revision = query.get("revision", "")
            return f"{kind}/{value}" + (f"/{revision}" if kind == "assembly" and revision.isdigit() else "")
    return ""


def _selection_project(value: str | None) -> str | None:
    """The ``?project=`` of a viewer address, if it is a plain name (anything else is ignored)."""
    return value if value and SAFE_SEGMENT.match(value) else None


def _selection_visible(engine: Any, principal: Any, selection: str, project: str | None = None) -> bool | None:
    """Whether the principal may read the job or assembly a viewer selection names (``job/7``, ``assembly/x``,
    an assembly's name resolved in ``project``)."""
    kind, _, rest = selection.partition("/")
    key = rest.split("/", 1)[0]
    if kind == "job":
        return can_see(engine, principal, "job", key)
    if kind == "assembly":
        return can_see(engine, principal, "assembly", key, project)
    return True


def _viewer_down_page() -> str:
    return (
        "<!doctype html><meta charset=utf-8><title>3D view unavailable</title>"
        "<body style='font:14px system-ui;padding:2rem;color:#334'>"
        "<h1 style='font-size:16px'>3D view unavailable</h1>"
        "<p>The viser server is not running. Start the app with <code>telasto serve</code>.</p>"
    )


@router.websocket("/viewer/{path:path}")
async def viewer_socket(websocket: WebSocket, path: str) -> None:
    """Relay one viser websocket both ways, keeping the client's ``viser-v<version>`` subprotocol and path."""
    offered = [p.strip() for p in websocket.headers.get("sec-websocket-protocol", "").split(",") if p.strip()]
    protocol = next((p for p in offered if p.startswith("viser-v")), None)
    engine = engine_of(websocket.app, getattr(websocket.app.state, "settings", None) or get_settings())
    principal = connection_principal(websocket, engine)
    selection = "/".join(p for p in path.split("/") if p)
    project = _selection_project(websocket.query_params.get("project"))
    if principal is None or (selection and _selection_visible(engine, principal, selection, project) is False):
        await websocket.close(code=1008, reason="not found or not logged in")
        return
    host, port = viewer_address(websocket.app)
    upstream_url = f"ws://{host}:{port}/{path}" + (f"?project={project}" if project else "")
    try:
        upstream = await websockets.connect(
            upstream_url,
            subprotocols=[protocol] if protocol else None,  # type: ignore[list-item]
            max_size=None,
            compression=None,
            open_timeout=10,
            additional_headers=_credential_headers(websocket),
        )
    except (OSError, websockets.WebSocketException):
        await websocket.close(code=1011, reason="3D view server unavailable")
        return
    await websocket.accept(subprotocol=protocol)
    async with upstream:
        await _pump_both_ways(websocket, upstream)


def _credential_headers(websocket: WebSocket) -> dict[str, str]:
    """The browser's credential for the viser server, whose view calls the API as this user
    (``telasto.viewer.identity``): its token (header or session cookie) as Bearer, and the embedded label."""
    token = request_token(websocket)
    headers = {"Authorization": f"Bearer {token}"} if token else {}
    label = websocket.headers.get(USER_HEADER)
    if label:
        headers[USER_HEADER] = label
    return headers


async def _pump_both_ways(browser: WebSocket, upstream: Any) -> None:
    async def to_upstream() -> None:
        while True:
            message = await browser.receive()
            if message["type"] == "websocket.disconnect":
                return
            payload = message.get("bytes") if message.get("bytes") is not None else message.get("text")
            await upstream.send(payload)

    async def to_browser() -> None:
        async for payload in upstream:
            if isinstance(payload, bytes):
                await browser.send_bytes(payload)
            else:
                await browser.send_text(payload)

    tasks = [asyncio.create_task(to_upstream()), asyncio.create_task(to_browser())]
    try:
        await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    finally:
        for task in tasks:
            task.cancel()
        for task in tasks:
            with contextlib.suppress(asyncio.CancelledError, WebSocketDisconnect, websockets.WebSocketException):
                await task
        with contextlib.suppress(RuntimeError, WebSocketDisconnect):
            await browser.close()  # already closed when the browser left first


router.include_router(pages)  # after every page route is defined: include_router copies the routes
