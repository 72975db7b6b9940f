"""How long a full-vehicle run needs to settle after its launch: the measurement behind ``launch_hold_s``.

For each speed the seeded sled (``--assembly``) is launched with the default launch (the motor's initial
step lengthened to the rig's peak acceleration, with the inertia feed-forward; docs/vehicle.md) and held
``--hold`` s. Printed per speed: the launch's end, the 1 s means of the sprocket torque after it, and the
settling time: the first time after the launch's end from which every later 1 s mean stays within 5 % (the
``window_steady`` torque tolerance) of the mean of the last 2 s. Also the default window's summary
(``window_steady`` with its drift and spread). Machine noted; wall times are not the point here.

    .venv/bin/python bench/vehicle_settling.py [--assembly thesis-sled-snow] [--speeds 10,25,50,80] [--hold 6]
"""

from __future__ import annotations

import argparse
import platform

import numpy as np
from bench_sim import cpu_model
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle.drive import TORQUE_TOL, default_timing, launch_duration_s
from telasto.sim.vehicle.recorder import SETTLE_S
from telasto.sim.vehicle.run import simulate_vehicle
from telasto.sim_contract.settings import SimSettings


def settling_s(t: np.ndarray, torque: np.ndarray, start: float, end: float) -> tuple[float | None, list[float]]:
    """(time after ``start`` from which the 1 s torque means stay within 5 % of the last 2 s, the 1 s means)."""
    final = float(np.mean(torque[t >= end - 2.0]))
    edges = np.arange(start, end - 1.0 + 1e-9, 0.5)
    means = [float(np.mean(torque[(t >= a) & (t < a + 1.0)])) for a in edges]
    tol = max(TORQUE_TOL * abs(final), 1.0)
    bad = [i for i, m in enumerate(means) if abs(m - final) > tol]
    settled = 0.0 if not bad else (float(edges[bad[-1]] + 0.5 - start) if bad[-1] + 1 < len(edges) else None)
    return settled, means[::2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--assembly", default="thesis-sled-snow")
    parser.add_argument("--speeds", default="10,25,50,80")
    parser.add_argument("--hold", type=float, default=6.0, help="s held after the launch's end")
    args = parser.parse_args()
    rig = seed_vehicle_rig(args.assembly)
    print(f"machine: {cpu_model()}, {platform.python_implementation()} {platform.python_version()} (shared)")
    print(
        "| speed km/h | launch ends s | settled s after | 1 s torque means Nm | default window s | steady | "
        "torque drift Nm | spread Nm | limit Nm | speed drift km/h | mean torque Nm | status |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for speed in (float(v) for v in args.speeds.split(",")):
        launch_end = SETTLE_S + launch_duration_s(rig, speed)
        end = launch_end + args.hold
        _, window = default_timing(rig, speed, SETTLE_S)
        settings = SimSettings(speed_kmh=speed, end_time_s=max(end, window[1]), window_s=window)
        result = simulate_vehicle(rig, settings)
        s, series = result.summary, result.series
        settled, means = settling_s(series["time_s"], series["sprocket_torque_nm"], launch_end, end)
        print(
            f"| {speed:g} | {launch_end:.2f} | {'-' if settled is None else f'{settled:.1f}'} | "
            f"{' / '.join(f'{m:.1f}' for m in means)} | {window[0]:.2f}-{window[1]:.2f} | {s.get('window_steady')} | "
            f"{s.get('torque_drift_nm', 0):.2f} | {s.get('torque_subwindow_spread_nm', 0):.2f} | "
            f"{s.get('steady_torque_limit_nm', 0):.2f} | {s.get('speed_drift_kmh', 0):.3f} | "
            f"{s['mean_torque_nm']:.2f} | {result.status} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
