"""The run page's "Vehicle" section without a browser: markup, module, keys (node tests: test_logic_js.py)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from telasto.api.routers import pages
from testkit.app import pages_alone

HERE = Path(__file__).resolve().parent
JS = Path(pages.STATIC_DIR) / "js"
CONTRACTS = Path(__file__).resolve().parents[2] / "docs" / "CONTRACTS.md"


@pytest.fixture
def client(tmp_path: Path) -> TestClient:
    return TestClient(pages_alone(tmp_path))


def test_the_run_page_has_a_hidden_vehicle_section_its_module_fills(client: TestClient) -> None:
    html = client.get("/runs/42").text
    section = re.search(r'<section class="vehicle" id="vehicle"[^>]*>', html)
    assert section is not None and " hidden" in section.group(0)  # shown by the page only for type 2/3
    for part in ('id="vehicle-cards"', 'id="vehicle-plots"', 'id="vehicle-note"', ">Vehicle</h2>"):
        assert part in html
    run_js = (JS / "run.js").read_text(encoding="utf-8")
    assert 'from "./run_vehicle.js"' in run_js and "isVehicleRun(" in run_js
    assert client.get("/static/js/run_vehicle.js").status_code == 200
    assert client.get("/static/js/vehicle_logic.js").status_code == 200


def test_the_plotted_keys_are_series_of_a_vehicle_run() -> None:
    from telasto.sim.vehicle.recorder import KEYS

    logic = (JS / "vehicle_logic.js").read_text(encoding="utf-8")
    plotted = set(re.findall(r'key: "(\w+)"', logic))
    assert len(plotted) >= 9, plotted
    assert plotted <= set(KEYS), plotted - set(KEYS)


def test_the_summary_keys_the_cards_read_are_in_the_contract() -> None:
    logic = (JS / "vehicle_logic.js").read_text(encoding="utf-8")
    read = set(re.findall(r"\bs\.(\w+)", logic)) - {"kind", "mean_speed_kmh", "start_pitch_deg"}
    contract = CONTRACTS.read_text(encoding="utf-8")
    assert len(read) >= 15, read
    assert not [key for key in read if key not in contract], read
