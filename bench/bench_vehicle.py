"""Benchmark of the full vehicle: cost per simulated second on snow at 10/25/50/80 km/h and on the road at 20.

Prints a markdown table (wall and CPU seconds per simulated second, status and the main outputs) for the
seeded thesis sled, next to the type-1 rig (``--type1-speeds``), and notes the machine. Wall time is noisy
on a shared machine, so the run's CPU time is printed too, whole and split into the part before the
solve (checks, build, loading the compiled kernel: "build CPU s") and the solve per simulated second.
The vehicle runs ramp the target speed at ``--accel`` m/s^2 after the 0.5 s settle and hold it for
``--hold`` s (the thesis controller's 3 s step to 50 km/h asks more thrust than the snow gives and more
belt tension than the Table 1 fit covers: the belt tears, docs/vehicle.md); the type-1 runs use
``--end-time`` with the default step.

    .venv/bin/python bench/bench_vehicle.py [--accel 2] [--hold 3] [--snow-speeds 10,25,50,80]
        [--road-speed 20] [--type1-speeds 25] [--end-time 6]
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from typing import Any

from bench_sim import cpu_model
from telasto.library.to_rig import thesis_type1_rig
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.run import simulate
from telasto.sim.vehicle.run import simulate_vehicle
from telasto.sim_contract.settings import SimSettings


def _fmt(value: Any, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}g}" if isinstance(value, float) else str(value)


def vehicle_settings(speed: float, accel: float, hold: float) -> SimSettings:
    """Settle 0.5 s, ramp at ``accel`` m/s^2, hold ``hold`` s; window: the last two thirds of the hold."""
    end = 0.5 + speed / 3.6 / accel + hold
    return SimSettings(
        speed_schedule=((0.0, 0.0), (end - hold, speed)), end_time_s=end, window_s=(end - 2 * hold / 3, end)
    )


def run_row(label: str, speed: float, args: argparse.Namespace) -> str:
    """One benchmark run as a table row."""
    if label == "type 1":
        settings = SimSettings(
            speed_kmh=speed, end_time_s=args.end_time, window_s=(args.end_time * 2 / 3, args.end_time)
        )
    else:
        settings = vehicle_settings(speed, args.accel, args.hold)
    wall = time.perf_counter()
    if label == "type 1":
        result = simulate(thesis_type1_rig(), settings)
    else:
        result = simulate_vehicle(
            seed_vehicle_rig("thesis-sled-snow" if label == "type 3" else "thesis-sled"), settings
        )
    wall = time.perf_counter() - wall
    s = result.summary
    cpu, build = s["cpu_time_s"], s["build_cpu_s"]
    sim = s["sim_time_s"] or 1e-9
    status = s["status"] if s["status"] == "succeeded" else f"{s['status']} at {s['diverged_at_s']:.2f} s: {s['cause']}"
    return (
        f"| {label} | {speed:g} | {settings.end_time_s:.1f} | {status} | {_fmt(s.get('step_s'))} | {wall / sim:.2f} | "
        f"{cpu / sim:.2f} | {build:.2f} | {(cpu - build) / sim:.2f} | "
        f"{_fmt(s['mean_torque_nm'])} | {_fmt(s['mean_speed_kmh'])} | {_fmt(s.get('slip'))} | "
        f"{_fmt(s.get('max_sinkage_mm'))} | {_fmt(s.get('pitch_deg'))} |"
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--end-time", type=float, default=6.0, help="type-1 runs: simulated time, s")
    p.add_argument("--accel", type=float, default=2.0, help="vehicle runs: speed ramp, m/s^2")
    p.add_argument("--hold", type=float, default=3.0, help="vehicle runs: time at the target speed, s")
    p.add_argument("--snow-speeds", default="10,25,50,80")
    p.add_argument("--road-speed", type=float, default=20.0)
    p.add_argument("--type1-speeds", default="25")
    args = p.parse_args()
    print(f"machine: {cpu_model()}, {os.cpu_count()} cores, {platform.python_version()} (shared with other agents)")
    print(f"\n### Full vehicle, cost per simulated second (ramp {args.accel:g} m/s^2, hold {args.hold:g} s)\n")
    print(
        "| rig | speed km/h | sim s | status | step s | wall s / sim s | CPU s / sim s | build CPU s | "
        "solve CPU s / sim s | mean torque Nm | vehicle km/h | slip | max sinkage mm | pitch deg |"
    )
    print("|---" * 14 + "|")
    rows = [("type 3", float(v)) for v in args.snow_speeds.split(",") if v]
    rows += [("type 2", args.road_speed)] + [("type 1", float(v)) for v in args.type1_speeds.split(",") if v]
    for label, speed in rows:
        print(run_row(label, speed, args), flush=True)


if __name__ == "__main__":
    main()
