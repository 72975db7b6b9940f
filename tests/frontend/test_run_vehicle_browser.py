"""The run page of a full-vehicle run in the Debian chromium: the "Vehicle" section's cards and plots.

Two real 3 s runs of the seeded thesis sled (road and fresh snow, ~8 CPU s together) are served as finished
jobs by a stand-in of the jobs API (job, event stream, results CSV written the way the worker stores it), next
to a type-1 job that must keep its page as it was. Screenshots land in test-artifacts/ (run_vehicle_*.png).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fastapi import FastAPI, HTTPException
from fastapi.responses import HTMLResponse, Response, StreamingResponse
from testkit.app import pages_alone
from testkit.browser_tools import VIEWPORT, chromium, free_port, screenshot
from testkit.fake_api import ServerThread

pytestmark = pytest.mark.e2e
WINDOW_S = (2.0, 3.0)
COLOURS = {"blue": (0x2F, 0x6F, 0xDE), "orange": (0xE0, 0x71, 0x2C), "green": (0x2A, 0xA8, 0x76),
           "purple": (0x9B, 0x59, 0xB6)}  # fmt: skip  # plot.js COLORS: the series in order


def _finite(value: Any) -> Any:
    """JSON as the API writes it: no NaN (the page must cope with null)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def _vehicle_job(job_id: int, terrain: str | None) -> dict[str, Any]:
    """A real short vehicle run as the jobs API shows it: public job, events and the results CSV."""
    from telasto.library.to_vehicle import seed_vehicle_rig
    from telasto.sim.vehicle.run import simulate_vehicle
    from telasto.sim_contract.settings import SimSettings
    from telasto_jobs.storage import encode_series, parquet_to_csv

    rig = seed_vehicle_rig("thesis-sled", terrain=terrain)
    settings = SimSettings(speed_kmh=10.0, end_time_s=WINDOW_S[1], window_s=WINDOW_S)
    events: list[dict[str, Any]] = [{"kind": "state", "data": {"state": "running", "progress": 0.0}}]

    def collect(event: Any) -> None:
        events.append({"kind": "samples", "data": event.samples})
        events.append({"kind": "poses", "data": event.poses})

    result = simulate_vehicle(rig, settings, collect)
    summary = {k: v for k, v in result.summary.items() if not isinstance(v, list)}
    events.append({"kind": "state", "data": {"state": result.status, "progress": 1.0, "summary": summary}})
    job = {
        "id": job_id,
        "state": result.status,
        "progress": 1.0,
        "assembly": rig.assembly_name,
        "revision": 1,
        "settings": settings.model_dump(mode="json"),
        "summary": summary,
    }
    csv = parquet_to_csv(encode_series(result.series))
    return {"job": _finite(job), "events": _finite(events), "csv": csv}


def _type1_job(job_id: int) -> dict[str, Any]:
    t = np.linspace(0.0, 3.0, 301)
    samples = {
        "time_s": t.tolist(),
        "sprocket_torque_nm": (40 + 5 * np.sin(9 * t)).tolist(),
        "sprocket_speed_kmh": np.minimum(10, 8 * t).tolist(),
        "track_speed_kmh": np.minimum(10, 7 * t).tolist(),
    }
    summary = {
        "status": "succeeded",
        "mean_torque_nm": 40.2,
        "torque_spread_nm": 1.1,
        "power_w": 1200.0,
        "mean_speed_kmh": 9.9,
        "sim_time_s": 3.0,
        "wall_time_s": 4.0,
    }
    settings = {"speed_kmh": 10.0, "end_time_s": 3.0, "window_s": list(WINDOW_S)}
    job = {
        "id": job_id,
        "state": "succeeded",
        "progress": 1.0,
        "assembly": "thesis-sled-type1",
        "revision": 1,
        "settings": settings,
        "summary": summary,
    }
    events = [
        {"kind": "state", "data": {"state": "running"}},
        {"kind": "samples", "data": samples},
        {"kind": "state", "data": {"state": "succeeded", "progress": 1.0, "summary": summary}},
    ]
    header = ",".join(samples)
    rows = "\n".join(",".join(str(samples[k][i]) for k in samples) for i in range(len(t)))
    return {"job": job, "events": events, "csv": f"{header}\n{rows}\n".encode()}


def _app(jobs: dict[int, dict[str, Any]], storage_dir: Path) -> FastAPI:
    app = FastAPI()

    def find(job_id: int) -> dict[str, Any]:
        if job_id not in jobs:
            raise HTTPException(404, f"no job {job_id}")
        return jobs[job_id]

    @app.get("/viewer/job/{job_id}/", response_class=HTMLResponse)
    def viewer(job_id: int) -> str:
        return "<p>3D view: not served in this test</p>"

    @app.get("/api/jobs/{job_id}")
    def job(job_id: int) -> dict[str, Any]:
        return find(job_id)["job"]  # type: ignore[no-any-return]

    @app.get("/api/jobs/{job_id}/events")
    def events(job_id: int, after: int = 0) -> StreamingResponse:
        stream = [{"seq": seq, **e} for seq, e in enumerate(find(job_id)["events"], start=1)]
        lines = (f"data: {json.dumps(e, allow_nan=False)}\n\n" for e in stream if e["seq"] > after)
        return StreamingResponse(lines, media_type="text/event-stream")

    @app.get("/api/jobs/{job_id}/results.csv")
    def results_csv(job_id: int) -> Response:
        return Response(find(job_id)["csv"], media_type="text/csv")

    return pages_alone(storage_dir, app)  # after the stand-ins: the pages' /viewer/ relay would match first


