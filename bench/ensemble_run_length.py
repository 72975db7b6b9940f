"""Evidence for the ensembles' run length (issue 17.7): how short may a from-rest run be and stay honest?

    .venv/bin/python bench/ensemble_run_length.py [--samples 2] [--speeds 10,25,50,80] [--workers 2]

Runs the example's base assembly (thesis-sled-type1) - its nominal values, the first ``--samples`` Latin
hypercube samples of the example's ranged estimates (seed 0, 16 samples) and the same samples with the
9-tooth sprocket and the big rear wheels - once for 9 s from rest at every speed. A run is causal and its step
does not depend on the end time, so a shorter run's series is the first part of the 9 s series: each candidate
(end time, window) is judged on it with the steadiness tests (``uncertainty/steady.py``) and its window torque
is compared with the 9 s run's (window 6-9 s, the thesis' averaging). Prints the machine, a row per rig, speed
and candidate (torque change %, drift / spread / speed %), the worst case per candidate and the CPU time of the
9 s runs with their build share (the CPU time of a shorter run is projected from it: build + steps x length).
"""

from __future__ import annotations

import argparse
import concurrent.futures as futures
import multiprocessing
import os
import platform
import sys
from typing import Any

import numpy as np

REFERENCE = (9.0, (6.0, 9.0))
CANDIDATES = ((6.0, (4.0, 6.0)), (5.0, (3.5, 5.0)), (5.0, (4.0, 5.0)), (4.5, (3.5, 4.5)), (4.0, (3.2, 4.0)))
VARIANTS = {
    "base": {},
    "9T": {"subsystems.sprocket.parameters.teeth": 9.0},
    "big-rear": {
        "subsystems.rear_suspension.parameters.r_wheel_radius_mm": 95.0,
        "subsystems.rear_suspension.parameters.armwheel_radius_mm": 75.0,
    },
}


def _rigs(samples: int) -> list[tuple[str, Any]]:
    from telasto.cli.predict_cmds import resolve_design
    from telasto.library.to_rig import rig_from_resolved
    from telasto.uncertainty.ranges import apply_values, ensemble_dimensions
    from telasto.uncertainty.sampling import latin_hypercube

    source, resolved = resolve_design("thesis-sled-type1", None)
    dims = ensemble_dimensions(source, resolved, rig_from_resolved)
    matrix = latin_hypercube(dims, 16, 0)
    rigs = [("nominal", rig_from_resolved(resolved))]
    for index in range(samples):
        values = {d.name: float(matrix[index, j]) for j, d in enumerate(dims)}
        for name, change in VARIANTS.items():
            rigs.append((f"s{index}-{name}", rig_from_resolved(apply_values(resolved, {**values, **change}))))
    return rigs


def _simulate(job: tuple[str, Any, float]) -> dict[str, Any]:
    """One 9 s run from rest; each candidate judged on the first part of its series."""
    from telasto.sim.run import simulate
    from telasto.sim_contract.settings import SimSettings
    from telasto.uncertainty.steady import window_steadiness

    name, rig, speed = job
    end, window = REFERENCE
    result = simulate(rig, SimSettings(speed_kmh=speed, end_time_s=end, window_s=window))
    t = np.asarray(result.series["time_s"], dtype=float)
    torque = np.asarray(result.series["sprocket_torque_nm"], dtype=float)

    def judged(window_s: tuple[float, float]) -> dict[str, Any]:
        inside = (t >= window_s[0]) & (t <= window_s[1])
        verdict = window_steadiness(result.series, window_s, speed).as_dict()
        return {"torque_nm": float(np.mean(torque[inside])), **verdict}

    return {
        "rig": name,
        "speed_kmh": speed,
        "status": result.status,
        "cpu_s": result.summary["cpu_time_s"],
        "build_cpu_s": result.summary["build_cpu_s"],
        "reference": judged(window),
        "candidates": {c: judged(c[1]) for c in CANDIDATES},
    }


