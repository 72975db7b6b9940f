"""End to end: the study page's robust-comparison panel (issue 17.5) in chromium, API answers replaced.

The study view and its robust comparison are served by the browser's route interception (a study of the
example's shape), so no simulation runs: the test checks the panel, its table, that both canvases are drawn
and that "Save PNG" downloads a PNG. Screenshot: test-artifacts/e2e_study_robust.png.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from test_study_pages import _full_study_view, _new_page
from testkit.browser_tools import ARTIFACTS, chromium, free_port

pytestmark = pytest.mark.e2e
ROBUST = {
    "samples": 16,
    "seed": 0,
    "complete": True,
    "pending_jobs": 0,
    "rank_by": "power at equal track speed (energy per distance), median paired change",
    "baseline_band": [
        {
            "speed_kmh": 25.0,
            "median_torque_nm": 12.68,
            "p05_torque_nm": 12.56,
            "p95_torque_nm": 12.69,
            "median_power_w": 957.0,
            "p05_power_w": 948.0,
            "p95_power_w": 958.0,
        },
        {
            "speed_kmh": 50.0,
            "median_torque_nm": 14.70,
            "p05_torque_nm": 13.53,
            "p95_torque_nm": 15.62,
            "median_power_w": 2219.0,
            "p05_power_w": 2042.0,
            "p95_power_w": 2358.0,
        },
    ],
    "changes": [
        {
            "variant": "9T-104mm",
            "speed_kmh": 25.0,
            "n_pairs": 16,
            "n_left_out": 0,
            "median_change_pct": -4.6,
            "p05_change_pct": -7.0,
            "p95_change_pct": -1.2,
            "median_change_w": -44.0,
            "p05_change_w": -66.0,
            "p95_change_w": -11.0,
            "p_cheaper": 1.0,
            "p_dearer": 0.0,
            "verdict": "cheaper",
            "drivers": [
                {"parameter": "materials.rubber-on-steel.mu_dynamic", "rank_correlation": -0.71},
                {"parameter": "subsystems.track.parts.segment.mass_kg", "rank_correlation": 0.32},
            ],
        },
        {
            "variant": "ptfe-rail",
            "speed_kmh": 25.0,
            "n_pairs": 16,
            "n_left_out": 0,
            "median_change_pct": 0.4,
            "p05_change_pct": -2.0,
            "p95_change_pct": 2.5,
            "median_change_w": 4.0,
            "p05_change_w": -19.0,
            "p95_change_w": 24.0,
            "p_cheaper": 0.4375,
            "p_dearer": 0.5625,
            "verdict": "undecided",
            "drivers": [],
        },
    ],
    "ranking": [
        {"variant": "9T-104mm", "mean_median_power_change_pct": -4.6, "speeds": 1},
        {"variant": "ptfe-rail", "mean_median_power_change_pct": 0.4, "speeds": 1},
    ],
}
INKED = """(id) => { const c = document.getElementById(id); const d = c.getContext('2d')
  .getImageData(0, 0, c.width, c.height).data; let n = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] < 600) n++; return n; }"""


@pytest.fixture(scope="module")
def page_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The app in this process (uvicorn in a thread; no worker, no 3D viewer): only its pages are needed."""
    import uvicorn
    from telasto.api.app import create_app
    from telasto.config import Settings

    storage: Path = tmp_path_factory.mktemp("robust-page")
    settings = Settings(storage_dir=storage, embedded_worker=False, viewer_enabled=False)
    config = uvicorn.Config(create_app(settings), host="127.0.0.1", port=free_port(), log_level="warning")
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 120
    while not server.started and time.monotonic() < deadline:
        time.sleep(0.2)
    assert server.started, "the page server did not start within 120 s"
    yield f"http://127.0.0.1:{server.config.port}"
    server.should_exit = True
    thread.join(timeout=20)


def _fulfil(body: dict[str, Any]) -> Any:
    return lambda route: route.fulfill(status=200, content_type="application/json", body=json.dumps(body))


