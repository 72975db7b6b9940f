"""End to end: a real ``telasto serve`` (temp storage, free ports) driven by the Debian chromium.

Library -> short type-1 run -> its progress reaches the end -> its 3D view shows the track -> two runs
compared. Screenshots go to test-artifacts/. A page or route that is missing fails its test, naming it.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest
from testkit.browser_tools import (
    ARTIFACTS,
    VIEWPORT,
    changed_pixels,
    changed_screenshot,
    chromium,
    free_port,
    screenshot,
    settled_screenshot,
)

pytestmark = pytest.mark.e2e

ASSEMBLY = "thesis-sled-type1"
RUN_END_S = 1.0  # simulated seconds: short, but the track really runs
RUN_TIMEOUT_S = 420


@dataclass
class Served:
    url: str
    process: subprocess.Popen[bytes]
    log: Path


def _wait_healthy(url: str, process: subprocess.Popen[bytes], log: Path) -> None:
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline:
        if process.poll() is not None:
            tail = log.read_text(errors="replace")[-1500:]
            pytest.fail(f"telasto serve exited with {process.returncode}:\n{tail}")
        try:
            if httpx.get(f"{url}/api/health", timeout=2).status_code == 200:
                return
        except httpx.HTTPError:
            pass
        time.sleep(0.5)
    pytest.fail("telasto serve did not answer /api/health within 90 s")


@pytest.fixture(scope="module")
def served(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Served]:
    telasto = shutil.which("telasto") or str(Path(__file__).resolve().parents[2] / ".venv" / "bin" / "telasto")
    storage = tmp_path_factory.mktemp("storage")
    port, viewer_port = free_port(), free_port()
    env = {
        **os.environ,
        "TELASTO_STORAGE_DIR": str(storage),
        "TELASTO_PORT": str(port),
        "TELASTO_VIEWER_PORT": str(viewer_port),
        "TELASTO_HOST": "127.0.0.1",
    }
    log = storage / "serve.log"
    with log.open("wb") as out:
        process = subprocess.Popen([telasto, "serve"], env=env, stdout=out, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    try:
        _wait_healthy(url, process, log)
        yield Served(url, process, log)
    finally:
        process.terminate()
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout=10)


def _require_api(served: Served, path: str, part: str) -> None:
    response = httpx.get(f"{served.url}{path}", timeout=10)
    assert response.status_code != 404, f"{path} is not served ({part}): {response.text[:200]}"


def _wait_finished(served: Served, job_id: str) -> dict:
    deadline = time.monotonic() + RUN_TIMEOUT_S
    while time.monotonic() < deadline:
        job = httpx.get(f"{served.url}/api/jobs/{job_id}", timeout=10).json()
        if job["state"] in ("succeeded", "failed", "diverged", "cancelled"):
            return job
        time.sleep(1.0)
    pytest.fail(f"run {job_id} did not finish in {RUN_TIMEOUT_S} s")


def _submit(served: Served, speed_kmh: float, end_time_s: float = RUN_END_S) -> str:
    body = {
        "assembly": ASSEMBLY,
        "revision": None,
        "speed_kmh": speed_kmh,
        "end_time_s": end_time_s,
        "window_s": [end_time_s / 2, end_time_s],
        "priority": 0,
    }
    response = httpx.post(f"{served.url}/api/jobs", json=body, timeout=30)
    assert response.status_code == 202, response.text
    return str(response.json()["id"])


def test_library_lists_and_opens_the_seeded_assembly(served: Served) -> None:
    _require_api(served, "/api/assemblies", "design library REST API")
    with chromium() as browser:
        page = browser.new_page(viewport=VIEWPORT)
        page.set_default_timeout(60000)
        page.goto(f"{served.url}/")
        page.get_by_role("button", name=ASSEMBLY).first.click()
        page.get_by_role("heading", name=ASSEMBLY).wait_for()
        page.get_by_role("tab", name="Revisions & diff").wait_for()
        screenshot(page, "e2e_library")
        _edit_and_diff(page)
        page.get_by_role("tab", name="Subsystems").click()
        page.locator("#items li button").first.wait_for()
        assert page.locator("#items li button").count() >= 3


def _edit_and_diff(page: object) -> None:
    """Edit the assembly's description as a new revision (PUT with base_revision) and see it in the diff."""
    page.get_by_role("tab", name="Edit").click()  # type: ignore[attr-defined]
    area = page.locator("#detail textarea")  # type: ignore[attr-defined]
    spec = json.loads(area.input_value())
    spec["description"] = "edited by the e2e test"
    area.fill(json.dumps(spec, indent=2))
    page.get_by_role("button", name="Save new revision").click()  # type: ignore[attr-defined]
    page.locator(".detail-head .hint", has_text="revision 2").wait_for()  # type: ignore[attr-defined]
    page.get_by_role("tab", name="Revisions & diff").click()  # type: ignore[attr-defined]
    page.locator("table.diff td", has_text="description").first.wait_for()  # type: ignore[attr-defined]
    assert page.locator("table.diff td.to", has_text="edited by the e2e test").count() == 1  # type: ignore[attr-defined]
    screenshot(page, "e2e_library_diff")