def _table(rows: list[dict[str, Any]]) -> None:
    heads = "  ".join(f"{e:g}s[{w[0]:g},{w[1]:g}] dT% d/s/v%" for e, w in CANDIDATES)
    print(f"{'rig':<12} {'km/h':>5} {'T9 Nm':>8}  " + heads)
    worst: dict[Any, list[float]] = {c: [0.0, 0.0, 0.0, 0.0] for c in CANDIDATES}
    unsteady: dict[Any, int] = {c: 0 for c in CANDIDATES}
    for row in rows:
        ref = row["reference"]
        cells = []
        for c in CANDIDATES:
            v = row["candidates"][c]
            change = 100 * (v["torque_nm"] / ref["torque_nm"] - 1)
            figures = (
                abs(change),
                100 * v["drift_fraction"],
                100 * v["spread_fraction"],
                100 * v["speed_error_fraction"],
            )
            worst[c] = [max(a, b) for a, b in zip(worst[c], figures, strict=True)]
            unsteady[c] += 0 if v["steady"] else 1
            flag = "" if v["steady"] else "!"
            cells.append(f"{change:+6.2f} {figures[1]:4.1f}/{figures[2]:4.1f}/{figures[3]:4.1f}{flag:1}")
        head = f"{row['rig']:<12} {row['speed_kmh']:>5g} {ref['torque_nm']:8.3f}  "
        print(head + "  ".join(f"{x:>22}" for x in cells))
    print("worst |dT| % / drift % / spread % / speed %, unsteady runs (of", len(rows), ")")
    for c in CANDIDATES:
        print(f"  {c[0]:g} s, window {c[1]}: " + " / ".join(f"{x:.2f}" for x in worst[c]) + f", {unsteady[c]}")
    _paired(rows)
    ref_unsteady = sum(0 if r["reference"]["steady"] else 1 for r in rows)
    print(f"  9 s, window (6, 9) (reference): unsteady {ref_unsteady}")


def _paired(rows: list[dict[str, Any]]) -> None:
    """The paired change variant / base - 1 (%) per candidate against the 9 s runs': the worst difference."""
    by_key = {(r["rig"], r["speed_kmh"]): r for r in rows}
    worst = {c: 0.0 for c in CANDIDATES}
    for (name, speed), row in by_key.items():
        sample, _, variant = name.partition("-")
        base = by_key.get((f"{sample}-base", speed))
        if variant in ("", "base") or base is None:
            continue
        long_change = row["reference"]["torque_nm"] / base["reference"]["torque_nm"] - 1
        for c in CANDIDATES:
            short = row["candidates"][c]["torque_nm"] / base["candidates"][c]["torque_nm"] - 1
            worst[c] = max(worst[c], 100 * abs(short - long_change))
    print("worst difference of the paired torque change variant/base (percentage points) against the 9 s runs")
    for c in CANDIDATES:
        print(f"  {c[0]:g} s, window {c[1]}: {worst[c]:.2f}")


def _warm(job: tuple[str, Any, Any, float, float, float]) -> dict[str, Any]:
    """A variant's nominal run (9 s from rest) gives the state; the sample runs 9 s from rest and warm from it."""
    from telasto.sim.run import simulate, simulate_warm
    from telasto.sim_contract.settings import SimSettings

    name, nominal_rig, rig, speed, settle_s, average_s = job
    end, window = REFERENCE
    settings = SimSettings(speed_kmh=speed, end_time_s=end, window_s=window)
    nominal = simulate(nominal_rig, settings)
    cold = simulate(rig, settings)
    warm = simulate_warm(rig, settings, nominal.end_state, settle_s, average_s)
    return {"rig": name, "speed_kmh": speed, "cold": cold.summary, "warm": warm.summary}