@pytest.fixture(scope="module")
def base_url(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    jobs = {1: _type1_job(1), 2: _vehicle_job(2, None), 3: _vehicle_job(3, "fresh-snow")}
    running = {**jobs[3]["job"], "id": 4, "state": "running", "progress": 0.5, "summary": None}
    jobs[4] = {"job": running, "events": jobs[3]["events"][:-1], "csv": b""}  # no final state yet
    assert jobs[2]["job"]["summary"]["kind"] == "type2" and jobs[3]["job"]["summary"]["kind"] == "type3"
    port = free_port()
    server = ServerThread(_app(jobs, tmp_path_factory.mktemp("pages")), port)
    server.start()
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.stop()


COUNT_COLOURS = """([root, colours]) => [...document.querySelectorAll(root + " canvas")].map((canvas) => {
  const data = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
  const counts = colours.map(() => 0);
  for (let i = 0; i < data.length; i += 4) {
    colours.forEach(([r, g, b], k) => {
      const distance = Math.abs(data[i] - r) + Math.abs(data[i + 1] - g) + Math.abs(data[i + 2] - b);
      if (data[i + 3] > 200 && distance < 60) counts[k]++;
    });
  }
  return counts;
})"""


def _line_pixels(page: Any, plot: str, n_series: int) -> list[int]:
    """Pixels of each series' colour on the plot's canvas (0: the line was not drawn)."""
    colours = [list(c) for c in list(COLOURS.values())[:n_series]]
    counts = page.evaluate(COUNT_COLOURS, [f'[data-plot="{plot}"]', colours])
    assert len(counts) == 1, f"{plot}: {len(counts)} canvases"
    return counts[0]  # type: ignore[no-any-return]


def _open(browser: Any, url: str) -> tuple[Any, list[str]]:
    """The page once the run has loaded, and the list its script errors are appended to."""
    page = browser.new_page(viewport={**VIEWPORT, "height": 2200})
    page.set_default_timeout(30000)
    errors: list[str] = []
    page.on("pageerror", lambda err: errors.append(str(err)))
    page.goto(url)
    page.locator("#run-state.succeeded").wait_for()
    page.wait_for_function("document.querySelectorAll('#plot-torque canvas').length > 0")
    return page, errors


@pytest.mark.parametrize(
    ("job_id", "plots"),
    [
        (2, {"attitude": 2, "vspeed": 2, "forces": 4}),
        (3, {"attitude": 2, "vspeed": 2, "forces": 4, "sinkage": 2}),
    ],
)
def test_a_vehicle_run_shows_its_cards_and_plots(base_url: str, job_id: int, plots: dict[str, int]) -> None:
    with chromium() as browser:
        page, errors = _open(browser, f"{base_url}/runs/{job_id}")
        vehicle = page.locator("#vehicle")
        vehicle.get_by_text("Drawbar pull").wait_for()
        page.wait_for_function(f"document.querySelectorAll('#vehicle-plots canvas').length >= {len(plots)}")
        page.wait_for_timeout(300)
        screenshot(page, f"run_vehicle_{'snow' if job_id == 3 else 'road'}")
        cards = vehicle.locator("#vehicle-cards").inner_text()
        assert "NaN" not in cards and "undefined" not in cards, cards
        for label in ("Motion resistance", "Drawbar pull", "towing force 0 N", "Slip", "Pitch", "Front travel"):
            assert label in cards, cards
        assert ("Max sinkage" in cards) == (job_id == 3), cards
        shown = page.eval_on_selector_all("#vehicle-plots [data-plot]", "els => els.map((e) => e.dataset.plot)")
        assert shown == list(plots)
        for plot, n_series in plots.items():
            pixels = _line_pixels(page, plot, n_series)
            assert all(n > 40 for n in pixels), f"{plot}: series pixels {pixels}"
        assert errors == []


def test_a_type1_run_page_has_no_vehicle_section(base_url: str) -> None:
    with chromium() as browser:
        page, errors = _open(browser, f"{base_url}/runs/1")
        page.get_by_text("Mean torque").wait_for()
        page.wait_for_timeout(500)
        screenshot(page, "run_vehicle_type1_page")
        assert page.locator("#vehicle").is_hidden()
        assert page.locator("#vehicle-plots canvas").count() == 0
        assert page.locator("#plot-torque canvas").count() == 1
        assert errors == []


def test_a_running_vehicle_run_announces_its_section(base_url: str) -> None:
    with chromium() as browser:
        page = browser.new_page(viewport=VIEWPORT)
        errors: list[str] = []
        page.on("pageerror", lambda err: errors.append(str(err)))
        page.goto(f"{base_url}/runs/4")
        page.get_by_text("The vehicle outputs appear when the run has finished.").wait_for(timeout=30000)
        assert page.locator("#vehicle").is_visible()
        assert page.locator("#vehicle-cards .metric").count() == 0
        assert errors == []
