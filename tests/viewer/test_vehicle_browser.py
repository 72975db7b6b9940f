"""A full-vehicle run in the 3D view, in a real browser, against the stand-in API (testkit/fake_api.py).

The run is real: 1 s of the seeded thesis sled on the road (~3 CPU s), its progress events replayed as the
job's event stream. Screenshots land in test-artifacts/ (vehicle_run_*.png).
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass

import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim_contract.settings import SimSettings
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
from testkit.fake_api import VEHICLE_ASSEMBLY, VEHICLE_JOB, FakeApi, served, vehicle_run
from viewer_rigs import make_rig

pytestmark = pytest.mark.e2e
CANVAS = (0, 0, 880, 800)  # the 3D canvas left of the panel


@dataclass
class Stack:
    base_url: str
    api: FakeApi


@pytest.fixture(scope="module")
def stack() -> Iterator[Stack]:
    rig = make_rig(assembly_name="demo")
    settings = SimSettings(speed_kmh=20.0, end_time_s=1.0, window_s=(0.8, 1.0))
    api = FakeApi(rig, wrap_for_view(rig).poses, vehicle=vehicle_run(seed_vehicle_rig("thesis-sled"), settings))
    with served(api) as (base_url, _):
        yield Stack(base_url, api)


def test_a_vehicle_run_is_drawn_and_replays(stack: Stack) -> None:
    with chromium() as browser:
        page = browser.new_page(viewport=VIEWPORT)  # type: ignore[attr-defined]
        page.set_default_timeout(90000)  # software WebGL on a shared 2-core machine is slow
        page.goto(f"{stack.base_url}/viewer/job/{VEHICLE_JOB}/")
        wait_for_canvas(page)
        page.get_by_text("Follow vehicle").wait_for()
        page.get_by_text("succeeded", exact=False).first.wait_for()
        # SwiftShader needs a moment for the first frames (and viser fades the scene in): until the view is still
        with_track = settled_screenshot(page, "vehicle_run_with_track", CANVAS, timeout_s=6.0)
        page.get_by_role("checkbox").first.click()  # "Show track"
        without_track = changed_screenshot(page, "vehicle_run_without_track", with_track, CANVAS, 2000, timeout_s=2.0)
        assert changed_pixels(with_track, without_track, box=CANVAS) > 2000  # the belt round the suspension
        page.get_by_role("checkbox").first.click()
        page.get_by_role("button", name="Play").click()
        time.sleep(0.4)
        playing = screenshot(page, "vehicle_run_playing")
        assert changed_pixels(with_track, playing, box=CANVAS) > 50  # the settling sled moves


def test_a_vehicle_assembly_opens_as_the_sled_at_its_start_pose(stack: Stack) -> None:
    """The library's "Open 3D" on a type-2 assembly: its /rig is a 422, so the view draws the vehicle rig."""
    with chromium() as browser:
        page = browser.new_page(viewport=VIEWPORT)  # type: ignore[attr-defined]
        page.set_default_timeout(90000)
        page.goto(f"{stack.base_url}/viewer/assembly/{VEHICLE_ASSEMBLY}/")
        wait_for_canvas(page)
        page.get_by_text("full vehicle, start pose", exact=False).wait_for()
        page.get_by_text("Follow vehicle").wait_for()
        with_track = settled_screenshot(page, "vehicle_assembly_with_track", CANVAS, timeout_s=6.0)
        page.get_by_role("checkbox").first.click()  # "Show track"
        without_track = changed_screenshot(page, "vehicle_assembly_without_track", with_track, CANVAS, 2000, 2.0)
        assert changed_pixels(with_track, without_track, box=CANVAS) > 2000  # the belt is drawn
        assert "⚠" not in page.inner_text("body")
