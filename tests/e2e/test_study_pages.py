"""End to end: a tiny study through the API on a real ``telasto serve``, its page, and the validation page.

2 variants x 1 speed of 1 simulated second (window 0.5-1 s): the page is opened while the runs are queued and
follows them to the end by polling. A second study is cancelled from its page. The layout of a full study
(8 variants x 3 speeds, the benchmark's figures) is checked with the study's API answer replaced in the
browser. Screenshots go to test-artifacts/.
"""

from __future__ import annotations

import json
import re
import time
from pathlib import Path
from typing import Any, cast

import httpx
import pytest
from playwright.sync_api import expect
from test_workbench import Served, served
from testkit.browser_tools import ARTIFACTS, VIEWPORT, chromium, screenshot

pytestmark = pytest.mark.e2e

__all__ = ["served"]  # the module-scoped server fixture, shared by this module's tests

STUDY = {
    "name": "e2e-tiny",
    "description": "two sprockets at one speed",
    "base": {"assembly": "thesis-sled-type1"},
    "speeds_kmh": [25],
    "settings": {"end_time_s": 1.0, "window_s": [0.5, 1.0]},
    "variants": [{"name": "big-sprocket", "changes": {"sprocket.teeth": 9}}],
}
STUDY_TIMEOUT_S = 150
MEASURED = Path(__file__).resolve().parents[2] / "examples" / "studies" / "synthetic-engine-side-25kmh.csv"
BAD_CSV = "time_s,speed_kmh,torque_nm\n0.0,25,4.1\n0.1,25,4.2\n0.05,25,4.3\n"  # line 4: time goes back


def _create(served: Served, spec: dict[str, Any]) -> dict[str, Any]:
    assert httpx.get(f"{served.url}/api/studies", timeout=10).status_code != 404, "/api/studies is not served"
    created = httpx.post(f"{served.url}/api/studies", json=spec, timeout=120)
    assert created.status_code == 201, created.text
    view: dict[str, Any] = created.json()
    assert view["url"] == f"/studies/{view['id']}"
    return view


def _wait_finished(served: Served, study_id: int) -> dict[str, Any]:
    deadline = time.monotonic() + STUDY_TIMEOUT_S
    while True:
        view: dict[str, Any] = httpx.get(f"{served.url}/api/studies/{study_id}", timeout=10).json()
        if view["progress"]["state"] in ("finished", "cancelled"):
            return view
        if time.monotonic() > deadline:
            pytest.fail(f"study {study_id} did not finish in {STUDY_TIMEOUT_S} s: {view['progress']}")
        time.sleep(1.0)


@pytest.fixture(scope="module")
def tiny_study(served: Served) -> dict[str, Any]:
    view = _create(served, STUDY)
    assert view["progress"]["total"] == 2
    return view


def _new_page(browser: object, timeout_ms: int = 30000) -> Any:
    page: Any = cast(Any, browser).new_page(viewport=VIEWPORT)
    page.set_default_timeout(timeout_ms)
    return page


def test_study_page_follows_the_runs_and_shows_table_and_curves(served: Served, tiny_study: dict[str, Any]) -> None:
    study_id = tiny_study["id"]
    with chromium() as browser:
        page = _new_page(browser)
        page.goto(f"{served.url}/studies/{study_id}")  # opened while the runs are queued: the page polls
        expect(page.locator("#study-state")).not_to_have_text("…")  # no page-world eval: the CSP forbids it
        live_state = page.locator("#study-state").text_content()
        page.locator("#study-state.badge.finished").wait_for(timeout=STUDY_TIMEOUT_S * 1000)
        assert _wait_finished(served, study_id)["progress"]["counts"] == {"succeeded": 2}
        assert page.locator("#study-progress").get_attribute("aria-valuenow") == "100"
        assert page.locator('#study-counts [data-state="succeeded"] .n').text_content() == "2"
        rows = page.locator("#comparison tbody tr")
        rows.nth(1).wait_for()
        assert rows.count() == 2
        assert page.locator('#comparison tr[data-variant="baseline"] .chg.base').first.text_content() == "baseline"
        big = page.locator('#comparison tr[data-variant="big-sprocket"]')
        assert big.get_attribute("data-mark") in ("less", "more", "ns")
        assert "%" in (big.locator(".chg-cell").first.text_content() or "")
        assert page.locator("#ranking li").count() == 2
        page.locator("#plot-curves .uplot canvas").wait_for()
        assert page.locator("#plot-curves .u-legend").get_by_text("big-sprocket").count() == 1
        assert page.locator("#export-csv").get_attribute("href") == f"/api/studies/{study_id}/comparison.csv"
        assert page.locator("#study-cancel").is_hidden()
        screenshot(page, f"e2e_study_{study_id}")
        print(f"study {study_id}: the page first showed '{live_state}'")
        page.goto(f"{served.url}/studies")
        page.locator(f'#studies tr[data-study="{study_id}"][data-state="finished"]').wait_for()
        screenshot(page, "e2e_studies")
        page.goto(f"{served.url}/studies/987654")
        page.get_by_role("heading", name="Not found").wait_for()
        _tab_to(page, "Validation")  # the nav is reachable from the keyboard
        screenshot(page, "e2e_study_not_found")
        page.keyboard.press("Enter")
        page.get_by_role("heading", name="Validation").wait_for()


