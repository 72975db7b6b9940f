"""A stand-in for ``telasto.sim.run.simulate`` with the same call contract, fast and deterministic.

It advances simulated time in 0.1 s steps, sleeping ``TELASTO_FAKE_WALL_PER_STEP`` wall seconds per step
(default 0.01) so tests can catch a job mid-run, and calls ``on_progress`` like the real simulation does.
Rig names steer it: ``diverges`` diverges half-way, ``explodes`` raises, ``slow`` takes 0.1 s wall per step.
The progress carries a wavy torque (100 + 10 sin 20t Nm); the result is the test kit's steady run
(``testkit.stand_in.steady_result``: 100 Nm at the commanded speed) up to where the run stopped, with the
poses it streamed.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field, replace
from types import SimpleNamespace
from typing import Any

import numpy as np
from testkit.stand_in import Result, steady_result

N_SEGMENTS = 8
SAMPLE_RATE_HZ = 100.0
POSE_RATE_HZ = 30.0
STEP_S = 0.1
TORQUE_NM = 100.0  # the result's steady torque; the progress waves around it


@dataclass
class FakeProgress:
    sim_time_s: float
    fraction: float
    wall_time_s: float
    samples: dict[str, list[float]] = field(default_factory=dict)
    poses: dict[str, Any] = field(default_factory=dict)


def _series(t0: float, t1: float, speed_kmh: float) -> dict[str, list[float]]:
    times = np.arange(round(t0 * SAMPLE_RATE_HZ), round(t1 * SAMPLE_RATE_HZ)) / SAMPLE_RATE_HZ
    return {
        "time_s": times.tolist(),
        "sprocket_torque_nm": (TORQUE_NM + 10.0 * np.sin(20 * times)).tolist(),
        "sprocket_speed_kmh": (speed_kmh * (1 - np.exp(-times))).tolist(),
        "track_speed_kmh": (speed_kmh * (1 - np.exp(-times))).tolist(),
    }


def _poses(t0: float, t1: float) -> tuple[list[float], list[list[list[float]]]]:
    times = (np.arange(round(t0 * POSE_RATE_HZ), round(t1 * POSE_RATE_HZ)) / POSE_RATE_HZ).tolist()
    frames = [[[0.1 * i + t, 0.0, t] for i in range(N_SEGMENTS)] for t in times]
    return times, frames


def run(rig: Any, settings: Any, on_progress: Any) -> Result:
    """Simulate ``settings.end_time_s`` seconds of a fake track."""
    name = rig.assembly_name
    wall_per_step = 0.1 if name == "slow" else float(os.environ.get("TELASTO_FAKE_WALL_PER_STEP", "0.01"))
    if name == "explodes":
        raise RuntimeError("the fake solver exploded")
    end = float(settings.end_time_s)
    speed = float(settings.speed_kmh or 10.0)
    start_wall, t, status, diverged_at = time.monotonic(), 0.0, "succeeded", None
    while t < end - 1e-9:
        time.sleep(wall_per_step)
        t_next = min(t + STEP_S, end)
        if name == "diverges" and t_next > end / 2:
            status, diverged_at = "diverged", t_next
            break
        pose_times, frames = _poses(t, t_next)
        event = FakeProgress(
            t_next,
            t_next / end,
            time.monotonic() - start_wall,
            _series(t, t_next, speed),
            {"times_s": pose_times, "frames": frames},
        )
        t = t_next
        if on_progress(event) is False:
            status = "cancelled"
            break
    samples = round(t * SAMPLE_RATE_HZ)
    pose_times, frames = _poses(0.0, t)
    result = steady_result(
        getattr(rig, "track_system", rig),  # a full vehicle's sprocket and belt are its track system's
        SimpleNamespace(speed_kmh=speed, end_time_s=t),  # the series end where the run stopped
        TORQUE_NM,
        samples,
        mean_torque_nm=TORQUE_NM if samples else 0.0,
        torque_spread_nm=20.0,
        power_w=1000.0,
        sim_time_s=t,
        wall_time_s=time.monotonic() - start_wall,
        steps=int(t / 1e-4),
        diverged_at_s=diverged_at,
        cause="joint left its path" if diverged_at else None,
    )
    poses = np.asarray(frames).reshape(-1, N_SEGMENTS, 3)
    return replace(result, status=status, pose_times_s=np.asarray(pose_times), poses=poses)
