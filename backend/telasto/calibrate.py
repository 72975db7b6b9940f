"""Calibration of an unknown the thesis leaves open to the ONE measured type-1 point (docs/validation.md).

The measured point: type 1, 25 km/h, 12.673 Nm mean sprocket torque over 6-9 s (thesis 7.5.1,
validation-points.csv). The fitted parameter: the static track tension set by the tensioner
(``track_tension_n`` of the rear-suspension subsystem): the thesis gives no value and the library's 1000 N
is an order-of-magnitude estimate. Friction and impact losses scale with it, so it is the strongest unknown;
the rail clip friction alone cannot reach the measured torque (without any rail friction the model still needs
3.4x the measured torque, see docs/validation.md). Nothing else is tuned; other speeds are predictions.

It lives beside the library, not in ``telasto.sim``: it resolves the seeded sled through the library and drives
the solver with it (the simulation never imports the library). Run: ``python -m telasto.calibrate [--end-time 9]
[--out DIR]``.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import sys
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import yaml

from telasto.library.to_rig import thesis_type1_rig
from telasto.sim.run import simulate
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings

TARGET_TORQUE_NM = 12.673  # thesis 7.5.1: measured, type 1, 25 km/h (sprocket torque by eq. 23)
TARGET_SPEED_KMH = 25.0
TARGET_WINDOW_S = (6.0, 9.0)
# The measured sprocket torque is T_R = R_G T_A eta with an assumed gearbox efficiency eta = 0.95 (thesis 7.5.1);
# a chain + gearbox of this kind runs at 0.93-0.97, so the target is known to about +-2.1 % (docs/uncertainty.md).
TARGET_RELATIVE_UNCERTAINTY = 0.02 / 0.95
PARAMETER = "subsystems.thesis-sled-rear-suspension.parameters.track_tension_n"
MIN_TENSION_N = 5.0
CALIBRATED_DIR = Path(__file__).resolve().parent / "library" / "seed" / "calibrated"
SEED_SUBSYSTEMS = Path(__file__).resolve().parent / "library" / "seed" / "subsystems"


@dataclass
class FitRecord:
    parameter: str
    value: float
    target_torque_nm: float
    achieved_torque_nm: float
    speed_kmh: float
    window_s: tuple[float, float]
    end_time_s: float
    date: str
    command: str
    evaluations: list[tuple[float, float]] = field(default_factory=list)
    connection_law: str = SimSettings.model_fields["connection_law"].default  # the formulation fitted with


def with_track_tension(rig: Type1Rig, tension_n: float) -> Type1Rig:
    """The rig with the tensioner's static target tension set (N)."""
    return rig.model_copy(update={"tensioner": rig.tensioner.model_copy(update={"target_tension_n": tension_n})})


def torque_at(
    rig: Type1Rig,
    tension_n: float,
    end_time_s: float,
    window_s: tuple[float, float],
    speed_kmh: float = TARGET_SPEED_KMH,
) -> float:
    """Mean sprocket torque (Nm) over the window at the speed with the given static track tension."""
    settings = SimSettings(speed_kmh=speed_kmh, end_time_s=end_time_s, window_s=window_s)
    result = simulate(with_track_tension(rig, tension_n), settings)
    torque = result.summary["mean_torque_nm"]
    if result.status != "succeeded" or torque is None:
        raise RuntimeError(f"calibration run at {tension_n:.1f} N {result.status}: {result.summary['cause']}")
    return float(torque)


def fit_track_tension(
    rig: Type1Rig,
    end_time_s: float = 9.0,
    window_s: tuple[float, float] = TARGET_WINDOW_S,
    tolerance_nm: float = 0.15,
    max_evaluations: int = 5,
    evaluate: Callable[[float], float] | None = None,
    start: tuple[float, float] | None = None,
    target_nm: float = TARGET_TORQUE_NM,
) -> tuple[float, list[tuple[float, float]]]:
    """Secant search (torque is near linear in the tension) from the rig's value; returns tension, trace.

    ``target_nm``: the measured torque to reach (default the thesis point; ensembles pass ``--calibrate-to``).
    """
    f = evaluate or (lambda tension: torque_at(rig, tension, end_time_s, window_s))
    x0 = rig.tensioner.target_tension_n if start is None else start[0]
    trace = [(x0, f(x0))]
    guess = max(x0 * (0.5 if trace[0][1] > target_nm else 1.5), MIN_TENSION_N)
    x1 = guess if start is None else start[1]
    trace.append((x1, f(x1)))
    while abs(trace[-1][1] - target_nm) > tolerance_nm and len(trace) < max_evaluations:
        (xa, ta), (xb, tb) = trace[-2], trace[-1]
        slope = (tb - ta) / (xb - xa) if xb != xa else 0.0
        if slope <= 0:
            raise RuntimeError(f"torque does not rise with the track tension: {trace}")
        trace.append((max(xb + (target_nm - tb) / slope, MIN_TENSION_N), 0.0))
        trace[-1] = (trace[-1][0], f(trace[-1][0]))
    best = min(trace, key=lambda p: abs(p[1] - target_nm))
    return best[0], trace