def warm_main(args: argparse.Namespace, speeds: list[float]) -> int:
    """--warm SETTLE:AVERAGE: each sample warm from its variant's nominal state against its own 9 s run."""
    from telasto.cli.predict_cmds import resolve_design
    from telasto.library.to_rig import rig_from_resolved
    from telasto.uncertainty.ranges import apply_values

    settle_s, average_s = (float(v) for v in args.warm.split(":"))
    _, resolved = resolve_design("thesis-sled-type1", None)
    nominal = {name: rig_from_resolved(apply_values(resolved, change)) for name, change in VARIANTS.items()}
    jobs = [
        (name, nominal[name.partition("-")[2]], rig, speed, settle_s, average_s)
        for name, rig in _rigs(args.samples)[1:]
        for speed in speeds
    ]
    print(f"machine {platform.node()} {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()}")
    context = multiprocessing.get_context("spawn")
    with futures.ProcessPoolExecutor(max_workers=args.workers, mp_context=context) as pool:
        rows = list(pool.map(_warm, jobs))
    print(f"load after {os.getloadavg()}; warm: {settle_s:g} s settling + {average_s:g} s averaging")
    heads = f"{'T 9s Nm':>8} {'T warm':>8} {'dT %':>6}  drift/spread/speed %  steady  CPU 9s/warm s"
    print(f"{'rig':<12} {'km/h':>5} " + heads)
    worst, unsteady = 0.0, 0
    for r in rows:
        cold, warm = r["cold"], r["warm"]
        change = 100 * (warm["mean_torque_nm"] / cold["mean_torque_nm"] - 1)
        st = warm["steady"]
        worst, unsteady = max(worst, abs(change)), unsteady + (0 if st["steady"] else 1)
        figures = "/".join(f"{100 * st[k]:.1f}" for k in ("drift_fraction", "spread_fraction", "speed_error_fraction"))
        print(
            f"{r['rig']:<12} {r['speed_kmh']:>5g} {cold['mean_torque_nm']:8.3f} {warm['mean_torque_nm']:8.3f} "
            f"{change:+6.2f}  {figures:>20}  {st['steady']!s:>6}  {cold['cpu_time_s']:.2f}/{warm['cpu_time_s']:.2f}"
            f"{' REFUSED ' + warm['warm_start_refused'] if warm.get('warm_start_refused') else ''}"
        )
    cpu = [(r["cold"]["cpu_time_s"], r["warm"]["cpu_time_s"]) for r in rows]
    print(
        f"worst |dT| {worst:.2f} %, unsteady warm windows {unsteady} of {len(rows)}; "
        f"CPU mean 9 s {np.mean([c for c, _ in cpu]):.2f} s, warm {np.mean([w for _, w in cpu]):.2f} s"
    )
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=2)
    parser.add_argument("--speeds", default="10,25,50,80")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--warm", default=None, help="SETTLE:AVERAGE (s): judge warm starts instead")
    args = parser.parse_args()
    speeds = [float(v) for v in args.speeds.split(",")]
    if args.warm:
        return warm_main(args, speeds)
    jobs = [(name, rig, speed) for name, rig in _rigs(args.samples) for speed in speeds]
    print(f"machine {platform.node()} {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()}")
    context = multiprocessing.get_context("spawn")
    with futures.ProcessPoolExecutor(max_workers=args.workers, mp_context=context) as pool:
        rows = list(pool.map(_simulate, jobs))
    print(f"load after {os.getloadavg()}")
    _table([r for r in rows if r["status"] == "succeeded"])
    cpu = np.array([r["cpu_s"] for r in rows])
    build = np.array([r["build_cpu_s"] for r in rows])
    failed = sum(r["status"] != "succeeded" for r in rows)
    print(f"9 s runs: CPU mean {cpu.mean():.2f} s, of it build {build.mean():.2f} s; failed {failed}")
    for end, _ in CANDIDATES:
        print(f"  projected CPU of a {end:g} s run: {build.mean() + (cpu.mean() - build.mean()) * end / 9:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
