"""Stand-ins for the simulation whose answers are known exactly, and running queued jobs in the test process.

A stand-in returns what ``telasto.sim.run.simulate`` returns as far as the queue and the studies read it
(``telasto_jobs.runner.SimResultLike``): constant series at the commanded speed. Torque in Nm, speeds in km/h,
power in W (T omega, omega = v / r with r the sprocket's pitch radius in m).

- ``torque_runner``: T = 10 (r / 0.092) (0.8 + 0.2 mu / 0.15) + 0.05 v: grows with the sprocket, the rail
  friction mu and the speed (the study tests).
- ``linear_runner``: T = 100 b (v / 25) + 0.07 F mu / 0.15, with b the wheel bearing torque (sampled), F the
  static track tension (fitted) and mu the rail friction (sampled). Linear in F, so the one-step interpolation of
  the queue's calibration is exact: at 25 km/h every sample gives the target, and at 10 km/h T = target - 60 b,
  driven by b alone (rank correlation -1). Power T v / r: a larger sprocket costs exactly r0 / r - 1 less power
  in every sample (the ensemble tests).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from sqlalchemy.orm import Session, sessionmaker
from telasto_jobs.worker import WorkerConfig, execute_job

FAST = WorkerConfig(lease_s=5.0, heartbeat_s=0.1, publish_interval_s=0.0)


@dataclass
class Result:
    status: str
    summary: dict[str, Any]
    series: dict[str, Any]
    pose_times_s: Any
    poses: Any


def steady_result(rig: Any, settings: Any, torque_nm: float, samples: int, **summary: Any) -> Result:
    """A succeeded run holding ``torque_nm`` at the commanded speed over ``samples`` times; ``summary`` adds keys."""
    speed_kmh = float(settings.speed_kmh)
    times = np.linspace(0.0, float(settings.end_time_s), samples)
    flat = {"sprocket_torque_nm": torque_nm, "sprocket_speed_kmh": speed_kmh, "track_speed_kmh": speed_kmh}
    series = {"time_s": times, **{key: np.full_like(times, value) for key, value in flat.items()}}
    power_w = torque_nm * speed_kmh / 3.6 / rig.sprocket.pitch_radius_m
    head = {"mean_torque_nm": torque_nm, "mean_speed_kmh": speed_kmh, "power_w": power_w, "cause": None}
    return Result("succeeded", {**head, **summary}, series, np.zeros(1), np.zeros((1, rig.track.n_segments, 3)))


def torque_runner(rig: Any, settings: Any, on_progress: Any) -> Result:
    """Deterministic stand-in for the simulation: torque grows with sprocket radius, friction, speed."""
    del on_progress
    torque = 10.0 * (rig.sprocket.pitch_radius_m / 0.092) * (0.8 + 0.2 * rig.rail.contact.mu_dynamic / 0.15)
    torque += 0.05 * float(settings.speed_kmh)
    return steady_result(
        rig,
        settings,
        torque,
        20,
        torque_spread_nm=0.05,
        sim_time_s=float(settings.end_time_s),
        wall_time_s=0.0,
        steps=1,
        diverged_at_s=None,
    )


def linear_runner(rig: Any, settings: Any, on_progress: Any) -> Result:
    """The stand-in linear in the track tension (module docstring)."""
    del on_progress
    bearing = rig.wheels[0].bearing_torque_nm / rig.wheels[0].count
    torque = 100 * bearing * float(settings.speed_kmh) / 25
    torque += 0.07 * rig.tensioner.target_tension_n * rig.rail.contact.mu_dynamic / 0.15
    return steady_result(rig, settings, torque, 10, steady={"steady": True, "reasons": []})


def run_jobs(sessions: sessionmaker[Session], job_ids: list[int]) -> list[str | None]:
    """Run the given jobs here and now with ``torque_runner`` (what a worker would do)."""
    return [execute_job(job_id, sessions, runner=torque_runner, config=FAST) for job_id in job_ids]