def _tab_to(page: Any, label: str, presses: int = 12) -> None:
    """Press Tab until the focused element's text is ``label``."""
    for _ in range(presses):
        page.keyboard.press("Tab")
        if page.evaluate("document.activeElement && document.activeElement.textContent.trim()") == label:
            return
    pytest.fail(f"'{label}' is not reachable with Tab")


def test_validation_page_refuses_a_bad_csv_and_shows_the_error(served: Served, tiny_study: dict[str, Any]) -> None:
    _wait_finished(served, tiny_study["id"])
    with chromium() as browser:
        page = _new_page(browser)
        page.goto(f"{served.url}/studies/{tiny_study['id']}")
        page.get_by_role("link", name="Validate…").click()  # the study comes along, chosen
        page.locator(f'#study option[value="{tiny_study["id"]}"]').wait_for(state="attached")
        assert page.locator("#study").input_value() == str(tiny_study["id"])
        bad = {"name": "bad.csv", "mimeType": "text/csv", "buffer": BAD_CSV.encode()}
        page.set_input_files("#csv-file", files=[bad])
        page.get_by_role("button", name="Upload measurement").click()
        refusal = page.locator("#upload-error")
        refusal.get_by_text("line 4").wait_for()
        screenshot(page, "e2e_validation_refused")
        page.set_input_files("#csv-file", str(MEASURED))
        page.select_option("#m-side", "engine")
        page.get_by_role("button", name="Upload measurement").click()
        page.locator("#measurement-info", has_text="engine side").wait_for()
        assert refusal.is_hidden()
        page.fill("#windows", "4-10")
        page.get_by_role("button", name="Compute the error").click()
        page.locator("#errors tbody tr").nth(1).wait_for()
        assert "%" in (page.locator("#errors tbody tr td.err").first.text_content() or "")
        page.locator("#plot-validation .uplot canvas").wait_for()
        assert page.locator("#plot-validation .u-legend").get_by_text("simulated: big-sprocket").count() == 1
        page.evaluate("window.scrollTo(0, 0)")
        screenshot(page, "e2e_validation")


def test_a_study_is_cancelled_from_its_page(served: Served, tiny_study: dict[str, Any]) -> None:
    _wait_finished(served, tiny_study["id"])  # one study at a time on the embedded worker
    view = _create(
        served,
        {
            **STUDY,
            "name": "e2e-cancel",
            "speeds_kmh": [12, 18],
            "settings": {"end_time_s": 6.0, "window_s": [4.0, 6.0]},
        },
    )
    with chromium() as browser:
        page = _new_page(browser)
        page.on("dialog", lambda dialog: dialog.accept())
        page.goto(f"{served.url}/studies/{view['id']}")
        page.get_by_role("button", name="Cancel study").click()
        page.locator("#study-state.badge.cancelled").wait_for()
        assert page.locator("#study-cancel").is_hidden()
        page.locator('#study-counts [data-state="cancelled"]').wait_for()
        # the page keeps polling after the cancel until no job is left running
        page.locator('#study-counts [data-state="running"]').wait_for(state="detached", timeout=60000)
        screenshot(page, "e2e_study_cancelled")
    assert _wait_finished(served, view["id"])["progress"]["state"] == "cancelled"