def calibrated_subsystem_spec(record: FitRecord, base: dict[str, object]) -> dict[str, object]:
    """The rear-suspension subsystem revision with the fitted tension and the fit record in its estimate."""
    spec = dict(base)
    note = (
        f"FITTED {record.date}: the type-1 rig at {record.speed_kmh:g} km/h needs {record.target_torque_nm} "
        f"Nm (measured, thesis 7.5.1); achieved {record.achieved_torque_nm:.3f} Nm, mean "
        f"{record.window_s[0]:g}-{record.window_s[1]:g} s; command: {record.command}"
    )
    parameters = dict(spec.get("parameters") or {})  # type: ignore[call-overload]
    parameters["track_tension_n"] = {"value": round(record.value, 1), "estimate": note}
    span = fitted_tension_range(record)
    if span is not None:
        parameters["track_tension_n"]["range"] = span
    spec["parameters"] = parameters
    spec["description"] = f"{spec.get('description', '')} Track tension calibrated to the measured type-1 point."
    return spec


def fitted_tension_range(record: FitRecord) -> dict[str, object] | None:
    """The fitted tension's span (N) from the target torque's uncertainty and the fit's slope dT/dF.

    ``None`` when the trace has fewer than two distinct points (no slope to carry the uncertainty).
    """
    points = sorted(set(record.evaluations))
    if len(points) < 2 or points[-1][0] == points[0][0]:
        return None
    slope = (points[-1][1] - points[0][1]) / (points[-1][0] - points[0][0])
    if slope <= 0:
        return None
    half_width_n = record.target_torque_nm * TARGET_RELATIVE_UNCERTAINTY / slope
    low = max(round(record.value - half_width_n, 1), MIN_TENSION_N)
    reason = (
        f"the measured torque is known to +-{100 * TARGET_RELATIVE_UNCERTAINTY:.1f} % (gearbox efficiency "
        f"0.93-0.97 instead of 0.95, thesis 7.5.1) and the fit's slope is {slope:.4f} Nm/N"
    )
    return {"low": low, "high": round(record.value + half_width_n, 1), "reason": reason}


def record_dict(record: FitRecord) -> dict[str, object]:
    """The fit record as plain YAML-safe data (tuples become lists)."""
    data = asdict(record)
    data["window_s"] = list(record.window_s)
    data["evaluations"] = [{"track_tension_n": x, "mean_torque_nm": t} for x, t in record.evaluations]
    return data


def write_calibration(record: FitRecord, out_dir: Path) -> Path:
    """Write the calibrated subsystem YAML (the library loads it as the newest revision) and the fit record.

    The fit record goes into the YAML as a comment (the seed loader parses every ``*.yaml`` there as a spec)
    and, machine-readable, into ``fit-record.json`` beside it.
    """
    base = yaml.safe_load((SEED_SUBSYSTEMS / "thesis-sled-rear-suspension.yaml").read_text())
    out_dir.mkdir(parents=True, exist_ok=True)
    spec_path = out_dir / "thesis-sled-rear-suspension.yaml"
    record_yaml = yaml.safe_dump(record_dict(record), sort_keys=False)
    header = "# Calibrated revision (telasto.calibrate): fitted to the ONE measured type-1 point.\n"
    header += "# Fit record:\n"
    header += "".join(f"#   {line}\n" for line in record_yaml.splitlines())
    spec_path.write_text(header + yaml.safe_dump(calibrated_subsystem_spec(record, base), sort_keys=False))
    (out_dir / "fit-record.json").write_text(json.dumps(record_dict(record), indent=2) + "\n")
    return spec_path


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m telasto.calibrate", description=__doc__)
    parser.add_argument("--end-time", type=float, default=9.0)
    parser.add_argument("--out", type=Path, default=CALIBRATED_DIR)
    parser.add_argument("--start", default=None, help="two starting tensions A,B in N (default: the rig's, half)")
    args = parser.parse_args(argv)
    rig = thesis_type1_rig()
    window = TARGET_WINDOW_S if args.end_time >= 9.0 else (args.end_time * 2 / 3, args.end_time)
    start = tuple(float(v) for v in args.start.split(",")) if args.start else None
    tension, trace = fit_track_tension(rig, args.end_time, window, start=start)  # type: ignore[arg-type]
    record = FitRecord(
        parameter=PARAMETER,
        value=tension,
        target_torque_nm=TARGET_TORQUE_NM,
        achieved_torque_nm=next(t for x, t in trace if x == tension),
        speed_kmh=TARGET_SPEED_KMH,
        window_s=window,
        end_time_s=args.end_time,
        date=dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        command="python -m telasto.calibrate " + " ".join(argv or sys.argv[1:]),
        evaluations=trace,
    )
    path = write_calibration(record, args.out)
    print(yaml.safe_dump(record_dict(record), sort_keys=False))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
