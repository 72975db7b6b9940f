"""The viser server of the workbench: one server, one independent scene and panel per browser client.

``start(settings)`` is called by the app at start-up (embedded mode) and returns a handle whose ``stop()`` the
app calls at shutdown. The server binds to the app's host only; viser moves to the next free port when the
configured one is taken, so the handle reports the port actually bound (``handle.port``). Each client's
session calls the API with the credential of the browser user who opened it (``telasto.viewer.identity``).
"""

from __future__ import annotations

import logging
import threading
from dataclasses import dataclass, field

import viser

from telasto.config import Settings
from telasto.viewer.identity import client_identity
from telasto.viewer.selection import client_request_path, parse_selection
from telasto.viewer.session import ClientSession
from telasto.viewer.source import ApiSource, api_base_url

LOG = logging.getLogger(__name__)
BRAND_BLUE = (47, 111, 222)
# From the left, slightly in front and above, looking at the middle of the slide rails.
CAMERA_POSITION = (0.35, -1.75, 0.45)
CAMERA_LOOK_AT = (0.7, 0.0, -0.15)


@dataclass
class ViewerHandle:
    """The running viewer: its viser server, bound port, and the live client sessions."""

    server: viser.ViserServer
    api_url: str
    sessions: dict[int, ClientSession] = field(default_factory=dict)
    lock: threading.Lock = field(default_factory=threading.Lock)

    @property
    def port(self) -> int:
        return int(self.server.get_port())

    @property
    def host(self) -> str:
        return str(self.server.get_host())

    def stop(self) -> None:
        """Stop every session's threads, then the server."""
        with self.lock:
            sessions = list(self.sessions.values())
            self.sessions.clear()
        for session in sessions:
            session.close()
        self.server.stop()


def _connect(handle: ViewerHandle, client: viser.ClientHandle) -> None:
    """Build the new client's own session and show what its URL asked for."""
    client.gui.configure_theme(
        control_width="medium",
        show_share_button=False,
        show_logo=False,
        brand_color=BRAND_BLUE,
    )
    client.scene.configure_default_lights(enabled=True, cast_shadow=False)  # no shadows: see scene.py
    client.camera.up_direction = (0.0, 0.0, 1.0)
    client.camera.position = CAMERA_POSITION
    client.camera.look_at = CAMERA_LOOK_AT
    identity = client_identity(handle.server, client.client_id)  # the view acts as the browser's user
    session = ClientSession(client, ApiSource(handle.api_url, identity=identity))
    with handle.lock:
        handle.sessions[client.client_id] = session
    session.open(parse_selection(client_request_path(handle.server, client.client_id)))


def _disconnect(handle: ViewerHandle, client: viser.ClientHandle) -> None:
    with handle.lock:
        session = handle.sessions.pop(client.client_id, None)
    if session is not None:
        session.close()
        session.source.close()


def start(settings: Settings) -> ViewerHandle:
    """Start the viser server on ``settings.host`` / ``settings.viewer_port`` (or the next free port)."""
    server = viser.ViserServer(host=settings.host, port=settings.viewer_port, label="telasto", verbose=False)
    server.gui.configure_theme(show_share_button=False, show_logo=False, brand_color=BRAND_BLUE)
    server.scene.set_up_direction("+z")
    server.scene.configure_default_lights(enabled=True, cast_shadow=False)
    server.initial_camera.position = CAMERA_POSITION
    server.initial_camera.look_at = CAMERA_LOOK_AT
    handle = ViewerHandle(server=server, api_url=api_base_url(settings))
    server.on_client_connect(lambda client: _connect(handle, client))
    server.on_client_disconnect(lambda client: _disconnect(handle, client))
    if handle.port != settings.viewer_port:
        # viser moved on silently; the /viewer/ relay finds the real port only through app.state.viewer.
        LOG.warning("viewer port %d was taken; the 3D view listens on %d", settings.viewer_port, handle.port)
    return handle