def test_a_full_study_lays_out_at_1280(served: Served, tiny_study: dict[str, Any]) -> None:
    """8 variants x 3 speeds, one run still going: the page's API answer is replaced in the browser."""
    study_id = tiny_study["id"]
    fake = _full_study_view(study_id)
    with chromium() as browser:
        page = _new_page(browser)
        page.route(
            f"**/api/studies/{study_id}",
            lambda route: route.fulfill(status=200, content_type="application/json", body=json.dumps(fake)),
        )
        page.goto(f"{served.url}/studies/{study_id}")
        page.locator("#comparison tbody tr").nth(23).wait_for()
        assert page.locator("#study-state.badge.running").count() == 1 and page.locator("#study-cancel").is_visible()
        assert page.locator('#comparison tr[data-mark="ns"] .ns-tag').count() == 2
        page.locator("#plot-curves .uplot canvas").wait_for()
        width = page.evaluate("document.documentElement.scrollWidth")
        assert width <= VIEWPORT["width"], f"the page is {width} px wide at 1280"
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "e2e_study_full.png"), full_page=True)


BENCH = {  # the benchmark's run 4 (docs/studies.md): baseline torque per speed and each variant's change, %
    "baseline": (8.571, 12.794, 14.637),
    "sprocket=8T-92mm,wheels=stock,rail=ptfe-uhmwpe": (-4.3, -2.9, -2.9),
    "sprocket=8T-92mm,wheels=big-rear,rail=uhmwpe": (-3.3, -4.6, -5.1),
    "sprocket=8T-92mm,wheels=big-rear,rail=ptfe-uhmwpe": (-7.8, -7.6, -8.4),
    "sprocket=9T-104mm,wheels=stock,rail=uhmwpe": (-1.4, -7.3, -7.8),
    "sprocket=9T-104mm,wheels=stock,rail=ptfe-uhmwpe": (-7.0, -10.7, -11.6),
    "sprocket=9T-104mm,wheels=big-rear,rail=uhmwpe": (-0.2, -6.4, -8.5),
    "sprocket=9T-104mm,wheels=big-rear,rail=ptfe-uhmwpe": (-7.9, -0.3, -12.5),
}


def _full_study_view(study_id: int) -> dict[str, Any]:
    speeds = [10.0, 25.0, 50.0]
    rows: list[dict[str, Any]] = []
    curves: list[dict[str, Any]] = []
    ranking: list[dict[str, Any]] = []
    for v, (name, values) in enumerate(BENCH.items()):
        torques = []
        for s, speed in enumerate(speeds):
            base = BENCH["baseline"][s]
            torque = base if name == "baseline" else base * (1 + values[s] / 100)
            sigma = 0.05
            change = None if name == "baseline" else values[s]
            state = "running" if (v, s) == (7, 2) else "succeeded"
            row = {
                "variant": name,
                "speed_kmh": speed,
                "state": state,
                "job_id": str(100 + 3 * v + s),
                "mean_torque_nm": torque,
                "torque_sigma_nm": sigma,
                "power_w": torque * speed / 3.6 / 0.092,
                "power_sigma_w": 1.0,
                "torque_change_pct": change,
                "torque_change_sigma_pct": 0.8,
                "power_change_pct": change,
                "power_change_sigma_pct": 0.8,
                "rank_at_speed": 1 + (v + s) % 8,
                "significant": None if change is None else abs(change) > 0.8,
            }
            if state == "running":
                row.update(mean_torque_nm=None, power_w=None, torque_change_pct=None, significant=None)
            else:
                torques.append(torque)
            rows.append(row)
        curves.append({"variant": name, "speed_kmh": speeds[: len(torques)], "mean_torque_nm": torques})
        ranking.append(
            {
                "variant": name,
                "mean_torque_change_pct": 0.0 if name == "baseline" else sum(values) / 3,
                "speeds_compared": 3,
                "significant_at": speeds,
                "is_baseline": name == "baseline",
            }
        )
    ranking.sort(key=lambda r: r["mean_torque_change_pct"])
    for rank, entry in enumerate(ranking, start=1):
        entry["rank"] = rank
    counts = {"succeeded": 23, "running": 1}
    return {
        "id": study_id,
        "name": "thesis-sled",
        "description": "sprockets x wheel sizes x rail materials",
        "base_assembly": "thesis-sled-type1",
        "base_revision": 1,
        "speeds_kmh": speeds,
        "n_variants": 8,
        "created_by": "e2e",
        "created_at": "2026-12-13T10:00:00Z",
        "cancelled_at": None,
        "progress": {"state": "running", "total": 24, "counts": counts, "fraction": 0.97, "finished": 23},
        "url": f"/studies/{study_id}",
        "settings": {"end_time_s": 6.0, "window_s": [4.0, 6.0]},
        "variants": [
            {
                "name": n,
                "source": "grid",
                "changes": {} if n == "baseline" else {"sprocket.teeth": 9},
                "assembly": "thesis-sled-type1",
                "assembly_revision": 1,
                "jobs": {},
            }
            for n in BENCH
        ],
        "comparison": {
            "baseline": "baseline",
            "speeds_kmh": speeds,
            "rows": rows,
            "ranking": ranking,
            "curves": curves,
            "significance_k": 1.0,
        },
        "links": {},
    }


