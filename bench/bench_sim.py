"""Benchmark of the type-1 simulation: cost per simulated second at 10/25/50/80 km/h and step convergence.

Prints two tables (markdown) for the seeded thesis sled (48 segments) and notes the machine. Wall time is
noisy on a shared machine, so the process CPU time is printed too.

    .venv/bin/python bench/bench_sim.py [--end-time 9] [--speeds 10,25,50,80] [--convergence-speed 25]
        [--laws isotropic,polynomial] [--track-elements compiled,exudyn]
"""

from __future__ import annotations

import argparse
import os
import platform
from pathlib import Path

from telasto.library.to_rig import thesis_type1_rig
from telasto.sim.engine import exudyn_module
from telasto.sim.model import stable_step_s
from telasto.sim.run import simulate
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def bench_rig() -> Type1Rig:
    """The seeded thesis sled at its newest revision (the calibrated one when sim/calibrate.py has run)."""
    rig = thesis_type1_rig()
    tension = rig.tensioner.target_tension_n
    print(f"rig: {rig.assembly_name}, {rig.track.n_segments} segments, track tension {tension:g} N")
    return rig


def window_for(end_time_s: float) -> tuple[float, float]:
    return (6.0, 9.0) if end_time_s >= 9.0 else (end_time_s * 2 / 3, end_time_s)


def speed_table(rig: Type1Rig, speeds: list[float], end_time_s: float, laws: list[str], elements: list[str]) -> None:
    print(f"\n### Cost per simulated second ({end_time_s:g} s runs, window {window_for(end_time_s)})\n")
    print(
        "| track element | connection | speed km/h | status | step s | wall s / sim s | CPU s / sim s | "
        "mean torque Nm | spread Nm | mean speed km/h | max joint distance from wrap path mm | divergence watch |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for element, law, speed in ((e, law, v) for e in elements for law in laws for v in speeds):
        settings = SimSettings(
            speed_kmh=speed,
            end_time_s=end_time_s,
            window_s=window_for(end_time_s),
            connection_law=law,
            track_element=element,
        )
        s = simulate(rig, settings).summary
        sim = max(s["sim_time_s"], 1e-9)
        print(
            f"| {element} | {law} | {speed:g} | {s['status']} | {s['step_s']:.3g} | {s['wall_time_s'] / sim:.2f} | "
            f"{s['cpu_time_s'] / sim:.2f} | {fmt(s['mean_torque_nm'])} | {fmt(s['torque_spread_nm'])} | "
            f"{fmt(s['mean_speed_kmh'])} | {s['max_path_deviation_mm']:.1f} | {s['cause'] or 'ok'} |",
            flush=True,
        )


def convergence_table(rig: Type1Rig, speed: float, end_time_s: float) -> None:
    base = stable_step_s(rig, SimSettings(speed_kmh=speed, end_time_s=end_time_s, window_s=window_for(end_time_s)))
    print(f"\n### Step convergence at {speed:g} km/h ({end_time_s:g} s runs)\n")
    print("| step s | status | mean torque Nm | spread Nm | CPU s / sim s |")
    print("|---|---|---|---|---|")
    torques = []
    for step in (base, base / 2):
        settings = SimSettings(speed_kmh=speed, end_time_s=end_time_s, window_s=window_for(end_time_s), step_s=step)
        s = simulate(rig, settings).summary
        torques.append(s["mean_torque_nm"])
        print(
            f"| {step:.3g} | {s['status']} | {fmt(s['mean_torque_nm'])} | {fmt(s['torque_spread_nm'])} | "
            f"{s['cpu_time_s'] / max(s['sim_time_s'], 1e-9):.2f} |",
            flush=True,
        )
    if None not in torques:
        diff = abs(torques[0] - torques[1]) / abs(torques[1]) * 100
        print(f"\nh vs h/2: {diff:.2f} % difference (target < 2 %)")


def fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--end-time", type=float, default=9.0)
    parser.add_argument("--speeds", default="10,25,50,80")
    parser.add_argument("--convergence-speed", type=float, default=25.0)
    parser.add_argument("--skip-convergence", action="store_true")
    parser.add_argument(
        "--laws", default="isotropic", help="connection formulations to tabulate, e.g. isotropic,polynomial"
    )
    parser.add_argument(
        "--track-elements", default="compiled", help="track element implementations, e.g. compiled,exudyn"
    )
    args = parser.parse_args()
    print(
        f"machine: nproc={os.cpu_count()}, CPU {cpu_model()}, Python {platform.python_version()}, "
        f"Exudyn module {exudyn_module()}, "
        f"load average {os.getloadavg()[0]:.1f} (shared with other work: wall times are noisy)"
    )
    rig = bench_rig()
    speeds = [float(v) for v in args.speeds.split(",")]
    speed_table(rig, speeds, args.end_time, args.laws.split(","), args.track_elements.split(","))
    if not args.skip_convergence:
        convergence_table(rig, args.convergence_speed, args.end_time)


if __name__ == "__main__":
    main()
