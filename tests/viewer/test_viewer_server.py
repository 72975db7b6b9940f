"""The viewer server: binds to the configured host, reports the port it really took, stops cleanly."""

from __future__ import annotations

import socket

import httpx
from telasto.config import Settings
from telasto.viewer import server as viewer_server
from testkit.browser_tools import free_port


def test_viewer_reports_the_next_port_when_the_configured_one_is_taken() -> None:
    with socket.socket() as blocker:
        blocker.bind(("127.0.0.1", 0))
        blocker.listen()
        taken = blocker.getsockname()[1]
        handle = viewer_server.start(Settings(host="127.0.0.1", port=free_port(), viewer_port=taken))
        try:
            assert handle.port != taken and handle.host == "127.0.0.1"
            page = httpx.get(f"http://127.0.0.1:{handle.port}/", timeout=10)
            assert page.status_code == 200 and "<html" in page.text.lower()
        finally:
            handle.stop()
