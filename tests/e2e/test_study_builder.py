"""End to end: the shipped example study built by clicking in the study builder (/studies), then run short.

The builder writes the same study file as examples/studies/thesis-sled.yaml: the server's check of the written
file must find the example's 8 variants x 3 speeds = 24 jobs. The material the example brings along in its
``library`` section is imported first (the builder offers the library's materials). Then the same grid is run at
one speed for 1 simulated second (8 jobs) and the study page shows the comparison of all eight variants.
Screenshots go to test-artifacts/.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, cast

import httpx
import pytest
import yaml
from test_workbench import Served, served
from testkit.browser_tools import VIEWPORT, chromium, screenshot

pytestmark = pytest.mark.e2e

__all__ = ["served"]

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "studies" / "thesis-sled.yaml"
RUN_TIMEOUT_S = 420


def _example() -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(EXAMPLE.read_text(encoding="utf-8"))
    return data


def _import_example_material(served: Served) -> None:
    for spec in _example().get("library", []):
        answer = httpx.post(f"{served.url}/api/materials", json=spec, timeout=30)
        assert answer.status_code in (201, 409), answer.text


def _add_axis(page: Any, axis: dict[str, Any]) -> None:
    """One grid axis by clicking: name it, then per option a name and each change picked from the menu."""
    page.click("#builder-add-axis")
    card = page.locator(".builder-axis").last
    card.locator(".axis-name").fill(axis["axis"])
    for index, option in enumerate(axis["options"]):
        if index > 0:
            card.locator(".add-option").click()
        card.locator(".option-name").nth(index).fill(option["name"])
        for path, value in (option.get("changes") or {}).items():
            card.locator(".axis-param").select_option(path)
            control = card.locator(".axis-value")
            if isinstance(value, str):
                control.select_option(value)
            else:
                control.fill(str(value))
            card.locator(".add-change").click()
            card.locator(".builder-option .changes").nth(index).get_by_text(path, exact=False).wait_for()


def _build_example(page: Any, example: dict[str, Any]) -> None:
    page.select_option("#builder-base", example["base"]["assembly"])
    page.locator("#builder-add-axis:not([disabled])").wait_for()
    page.fill("#builder-name", example["name"])
    page.fill("#builder-description", example["description"])
    page.fill("#builder-speeds", ", ".join(str(v) for v in example["speeds_kmh"]))
    page.fill("#builder-end", str(example["settings"]["end_time_s"]))
    page.fill("#builder-window-a", str(example["settings"]["window_s"][0]))
    page.fill("#builder-window-b", str(example["settings"]["window_s"][1]))
    for axis in example["grid"]:
        _add_axis(page, axis)


def test_the_example_study_built_by_clicking_runs_and_compares(served: Served) -> None:
    example = _example()
    _import_example_material(served)
    with chromium() as browser:
        page: Any = cast(Any, browser).new_page(viewport=VIEWPORT)
        page.set_default_timeout(30000)
        page.goto(f"{served.url}/studies")
        page.locator('#builder-base option[value="thesis-sled-type1"]').wait_for(state="attached")
        _build_example(page, example)
        summary = page.locator("#builder-summary").text_content() or ""
        assert summary.startswith("8 variants × 3 speeds = 24 jobs"), summary
        page.click("#builder-write")
        written = yaml.safe_load(page.locator("#spec-text").input_value())
        assert written["grid"] == example["grid"] and written["speeds_kmh"] == example["speeds_kmh"]
        page.click("#spec-check")
        page.locator("#spec-result", has_text="= 24 jobs").wait_for()
        assert page.locator("#builder-download").get_attribute("download") == "thesis-sled.yaml"
        page.locator("#study-builder").scroll_into_view_if_needed()
        screenshot(page, "e2e_builder_page")
        # the same grid, run short: one speed, 1 simulated second (8 jobs)
        page.fill("#builder-speeds", "25")
        page.fill("#builder-end", "1")
        page.fill("#builder-window-a", "0.5")
        page.fill("#builder-window-b", "1")
        page.fill("#builder-name", "built-by-clicking")
        page.click("#builder-write")
        page.click("#spec-create")
        page.wait_for_url("**/studies/*")
        page.locator("#study-state.badge.finished").wait_for(timeout=RUN_TIMEOUT_S * 1000)
        page.locator("#comparison tbody tr").nth(7).wait_for()
        assert page.locator("#comparison tbody tr").count() == 8
        screenshot(page, "e2e_builder_study")


def test_the_library_run_button_asks_for_speed_and_simulated_time(served: Served) -> None:
    with chromium() as browser:
        page: Any = cast(Any, browser).new_page(viewport=VIEWPORT)
        page.set_default_timeout(30000)
        page.goto(f"{served.url}/")
        page.click('#items button[data-name="thesis-sled-type1"]')
        page.fill("#lib-run-speed", "30")
        page.fill("#lib-run-end", "1.5")
        screenshot(page, "e2e_library_run")
        page.click("#lib-run-start")
        page.wait_for_url("**/runs/*")
        job_id = page.url.rstrip("/").rsplit("/", 1)[-1]
    settings = httpx.get(f"{served.url}/api/jobs/{job_id}", timeout=10).json()["settings"]
    assert (settings["speed_kmh"], settings["end_time_s"]) == (30.0, 1.5)
    assert settings["window_s"] == pytest.approx([0.9, 1.35])
