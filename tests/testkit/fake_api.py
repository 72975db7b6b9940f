"""A stand-in for the telasto REST API (docs/CONTRACTS.md shapes) for the viewer's own browser tests.

It serves one assembly (the seeded thesis rig when the library has landed) and one finished job whose event
stream carries samples and moving segment poses, so the view can be checked without the other parts.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import uvicorn
from fastapi import FastAPI, HTTPException
from fastapi.responses import StreamingResponse
from sqlalchemy import create_engine
from telasto.api.deps import get_engine
from telasto.api.routers import pages
from telasto.config import Settings
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import VehicleRig
from telasto.viewer import server as viewer_server

from testkit.browser_tools import free_port

HARDPOINTS = {
    "hpl_f_arm_to_frame": (262.13, -204.75, -13.115),
    "hpl_f_armaxle": (553.982, -112.0, -172.575),
    "hpl_r_arm_to_frame": (1020.123, -225.201, -31.001),
    "hpl_r_swing_u": (1263.117, -112.0, -175.645),
    "hpl_r_swing_l": (1239.917, -112.0, -298.74),
    "hpl_r_wheel": (1431.048, -165.999, -211.31),
}


def _hardpoints() -> dict[str, Any]:
    return {
        k: {"x_mm": x, "y_mm": y, "z_mm": z, "source": "thesis Attachment 2"} for k, (x, y, z) in HARDPOINTS.items()
    }


def _item(kind: str, name: str, spec: dict[str, Any], revision: int = 1) -> dict[str, Any]:
    return {
        "name": name,
        "kind": kind,
        "template": spec.get("template"),
        "revision": revision,
        "content_hash": "x",
        "created_at": "2026-12-13T10:00:00Z",
        "created_by": "test",
        "spec": spec,
    }


class FakeApi:
    """The app, its recorded writes, and the job events it streams."""

    def __init__(self, rig: Type1Rig, poses: np.ndarray, frames: int = 60, vehicle: VehicleRun | None = None) -> None:
        self.rig, self.poses, self.frames = rig, poses, frames
        self.vehicle = vehicle  # job VEHICLE_JOB: a full-vehicle run's rig and job events
        self.puts: list[tuple[str, str, dict[str, Any]]] = []
        self.jobs_posted: list[dict[str, Any]] = []
        self.specs = {
            ("assemblies", "demo"): {
                "name": "demo",
                "type": "assembly",
                "template": "tracked_vehicle",
                "subsystems": {"rear_suspension": {"name": "rs_demo"}, "drive_sprocket": {"name": "sp_demo"}},
                "test_rig": {"name": "rig1"},
            },
            ("subsystems", "rs_demo"): {
                "name": "rs_demo",
                "type": "subsystem",
                "template": "rear_suspension",
                "based_on": "rs_t",
                "parameters": {},
                "hardpoints": {},
            },
            ("subsystems", "sp_demo"): {
                "name": "sp_demo",
                "type": "subsystem",
                "template": "drive_sprocket",
                "based_on": "sp_t",
                "parameters": {},
                "hardpoints": {},
            },
            ("templates", "rs_t"): {
                "name": "rs_t",
                "type": "template",
                "template": "rear_suspension",
                "hardpoints": _hardpoints(),
                "parameters": {
                    "r_wheel_radius_mm": {"value": 90.0, "unit": "mm", "source": "t"},
                    "track_tension_n": {"value": 500.0, "unit": "N", "source": "t"},
                },
                "contacts": {"rail_track": {"part_i": "rails", "part_j": "track", "material": "uhmw"}},
            },
            ("templates", "sp_t"): {
                "name": "sp_t",
                "type": "template",
                "template": "drive_sprocket",
                "parameters": {"teeth": {"value": 8, "unit": "-", "integer": True, "min": 3, "source": "t"}},
            },
        }
        self.app = self._build()

    def job(self, job_id: str) -> dict[str, Any]:
        return {
            "id": job_id,
            "state": "succeeded",
            "progress": 1.0,
            "assembly": "demo",
            "revision": 1,
            "settings": {"speed_kmh": 25.0, "end_time_s": 2.0, "window_s": [1.0, 2.0]},
            "summary": {"mean_torque_nm": 42.5, "power_w": 3100.0, "mean_speed_kmh": 24.9},
        }

    def events(self) -> Iterator[dict[str, Any]]:
        """Running, then samples and poses (the belt creeping one pitch per 10 frames), then succeeded."""
        yield {"seq": 1, "kind": "state", "data": {"state": "running", "progress": 0.0}}
        times = np.linspace(0.0, 2.0, self.frames)
        pitch_shift = np.roll(self.poses, 1, axis=0)
        frames = [((1 - f) * self.poses + f * pitch_shift).tolist() for f in (np.arange(self.frames) % 10) / 10]
        yield {
            "seq": 2,
            "kind": "samples",
            "data": {
                "time_s": times.tolist(),
                "sprocket_torque_nm": (40 + 5 * np.sin(times * 9)).tolist(),
                "sprocket_speed_kmh": np.minimum(25, times * 30).tolist(),
                "track_speed_kmh": np.minimum(24.9, times * 29).tolist(),
            },
        }
        yield {"seq": 3, "kind": "poses", "data": {"times_s": times.tolist(), "frames": frames}}
        yield {
            "seq": 4,
            "kind": "state",
            "data": {"state": "succeeded", "progress": 1.0, "summary": self.job("7")["summary"]},
        }

    def _build(self) -> FastAPI:
        app = FastAPI()

        @app.get("/api/assemblies/{name}/rig")
        def rig(name: str) -> dict[str, Any]:
            if self.vehicle and name == VEHICLE_ASSEMBLY:  # as the real API answers a type-2 assembly
                raise HTTPException(422, [{"path": "test_rig", "msg": f"assembly '{name}' uses a type2 rig"}])
            if name != "demo":
                raise HTTPException(404, f"no assembly {name}")
            return self.rig.model_dump(mode="json")

        @app.get("/api/assemblies/{name}/vehicle-rig")
        def vehicle_rig(name: str) -> dict[str, Any]:
            if not self.vehicle or name != VEHICLE_ASSEMBLY:
                raise HTTPException(404, f"no vehicle assembly {name}")
            return self.vehicle.rig.model_dump(mode="json")

        @app.post("/api/jobs", status_code=202)
        def post_job(body: dict[str, Any]) -> dict[str, Any]:
            self.jobs_posted.append(body)
            return self.job("8")

        @app.get("/api/jobs/{job_id}")
        def get_job(job_id: str) -> dict[str, Any]:
            return self.vehicle.job if (self.vehicle and job_id == VEHICLE_JOB) else self.job(job_id)

        @app.get("/api/jobs/{job_id}/rig")
        def job_rig(job_id: str) -> dict[str, Any]:
            if self.vehicle and job_id == VEHICLE_JOB:
                return self.vehicle.rig.model_dump(mode="json")
            return self.rig.model_dump(mode="json")

        @app.get("/api/jobs/{job_id}/events")
        def events(job_id: str, after: int = 0) -> StreamingResponse:
            stream = self.vehicle.events if (self.vehicle and job_id == VEHICLE_JOB) else list(self.events())
            lines = (f"data: {json.dumps(e)}\n\n" for e in stream if e["seq"] > after)
            return StreamingResponse(lines, media_type="text/event-stream")

        # The generic library routes come last: /api/jobs/{id} must not match /api/{kind}/{name}.
        @app.get("/api/{kind}/{name}")
        def item(kind: str, name: str) -> dict[str, Any]:
            if (kind, name) not in self.specs:
                raise HTTPException(404, f"no {kind} {name}")
            return _item(kind, name, self.specs[(kind, name)])

        @app.get("/api/materials")
        def materials() -> dict[str, Any]:
            return {"items": [_item("materials", n, {"name": n}) for n in ("uhmw", "steel")], "total": 2}

        @app.put("/api/{kind}/{name}")
        def put(kind: str, name: str, body: dict[str, Any]) -> dict[str, Any]:
            self.puts.append((kind, name, body))
            return _item(kind, name, body["spec"], revision=body["base_revision"] + 1)

        return app


VEHICLE_JOB = "9"
VEHICLE_ASSEMBLY = "sled"  # a type-2 assembly: /rig answers 422, /vehicle-rig the vehicle run's rig


@dataclass
class VehicleRun:
    """A full-vehicle job as the API shows it: its rig, the public job and its event stream."""

    rig: VehicleRig
    job: dict[str, Any]
    events: list[dict[str, Any]] = field(default_factory=list)


def vehicle_run(rig: VehicleRig, settings: SimSettings) -> VehicleRun:
    """Simulate ``rig`` and turn its progress events into the job events a worker would have written."""
    from telasto.sim.vehicle.run import simulate_vehicle

    events: list[dict[str, Any]] = [{"kind": "state", "data": {"state": "running", "progress": 0.0}}]

    def collect(event: Any) -> None:
        events.append({"kind": "samples", "data": event.samples})
        events.append({"kind": "poses", "data": event.poses})

    result = simulate_vehicle(rig, settings, collect)
    summary = {k: v for k, v in result.summary.items() if isinstance(v, int | float | str | type(None))}
    job = {
        "id": VEHICLE_JOB,
        "state": result.status,
        "progress": 1.0,
        "assembly": rig.assembly_name,
        "revision": 1,
        "settings": settings.model_dump(mode="json"),
        "summary": summary,
    }
    events.append({"kind": "state", "data": {"state": result.status, "progress": 1.0, "summary": summary}})
    for seq, event in enumerate(events, start=1):
        event["seq"] = seq
    return VehicleRun(rig, job, events)


class ServerThread:
    """uvicorn serving an app on a port, in a thread, stopped by ``stop()``."""

    def __init__(self, app: FastAPI, port: int) -> None:
        self.server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning"))
        self.thread = threading.Thread(target=self.server.run, daemon=True)

    def start(self) -> None:
        self.thread.start()
        deadline = time.monotonic() + 10
        while not self.server.started and time.monotonic() < deadline:
            time.sleep(0.05)

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)


@contextmanager
def served(api: FakeApi) -> Iterator[tuple[str, viewer_server.ViewerHandle]]:
    """The stand-in API with the page routes and a real viewer server on free local ports: (base URL, viewer
    handle), both stopped on exit."""
    api.app.include_router(pages.router)
    # The stand-in answers the API itself: the pages' access check must not read whatever database the rest of
    # the suite left at the default storage (an empty in-memory one cannot say, so the page shows its shell).
    api.app.dependency_overrides[get_engine] = lambda: create_engine("sqlite://")
    port = free_port()
    settings = Settings(host="127.0.0.1", port=port, viewer_port=free_port())
    handle = viewer_server.start(settings)
    api.app.state.viewer, api.app.state.settings = handle, settings
    server = ServerThread(api.app, port)
    server.start()
    try:
        yield f"http://127.0.0.1:{port}", handle
    finally:
        server.stop()
        handle.stop()