def test_the_robust_panel_draws_whiskers_and_tornado_and_saves_png(page_server: str) -> None:
    study = {
        "name": "robust-page",
        "base": {"assembly": "thesis-sled-type1"},
        "speeds_kmh": [25],
        "settings": {"end_time_s": 1.0, "window_s": [0.5, 1.0]},
    }
    created = httpx.post(f"{page_server}/api/studies", json=study, timeout=120)  # queued only: no worker here
    assert created.status_code == 201, created.text
    study_id = created.json()["id"]
    view = {**_full_study_view(study_id), "id": study_id}
    with chromium() as browser:
        page = _new_page(browser)
        page.route(f"**/api/studies/{study_id}", _fulfil(view))
        page.route(f"**/api/studies/{study_id}/robust", _fulfil(ROBUST))
        page.goto(f"{page_server}/studies/{study_id}")
        page.locator("#robust-table tbody tr").nth(1).wait_for()
        assert page.locator("#robust-panel").is_visible()
        assert "-4.6 % [-7.0, -1.2]" in page.locator("#robust-table tbody tr").nth(0).inner_text()
        assert page.locator("#tornado-what").inner_text() == "9T-104mm at 25 km/h"
        assert "12.68 [12.56, 12.69]" in page.locator("#robust-band tbody").inner_text()
        assert page.evaluate(INKED, "robust-whiskers") > 200 and page.evaluate(INKED, "robust-tornado") > 200
        page.locator("#plot-robust-band .uplot canvas").wait_for()  # the baseline band drawn as a plot
        with page.expect_download() as band_download:
            page.locator("#robust-band-png").click()
        band_png = band_download.value.path()
        assert band_png is not None and Path(band_png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        with page.expect_download() as download_info:
            page.locator("#robust-whiskers-png").click()
        path = download_info.value.path()
        assert path is not None and Path(path).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        ARTIFACTS.mkdir(exist_ok=True)
        page.locator("#robust-panel").screenshot(path=str(ARTIFACTS / "e2e_study_robust.png"))


PREDICTION = {
    "id": 77,
    "stage": "running",
    "complete": True,
    "report": {
        "id": 77,
        "assembly": "thesis-sled-type1",
        "revision": 1,
        "samples": 8,
        "seed": 1,
        "end_time_s": 9.0,
        "calibrate_to": {"speed_kmh": 25.0, "torque_nm": 12.673},
        "speeds": [
            {
                "speed_kmh": s,
                "median_torque_nm": m,
                "p05_torque_nm": lo,
                "p95_torque_nm": hi,
                "median_power_w": 1.0,
                "p05_power_w": 1.0,
                "p95_power_w": 1.0,
                "n_used": 8,
                "n_failed": 0,
                "n_unsteady": 0,
                "n_pending": 0,
                "sensitivity": [{"parameter": "fitted track_tension_n (calibration)", "rank_correlation": 0.81}],
            }
            for s, lo, m, hi in (
                (10.0, 9.46, 9.91, 10.51),
                (25.0, 12.56, 12.68, 12.69),
                (50.0, 13.53, 14.70, 15.62),
                (80.0, 15.37, 16.35, 17.65),
            )
        ],
    },
}


STORED = {
    "id": 5,
    "name": "engine-side 40 km/h",
    "description": "",
    "sensor_side": "engine",
    "gear_ratio": 2.9,
    "efficiency": 0.95,
    "n_samples": 3,
    "t_start_s": 6.0,
    "t_end_s": 9.0,
    "created_by": "local",
    "created_at": "2026-12-18T00:00:00Z",
}
STORED_SERIES = {"time_s": [6.0, 7.5, 9.0], "speed_kmh": [39.5, 40.0, 40.5], "sprocket_torque_nm": [14.0, 14.2, 14.4]}


def test_the_prediction_page_draws_the_band_and_the_measured_point(page_server: str) -> None:
    """The band, its table, the calibration point, and a stored measurement picked from the list (its mean
    speed and torque drawn as a second measured point, named under the plot)."""
    # a real (queued, never run) ensemble, so that its page is one the user may read; its report is the fixture
    body = {
        "assembly": "thesis-sled-type1",
        "speeds_kmh": [25],
        "samples": 1,
        "end_time_s": 1.0,
        "window_s": [0.5, 1.0],
    }
    created = httpx.post(f"{page_server}/api/ensembles", json=body, timeout=120)
    assert created.status_code == 202, created.text
    ensemble_id = created.json()["id"]
    with chromium() as browser:
        page = _new_page(browser)
        page.route(f"**/api/ensembles/{ensemble_id}", _fulfil({**PREDICTION, "id": ensemble_id}))
        listed, one = "/api/measurements?limit=200", "/api/measurements/5?series=true"
        page.route(lambda url: url.endswith(listed), _fulfil({"items": [STORED], "total": 1}))
        page.route(lambda url: url.endswith(one), _fulfil({**STORED, "series": STORED_SERIES}))
        page.goto(f"{page_server}/ensembles/{ensemble_id}")
        page.locator("#band-table tbody tr").nth(3).wait_for()
        assert "16.35 [15.37, 17.65]" in page.locator("#band-table tbody tr").nth(3).inner_text()
        assert "re-fitted to 12.673" in page.locator("#ensemble-meta").inner_text()
        page.locator("#plot-band .uplot canvas").wait_for()
        with page.expect_download() as download_info:
            page.locator("#ensemble-png").click()
        path = download_info.value.path()
        assert path is not None and Path(path).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        page.locator("#measurement-select option[value='5']").wait_for(state="attached")
        page.select_option("#measurement-select", "5")
        page.wait_for_function(
            "() => document.getElementById('measurement-note').textContent.includes('N·m')", timeout=10_000
        )
        note = page.locator("#measurement-note").inner_text()
        assert note == "engine-side 40 km/h: 14.20 N·m at 40.0 km/h (mean of 3 samples)", note
        page.screenshot(path=str(ARTIFACTS / "e2e_prediction_band.png"), full_page=True)
        assert page.goto(f"{page_server}/ensembles/not-a-number").status == 404  # type: ignore[union-attr]
