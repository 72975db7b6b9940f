"""The 3D view in a real browser, through the same-origin relay, against a stand-in API (testkit/fake_api.py).

Checks: the track is drawn (pixels that change when the belt is hidden), per-client scenes (two pages, two
selections), playback of a finished run with plots, and the relay's subprotocol forwarding.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass

import pytest
from telasto.viewer import server as viewer_server
from telasto.viewer.wrap import wrap_for_view
from testkit.browser_tools import (
    VIEWPORT,
    changed_pixels,
    changed_screenshot,
    chromium,
    screenshot,
    settled_screenshot,
    wait_for_canvas,
)
from testkit.fake_api import FakeApi, served
from viewer_rigs import make_rig

pytestmark = pytest.mark.e2e


@dataclass
class Stack:
    base_url: str
    api: FakeApi
    viewer: viewer_server.ViewerHandle


@pytest.fixture(scope="module")
def stack() -> Iterator[Stack]:
    rig = make_rig(assembly_name="demo")  # thesis-like geometry, independent of the library's seed files
    outcome = wrap_for_view(rig)
    if outcome.poses is None:
        pytest.skip(f"needs the sim wrapper: {outcome.message}")
    api = FakeApi(rig, outcome.poses)
    with served(api) as (base_url, handle):
        yield Stack(base_url, api, handle)


def _open(browser: object, url: str) -> object:
    page = browser.new_page(viewport=VIEWPORT)  # type: ignore[attr-defined]
    page.set_default_timeout(90000)  # software WebGL on a shared 2-core machine is slow
    page.goto(url)
    wait_for_canvas(page)
    return page


def test_assembly_view_draws_the_track_through_the_relay(stack: Stack) -> None:
    with chromium() as browser:
        page = _open(browser, f"{stack.base_url}/viewer/assembly/demo/")
        page.get_by_text("Show track").wait_for()
        # Only the 3D canvas left of the panel counts: the belt covers thousands of pixels at this zoom.
        canvas = (0, 0, 880, 800)
        # SwiftShader needs a moment for the first frames (and viser fades the scene in): until the view is still
        with_track = settled_screenshot(page, "viewer_assembly_with_track", canvas, timeout_s=6.0)
        page.get_by_role("checkbox").first.click()
        without_track = changed_screenshot(page, "viewer_assembly_without_track", with_track, canvas, 3000, 2.0)
        assert changed_pixels(with_track, without_track, box=canvas) > 3000


def test_each_client_sees_its_own_selection(stack: Stack) -> None:
    with chromium() as browser:
        run_page = _open(browser, f"{stack.base_url}/viewer/job/7/")
        assembly_page = _open(browser, f"{stack.base_url}/viewer/assembly/demo/")
        run_page.get_by_text("Run 7", exact=False).first.wait_for()
        assembly_page.get_by_text("Design", exact=True).first.wait_for()
        assert run_page.get_by_text("Design", exact=True).count() == 0
        assert assembly_page.get_by_text("Run 7", exact=False).count() == 0


def test_finished_run_plays_back_with_plots_and_summary(stack: Stack) -> None:
    with chromium() as browser:
        page = _open(browser, f"{stack.base_url}/viewer/job/7/")
        page.get_by_text("succeeded", exact=False).first.wait_for()
        page.get_by_text("Sprocket torque").first.wait_for()
        page.wait_for_function("document.querySelectorAll('.uplot').length >= 2")
        page.get_by_text("42.5").first.wait_for()  # the job's mean torque in the summary
        page.get_by_role("button", name="Play").click()
        time.sleep(1.5)
        first = screenshot(page, "viewer_run_playing_1")
        time.sleep(1.0)
        second = screenshot(page, "viewer_run_playing_2")
        assert changed_pixels(first, second, box=(0, 0, 880, 800)) > 50  # the belt moves


def test_selection_urls_redirect_to_the_client_page_with_its_socket(stack: Stack) -> None:
    httpx = pytest.importorskip("httpx")
    response = httpx.get(f"{stack.base_url}/viewer/")
    assert response.status_code == 200 and "<html" in response.text.lower()
    host = stack.base_url.removeprefix("http://")
    expected = f"/viewer/?websocket=ws://{host}/viewer/job/7"
    for path in ("/viewer/job/7/", "/viewer/?job=7"):
        assert httpx.get(f"{stack.base_url}{path}", follow_redirects=False).headers["location"] == expected
