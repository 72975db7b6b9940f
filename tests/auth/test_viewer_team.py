"""The 3D view in team mode acts as the browser user who opened it, never with more rights.

A real app (``auth=required``) on a port, with the real viser server: a member's browser (session cookie,
through the same-origin relay) sees the run of its project, assembly resolved in that project; an outsider is
refused by the relay, and on the viser port itself the view gets the API's 404 (or 401 without a token).
"""

from __future__ import annotations

import contextlib
import socket
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import msgspec
import pytest
import uvicorn
import viser
from sqlalchemy import Engine
from telasto.viewer import server as viewer_server
from telasto.viewer.identity import identity_from_headers
from telasto.viewer.session import ClientSession
from viser import _messages as viser_messages
from websockets.exceptions import InvalidStatus
from websockets.sync.client import ClientConnection, connect

from .world import World, build_world

PROTOCOL = f"viser-v{viser.__version__}"
# viser counts a client as connected (and builds its session) from its first camera report on.
CAMERA = msgspec.msgpack.encode(
    viser_messages.ViewerCameraMessage(
        wxyz=(1.0, 0.0, 0.0, 0.0),
        position=(0.35, -1.75, 0.45),
        fov=1.0,
        near=0.01,
        far=100.0,
        image_height=600,
        image_width=800,
        look_at=(0.7, 0.0, -0.15),
        up_direction=(0.0, 0.0, 1.0),
    ).as_serializable_dict()
)


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@dataclass
class Stack:
    world: World
    viewer: viewer_server.ViewerHandle
    api_port: int

    def relay_url(self, path: str) -> str:
        return f"ws://127.0.0.1:{self.api_port}/viewer/{path}"

    def viser_url(self, path: str) -> str:
        return f"ws://127.0.0.1:{self.viewer.port}/{path}"


@pytest.fixture
def stack(seeded_sqlite_engine: Engine, tmp_path: Path) -> Iterator[Stack]:
    api_port = free_port()
    world = build_world(seeded_sqlite_engine, tmp_path, port=api_port, viewer_port=free_port())
    handle = viewer_server.start(world.app.state.settings)
    world.app.state.viewer = handle
    server = uvicorn.Server(
        uvicorn.Config(world.app, host="127.0.0.1", port=api_port, lifespan="off", log_level="warning")
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started and time.monotonic() < deadline:
        time.sleep(0.05)
    try:
        yield Stack(world, handle, api_port)
    finally:
        server.should_exit = True
        thread.join(timeout=10)
        handle.stop()


def _cookie(stack: Stack, role: str) -> dict[str, str]:
    return {"Cookie": f"telasto_session={stack.world.tokens[role]}"}


def _session_of(stack: Stack, url: str, headers: dict[str, str]) -> tuple[ClientConnection, ClientSession]:
    """Open a viewer websocket and wait for the viewer session it created to settle on a headline."""
    before = set(stack.viewer.sessions)
    websocket = connect(url, subprotocols=[PROTOCOL], additional_headers=headers, open_timeout=20)  # type: ignore[list-item]
    websocket.send(CAMERA)
    deadline = time.monotonic() + 90  # the first wrap of the track takes a while on a loaded machine
    while time.monotonic() < deadline:
        with contextlib.suppress(TimeoutError):
            websocket.recv(timeout=0.1)  # keep reading, so viser never waits for us
        new = [s for cid, s in list(stack.viewer.sessions.items()) if cid not in before]
        if new and (new[0].rig is not None or "⚠" in new[0].header):  # drawn, or gave up
            return websocket, new[0]
    websocket.close()
    raise AssertionError("the viewer session never showed a run or an error")


def test_a_members_view_shows_the_run_of_its_project(stack: Stack) -> None:
    job = stack.world.job_id
    ws, session = _session_of(stack, stack.relay_url(f"job/{job}"), _cookie(stack, "viewer"))
    try:
        assert session.header.startswith(f"**Run {job}** · p1-assemblies"), session.header
        assert session.rig is not None  # resolved in p1, where the job's assembly lives
        assert session.source.identity.token == stack.world.tokens["viewer"]
    finally:
        ws.close()


def test_an_outsider_is_refused_by_the_relay_and_gets_nothing_from_the_viser_port(stack: Stack) -> None:
    job = stack.world.job_id
    with pytest.raises(InvalidStatus) as refused:  # closed (1008) before the handshake: HTTP 403
        connect(
            stack.relay_url(f"job/{job}"),
            subprotocols=[PROTOCOL],  # type: ignore[list-item]
            additional_headers=_cookie(stack, "outsider"),
            open_timeout=20,
        )
    assert refused.value.response.status_code == 403
    ws, session = _session_of(stack, stack.viser_url(f"job/{job}"), _cookie(stack, "outsider"))
    try:
        assert "⚠" in session.header and "404" in session.header and "p1-assemblies" not in session.header
        assert session.rig is None
    finally:
        ws.close()
    ws, session = _session_of(stack, stack.viser_url(f"job/{job}"), {})
    try:
        assert "⚠" in session.header and "401" in session.header and session.rig is None
    finally:
        ws.close()


def test_identity_from_the_websocket_headers() -> None:
    bearer = identity_from_headers({"Authorization": "Bearer abc", "Cookie": "telasto_session=zzz"})
    assert bearer.token == "abc" and bearer.headers() == {"Authorization": "Bearer abc"}
    cookie = identity_from_headers({"cookie": "other=1; telasto_session=xyz", "X-Telasto-User": "ann"})
    assert cookie.token == "xyz" and cookie.headers() == {"Authorization": "Bearer xyz", "X-Telasto-User": "ann"}
    assert identity_from_headers({"Authorization": "Bearer " + "a" * 500}).token is None
    assert identity_from_headers({"Authorization": "Basic dTpw"}).headers() == {}


def test_an_assembly_of_a_project_opens_in_that_project_only(stack: Stack) -> None:
    """``/viewer/assembly/<name>/?project=p1`` (the library page's "Open 3D"): resolved in p1, for p1's viewer."""
    name = "p1-assemblies"
    ws, session = _session_of(stack, stack.relay_url(f"assembly/{name}?project=p1"), _cookie(stack, "viewer"))
    try:
        assert session.header.startswith(f"**{name}**"), session.header
        assert session.rig is not None and session.source.project == "p1"
    finally:
        ws.close()
    for url, role in ((f"assembly/{name}", "viewer"), (f"assembly/{name}?project=p1", "outsider")):
        with pytest.raises(InvalidStatus) as refused:  # not in the default project / not a member of p1
            connect(
                stack.relay_url(url),
                subprotocols=[PROTOCOL],  # type: ignore[list-item]
                additional_headers=_cookie(stack, role),
                open_timeout=20,
            )
        assert refused.value.response.status_code == 403
