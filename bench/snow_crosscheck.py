"""Type 3 on uniform snow against the analytic track calculation: the towing table of docs/vehicle.md.

Each row is one steady run of the seeded snow sled at 10 km/h with a towing force F, next to
``telasto.terra.performance`` for one flat track of the belt width with the model's track load, contact length
and slip (clipped at 0), and Bekker's compaction resistance at the analytic and at the model's own sinkage.
Runs go in parallel over ``--jobs`` processes (one core each).

    .venv/bin/python bench/snow_crosscheck.py [--tows 0,500,1000,1500,2000] [--end-time 12] [--jobs 2]
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle.run import simulate_vehicle
from telasto.sim_contract.settings import SimSettings
from telasto.terra import relations
from telasto.terra.models import TrackCase
from telasto.terra.performance import track_performance

COLUMNS = (
    "towing N",
    "slip (eq. 7)",
    "flat slip",
    "model DP N",
    "model thrust N",
    "analytic effort at slip N",
    "analytic DP at slip N",
    "track load N",
    "contact m",
    "model max sinkage mm",
    "analytic z0 mm",
    "model R_c N",
    "analytic R_c(z0) N",
    "R_c(model rut) N",
    "belly drag N",
    "pitch deg",
    "vehicle km/h",
)


def run_row(tow_n: float, end_time_s: float) -> list[str]:
    """One towing run and its analytic counterpart, formatted as table cells."""
    settings = SimSettings(speed_kmh=10.0, end_time_s=end_time_s, window_s=(end_time_s - 3.0, end_time_s))
    rig = seed_vehicle_rig("thesis-sled-snow", towing_force_n=tow_n)
    s = simulate_vehicle(rig, settings).summary
    if s["status"] != "succeeded":
        stopped = f"{s['status']} at {s['diverged_at_s']:.2f} s: {s['cause']}"
        return [f"{tow_n:.0f}"] + ["-"] * (len(COLUMNS) - 3) + [stopped, "-"]
    soil, b = rig.terrain.soil, rig.track_system.track.width_m  # type: ignore[union-attr]
    case = TrackCase(
        width_m=b,
        contact_length_m=s["contact_length_mm"] / 1000.0,
        load_n=s["ground_normal_n"],
        slip=min(max(s["slip"] or 0.0, 0.0), 1.0),
        soil=soil,
    )
    ref = track_performance(case)
    rut = float(relations.compaction_resistance_n(s["max_sinkage_mm"] / 1000.0, b, soil.n, soil.kc, soil.kphi))
    values: list[Any] = [
        tow_n,
        s["slip"],
        s["flat_slip"],
        s["drawbar_pull_n"],
        s["ground_thrust_n"],
        ref.tractive_effort_n,
        ref.drawbar_pull_n,
        s["ground_normal_n"],
        case.contact_length_m,
        s["max_sinkage_mm"],
        ref.sinkage_m * 1e3,
        s["ground_resistance_n"],
        ref.compaction_resistance_n,
        rut,
        s["belly_drag_n"],
        s["pitch_deg"],
        s["mean_speed_kmh"],
    ]
    digits = (0, 4, 4, 0, 0, 0, 0, 0, 3, 1, 1, 1, 1, 1, 1, 2, 2)
    return [f"{v:.{d}f}" if isinstance(v, float | int) else str(v) for v, d in zip(values, digits, strict=True)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tows", default="0,500,1000,1500,2000")
    parser.add_argument("--end-time", type=float, default=12.0)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    tows = [float(t) for t in args.tows.split(",")]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(run_row, tows, [args.end_time] * len(tows)))
    print("| " + " | ".join(COLUMNS) + " |")
    print("|" + "---|" * len(COLUMNS))
    for row in rows:
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