def test_run_from_the_runs_page_reaches_the_end_and_shows_the_track(served: Served) -> None:
    _require_api(served, "/api/assemblies", "design library REST API")
    _require_api(served, "/api/jobs", "jobs REST API")
    with chromium() as browser:
        page = browser.new_page(viewport=VIEWPORT)
        page.set_default_timeout(90000)
        page.goto(f"{served.url}/runs")
        page.locator(f'#run-assembly option[value="{ASSEMBLY}"]').wait_for(state="attached")
        page.select_option("#run-assembly", ASSEMBLY)
        page.fill("#run-end", str(RUN_END_S))
        page.fill("#run-window-a", str(RUN_END_S / 2))
        page.fill("#run-window-b", str(RUN_END_S))
        page.get_by_role("button", name="Start run").click()
        row = page.locator("#jobs tbody tr").first
        row.wait_for()
        job_id = row.get_attribute("data-job")
        assert job_id
        screenshot(page, "e2e_runs_queued")
        job = _wait_finished(served, job_id)
        assert job["state"] == "succeeded", job.get("error")
        page.locator(f'#jobs tr[data-job="{job_id}"][data-state="succeeded"]').wait_for()
        assert page.locator(f'#jobs tr[data-job="{job_id}"] [role=progressbar]').get_attribute("aria-valuenow") == "100"
        screenshot(page, "e2e_runs_finished")
        _check_run_page(page, served, job_id)


def _check_run_page(page: object, served: Served, job_id: str) -> None:
    page.goto(f"{served.url}/runs/{job_id}")  # type: ignore[attr-defined]
    page.locator("#run-state.badge.succeeded").wait_for()  # type: ignore[attr-defined]
    page.locator("#plot-torque .uplot").wait_for()  # type: ignore[attr-defined]
    frame = page.frame_locator("#viewer")  # type: ignore[attr-defined]
    frame.get_by_text("Show track").wait_for()
    frame.locator("canvas").first.wait_for()
    box = page.locator("#viewer").bounding_box()  # type: ignore[attr-defined]
    assert box is not None
    area = (int(box["x"]), int(box["y"]), int(box["x"] + box["width"] * 0.6), int(box["y"] + box["height"]))
    # software WebGL: let the first frames and viser's fade-in finish (until the view is still)
    with_track = settled_screenshot(page, f"e2e_run_{job_id}_with_track", area, timeout_s=8.0)
    frame.get_by_role("checkbox").first.click()
    without_track = changed_screenshot(page, f"e2e_run_{job_id}_without_track", with_track, area, 1500, 4.0)
    assert changed_pixels(with_track, without_track, area) > 1500, "the 3D view does not show the track"
    csv = httpx.get(f"{served.url}/api/jobs/{job_id}/results.csv", timeout=30)
    assert csv.status_code == 200 and csv.text.lstrip('"').startswith("time_s")


def test_two_runs_compared_side_by_side(served: Served) -> None:
    _require_api(served, "/api/jobs", "jobs REST API")
    # the second run simulates longer, so that it is still queued or running when its page opens (the compiled
    # track element runs a RUN_END_S run in well under the browser's start-up)
    first, second = _submit(served, 15.0), _submit(served, 30.0, 6 * RUN_END_S)
    with chromium() as browser:
        page = browser.new_page(viewport=VIEWPORT)
        page.set_default_timeout(RUN_TIMEOUT_S * 1000)
        # Live: the run page is opened while the second run is queued or running and follows its stream.
        page.goto(f"{served.url}/runs/{second}")
        assert page.locator("#run-state").text_content() in ("…", "queued", "running")
        page.locator("#run-state.badge.succeeded").wait_for()
        page.locator('.progress[role=progressbar][aria-valuenow="100"]').wait_for()
        page.frame_locator("#viewer").get_by_text("succeeded", exact=False).first.wait_for()
        assert page.locator("#summary .metric .value").first.text_content() != "–"
        page.locator("#losses:not([hidden]) .loss-seg").first.wait_for()  # the loss budget as a stacked bar
        assert page.locator('#losses .loss-seg[data-name="belt_bending"]').count() == 1
        assert "remainder" in (page.locator("#losses-note").text_content() or "")
        screenshot(page, "e2e_run_live_finished")
        page.locator("#losses").screenshot(path=str(ARTIFACTS / "e2e_run_loss_budget.png"))
        for job_id in (first, second):
            job = _wait_finished(served, job_id)
            assert job["state"] == "succeeded", job.get("error")
        page.set_default_timeout(60000)
        page.goto(f"{served.url}/compare?jobs={first},{second}")
        page.locator("#compare-table thead th a").nth(1).wait_for()
        page.locator("#plot-time .uplot").wait_for()
        page.locator("#plot-speed .uplot").wait_for()
        assert page.locator("#compare-table thead th a").count() == 2
        screenshot(page, "e2e_compare")
