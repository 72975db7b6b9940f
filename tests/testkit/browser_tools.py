"""Browser helpers of the e2e and viewer browser tests: the Debian chromium, screenshots, pixel counts."""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
VIEWPORT = {"width": 1280, "height": 800}


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@contextmanager
def chromium() -> Iterator[object]:
    """A headless Debian chromium through playwright (never a downloaded browser); skips when missing."""
    sync_api = pytest.importorskip("playwright.sync_api")
    if not os.path.exists(CHROMIUM):
        pytest.skip("Debian chromium missing: apt-get install -y chromium")
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        try:
            yield browser
        finally:
            browser.close()


def screenshot(page: object, name: str) -> Path:
    ARTIFACTS.mkdir(exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    page.screenshot(path=str(path))  # type: ignore[attr-defined]
    return path


def changed_pixels(before: Path, after: Path, box: tuple[int, int, int, int] | None = None) -> int:
    """How many pixels differ clearly (sum of channel differences > 60) between two screenshots."""
    image_module = pytest.importorskip("PIL.Image")
    chops = pytest.importorskip("PIL.ImageChops")
    first, second = image_module.open(before).convert("RGB"), image_module.open(after).convert("RGB")
    if box is not None:
        first, second = first.crop(box), second.crop(box)
    diff = chops.difference(first, second)
    return sum(1 for r, g, b in diff.getdata() if r + g + b > 60)


def wait_for_canvas(page: object, timeout_ms: int = 30000) -> None:
    """Until the viser client has connected and drawn its canvas."""
    page.wait_for_selector("canvas", timeout=timeout_ms)  # type: ignore[attr-defined]


def _crop(path: Path, box: tuple[int, int, int, int]) -> object:
    image_module = pytest.importorskip("PIL.Image")
    return image_module.open(path).convert("RGB").crop(box)


def settled_screenshot(
    page: object, name: str, box: tuple[int, int, int, int], timeout_s: float, every_s: float = 0.5
) -> Path:
    """A screenshot once the picture inside ``box`` has stopped changing: a shot every ``every_s`` until three
    in a row are identical there and not of one colour (software WebGL draws its first frames slowly and viser
    fades the scene in), or until ``timeout_s`` (the fixed wait this replaces) has passed; the last is kept."""
    chops = pytest.importorskip("PIL.ImageChops")
    deadline = time.monotonic() + timeout_s
    path = screenshot(page, name)
    previous, alike = _crop(path, box), 0
    while time.monotonic() < deadline:
        time.sleep(every_s)
        path = screenshot(page, name)
        current = _crop(path, box)
        same = chops.difference(previous, current).getbbox() is None  # type: ignore[attr-defined]
        drawn = any(low != high for low, high in current.getextrema())  # type: ignore[attr-defined]
        alike = alike + 1 if same and drawn else 0
        if alike >= 2:
            break
        previous = current
    return path


def changed_screenshot(
    page: object, name: str, reference: Path, box: tuple[int, int, int, int], more_than: int, timeout_s: float
) -> Path:
    """A screenshot once more than ``more_than`` pixels inside ``box`` differ clearly from ``reference`` (a shot
    every 0.25 s), or the last one taken when ``timeout_s`` (the fixed wait this replaces) has passed."""
    deadline = time.monotonic() + timeout_s
    path = screenshot(page, name)
    while changed_pixels(reference, path, box) <= more_than and time.monotonic() < deadline:
        time.sleep(0.25)
        path = screenshot(page, name)
    return path