TINY_YAML = """# typed in the New study panel: 2 variants x 1 speed of 1 simulated second
name: e2e-from-browser
base: {assembly: thesis-sled-type1}
speeds_kmh: [25]
settings: {end_time_s: 1.0, window_s: [0.5, 1.0]}
max_jobs: 1
variants:
  - name: big-sprocket
    changes: {sprocket.teeth: 9}
"""
EXTEND_YAML = "variants:\n  - name: teeth-7\n    changes: {sprocket.teeth: 7}\n"


def test_a_study_is_created_and_extended_from_the_browser(served: Served) -> None:
    """Example loaded and checked, a bad spec refused, a tiny one confirmed, created, opened and extended."""
    examples = httpx.get(f"{served.url}/api/studies/examples", timeout=10)
    assert examples.status_code == 200, f"/api/studies/examples is not served: {examples.status_code}"
    with chromium() as browser:
        page = _new_page(browser)
        page.goto(f"{served.url}/studies")
        page.locator('#example-pick option[value="thesis-sled"]').wait_for(state="attached")
        page.get_by_role("button", name="Load the example").click()
        expect(page.locator("#spec-text")).to_have_value(re.compile("name: thesis-sled"))
        page.get_by_role("button", name="Check").click()
        page.locator("#spec-result", has_text="= 24 jobs").wait_for()
        assert "8 variants × 3 speeds" in (page.locator("#spec-result").text_content() or "")
        page.locator("#new-study").scroll_into_view_if_needed()
        screenshot(page, "e2e_new_study_example_checked")
        page.fill("#spec-text", TINY_YAML.replace("sprocket.teeth", "sprocket.spokes"))
        page.get_by_role("button", name="Create and run").click()
        page.locator("#spec-error", has_text="variant 'big-sprocket': sprocket.spokes").wait_for()
        page.fill("#spec-text", TINY_YAML)
        page.get_by_role("button", name="Create and run").click()  # 2 jobs > max_jobs 1: the server asks
        page.locator("#spec-confirm-wrap", has_text="Queue all 2 jobs").wait_for()
        page.locator("#new-study").scroll_into_view_if_needed()
        screenshot(page, "e2e_new_study_confirm")
        page.check("#spec-confirm")
        page.get_by_role("button", name="Create and run").click()
        page.wait_for_url(f"{served.url}/studies/*")
        study_id = int(page.url.rsplit("/", 1)[1])
        page.locator('#comparison tr[data-variant="big-sprocket"]').wait_for()
        assert page.locator("#study-name").text_content() == "e2e-from-browser"
        page.fill("#extend-text", EXTEND_YAML)
        page.get_by_role("button", name="Add and run").click()  # 1 more job: within the study's max_jobs
        page.locator('#comparison tr[data-variant="teeth-7"]').wait_for()
        page.locator("#extend-result", has_text="now 3 runs").wait_for()
        page.locator("#extend-panel").scroll_into_view_if_needed()
        screenshot(page, f"e2e_study_{study_id}_extended")
    httpx.post(f"{served.url}/api/studies/{study_id}/cancel", timeout=30)  # free the worker for the other tests
