"""The design panel's flow without a browser: pick a subsystem, change a key value, re-wrap, save, run.

The panel is built on a real viser server's GUI (no client needed); the library and jobs APIs are stand-ins
that record what the panel sends.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from typing import Any

import pytest
import viser
from telasto.sim_contract.rig import Type1Rig
from telasto.viewer.design_panel import DesignPanel
from telasto.viewer.hardpoints import ArmLink
from testkit.browser_tools import free_port
from testkit.fake_api import FakeApi
from viewer_rigs import make_rig, stadium_poses


class RecordingSource:
    """The ApiSource calls the panel makes, answered from the stand-in API's specs."""

    def __init__(self, api: FakeApi) -> None:
        self.api = api
        self.puts: list[tuple[str, str, int, dict[str, Any]]] = []
        self.jobs: list[dict[str, Any]] = []

    def item(self, kind: str, name: str, revision: int | None = None) -> dict[str, Any]:
        return {"name": name, "revision": 1, "spec": self.api.specs[(kind, name)]}

    def names(self, kind: str, limit: int = 200) -> list[str]:
        return ["uhmw", "steel"]

    def put_item(self, kind: str, name: str, base_revision: int, spec: dict[str, Any]) -> dict[str, Any]:
        self.puts.append((kind, name, base_revision, spec))
        return {"name": name, "revision": base_revision + 1, "spec": spec}

    def submit_job(self, body: dict[str, Any]) -> dict[str, Any]:
        self.jobs.append(body)
        return {"id": "8"}

    def job(self, job_id: str) -> dict[str, Any]:
        """The submitted run, finished at once (the panel follows it to its end)."""
        summary = {"mean_torque_nm": 9.5, "power_w": 110.0}
        return {
            "id": job_id,
            "revision": 2,
            "state": "succeeded",
            "assembly": "demo",
            "settings": {"speed_kmh": 30.0, "end_time_s": 10.0},
            "summary": summary,
        }

    def recent_jobs(self, limit: int = 30) -> list[dict[str, Any]]:
        previous = {
            "id": 3,
            "revision": 1,
            "state": "succeeded",
            "assembly": "demo",
            "settings": {"speed_kmh": 30.0},
            "summary": {"mean_torque_nm": 10.0, "power_w": 120.0},
        }
        return [previous, self.job("8")]


class RecordingSession:
    """What the panel needs of a client session: the rig shown, a way to show another, open a job."""

    def __init__(self, rig: Type1Rig, source: RecordingSource) -> None:
        self.rig: Type1Rig | None = rig
        self.arms: list[ArmLink] = []
        self.source = source
        self.shown: list[Type1Rig] = []
        self.opened: list[str] = []

    def show_rig(self, rig: Type1Rig, arms: list[ArmLink] | None = None) -> bool:
        self.rig = rig
        self.shown.append(rig)
        return True

    def open_job(self, job_id: str) -> None:
        self.opened.append(job_id)


@pytest.fixture
def gui() -> Iterator[viser.GuiApi]:
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    try:
        yield server.gui
    finally:
        server.stop()


def _panel(gui: viser.GuiApi) -> tuple[DesignPanel, RecordingSession]:
    rig = make_rig(assembly_name="demo")
    source = RecordingSource(FakeApi(rig, stadium_poses()))
    session = RecordingSession(rig, source)
    panel = DesignPanel(gui, session, "demo")  # type: ignore[arg-type]
    panel.load(None)
    return panel, session


def test_changing_sprocket_teeth_rewraps_then_saves_and_runs(gui: viser.GuiApi) -> None:
    panel, session = _panel(gui)
    panel._subsystem.value = "drive_sprocket: sp_demo"
    panel._value_name.value = "teeth"
    assert panel._number.value == 8.0 and panel._number.visible
    panel._number.value = 10.0
    assert session.shown and session.shown[-1].sprocket.teeth == 10
    assert not panel._save.disabled
    panel._speed.value = 30.0
    panel._save_and_run()  # what the "Save and run" button calls
    kind, name, base, spec = session.source.puts[-1]
    assert (kind, name, base) == ("subsystems", "sp_demo", 1)
    assert spec["parameters"]["teeth"]["value"] == 10
    assert session.source.jobs[-1]["assembly"] == "demo" and session.source.jobs[-1]["speed_kmh"] == 30.0
    assert session.opened == ["8"]
    deadline = time.monotonic() + 10  # the panel follows the run in a thread: progress, then the comparison
    while "r1 (run 3)" not in panel._state.content and time.monotonic() < deadline:
        time.sleep(0.05)
    assert "**9.50 N·m**, **110 W** · r1 (run 3): 10.00 N·m, 120 W (-5.0 % torque)" in panel._state.content


def test_moving_a_hardpoint_moves_the_wheel(gui: viser.GuiApi) -> None:
    panel, session = _panel(gui)
    panel._subsystem.value = "rear_suspension: rs_demo"
    panel._value_name.value = "hpl_r_wheel (hardpoint)"
    assert panel._point.visible and panel._point.value == (1431.048, -211.31)
    panel._point.value = (1450.0, -205.0)
    idler = [w for w in session.shown[-1].wheels if w.role == "rear_idler"]
    assert idler[0].center == pytest.approx((1.45, -0.205))
    assert ("subsystems", "rs_demo") in panel._pending.specs


def test_rail_material_is_saved_on_the_template(gui: viser.GuiApi) -> None:
    panel, session = _panel(gui)
    panel._subsystem.value = "rear_suspension: rs_demo"
    panel._value_name.value = "rail_track (material)"
    panel._material.value = "steel"
    assert session.shown[-1].rail.material == "steel"
    panel._save_all()
    kind, name, base, spec = session.source.puts[-1]
    assert (kind, name, base) == ("templates", "rs_t", 1)
    assert spec["contacts"]["rail_track"]["material"] == "steel"
    assert panel._save.disabled


def test_an_assembly_pinning_the_changed_subsystem_is_repinned(gui: viser.GuiApi) -> None:
    rig = make_rig(assembly_name="demo")
    api = FakeApi(rig, stadium_poses())
    assembly = api.specs[("assemblies", "demo")]
    assembly["subsystems"]["drive_sprocket"] = {"name": "sp_demo", "revision": 1}
    session = RecordingSession(rig, RecordingSource(api))
    panel = DesignPanel(gui, session, "demo")  # type: ignore[arg-type]
    panel.load(None)
    panel._subsystem.value = "drive_sprocket: sp_demo"
    panel._value_name.value = "teeth"
    panel._number.value = 9.0
    assert panel._save_all()
    kinds = [(kind, name) for kind, name, _, _ in session.source.puts]
    assert kinds == [("subsystems", "sp_demo"), ("assemblies", "demo")]
    pinned = session.source.puts[-1][3]["subsystems"]["drive_sprocket"]
    assert pinned == {"name": "sp_demo", "revision": 2}
