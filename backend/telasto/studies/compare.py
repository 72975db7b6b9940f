"""Comparison of a study's runs against its baseline (pure: summaries in, table out).

For each variant and speed: mean sprocket torque and power loss with their uncertainty, the change
against the baseline at the same speed in % with its propagated uncertainty, whether that change is larger
than the run-to-run noise, and a ranking. The uncertainty of one run's mean torque is the spread of its
sub-window means: ``torque_spread_nm`` of the job summary, or the sample standard deviation of
``torque_subwindow_means_nm`` when a summary carries them. That is deliberately conservative: it is the
scatter one sees between windows, i.e. between runs.

For q = V/B - 1 with independent uncertainties sV, sB (first-order propagation):
    s_q = |V/B| * sqrt((sV/V)**2 + (sB/B)**2)
A change is significant when |q| > k * s_q (k = 1 by default: larger than the noise).

"""

from __future__ import annotations

import csv
import io
import math
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from telasto.studies.variants import BASELINE

FINISHED_OK = "succeeded"
CSV_COLUMNS = (
    "variant",
    "speed_kmh",
    "state",
    "job_id",
    "mean_torque_nm",
    "torque_sigma_nm",
    "power_w",
    "power_sigma_w",
    "mean_speed_kmh",
    "torque_change_pct",
    "torque_change_sigma_pct",
    "power_change_pct",
    "power_change_sigma_pct",
    "significant",
    "rank_at_speed",
)


@dataclass(frozen=True)
class RunRecord:
    """One job of a study as the comparison sees it."""

    variant: str
    speed_kmh: float
    state: str
    summary: Mapping[str, Any] | None = None
    job_id: str | None = None


@dataclass
class Row:
    variant: str
    speed_kmh: float
    state: str
    job_id: str | None = None
    mean_torque_nm: float | None = None
    torque_sigma_nm: float | None = None
    power_w: float | None = None
    power_sigma_w: float | None = None
    mean_speed_kmh: float | None = None
    torque_change_pct: float | None = None
    torque_change_sigma_pct: float | None = None
    power_change_pct: float | None = None
    power_change_sigma_pct: float | None = None
    significant: bool | None = None
    rank_at_speed: int | None = None
    loss_budget: dict[str, Any] | None = None  # the run's summary ``loss_budget`` (sim/losses.py)
    loss_change_w: dict[str, float] | None = None  # per mechanism, this variant minus the baseline (W)
    steady: bool | None = None  # the run's window verdict (docs/uncertainty.md 4); None: not judged
    unsteady_reasons: list[str] = field(default_factory=list)


@dataclass
class Comparison:
    baseline: str
    speeds_kmh: list[float]
    rows: list[Row] = field(default_factory=list)
    ranking: list[dict[str, Any]] = field(default_factory=list)
    curves: list[dict[str, Any]] = field(default_factory=list)
    significance_k: float = 1.0

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def relative_change(
    value: float, value_sigma: float | None, base: float, base_sigma: float | None
) -> tuple[float, float | None]:
    """(V/B - 1, its first-order uncertainty) as fractions; the uncertainty is None when either is unknown."""
    if base == 0:
        raise ZeroDivisionError("baseline value is zero: no relative change")
    ratio = value / base
    if value_sigma is None or base_sigma is None:
        return ratio - 1.0, None
    # = |V/B| sqrt((sV/V)^2 + (sB/B)^2), written so that V = 0 needs no division by V
    sigma = math.hypot(value_sigma / base, value * base_sigma / base**2)
    return ratio - 1.0, sigma


def is_significant(change: float, sigma: float | None, k: float = 1.0) -> bool | None:
    """True when |change| exceeds k times its uncertainty; None when the uncertainty is unknown."""
    if sigma is None:
        return None
    return abs(change) > k * sigma


def torque_sigma(summary: Mapping[str, Any]) -> float | None:
    """A run's torque uncertainty: the spread of its sub-window means."""
    means = summary.get("torque_subwindow_means_nm")
    if isinstance(means, Sequence) and len(means) >= 2:
        return float(statistics.stdev(float(m) for m in means))
    spread = summary.get("torque_spread_nm")
    return None if spread is None else abs(float(spread))


def _measured_row(record: RunRecord) -> Row:
    row = Row(record.variant, float(record.speed_kmh), record.state, record.job_id)
    summary = record.summary
    if record.state != FINISHED_OK or not summary or summary.get("mean_torque_nm") is None:
        return row
    row.mean_torque_nm = float(summary["mean_torque_nm"])
    row.torque_sigma_nm = torque_sigma(summary)
    if summary.get("power_w") is not None:
        row.power_w = float(summary["power_w"])
        # the speed is controlled, so the power's relative uncertainty is the torque's
        if row.torque_sigma_nm is not None and row.mean_torque_nm:
            row.power_sigma_w = abs(row.power_w * row.torque_sigma_nm / row.mean_torque_nm)
    if summary.get("mean_speed_kmh") is not None:
        row.mean_speed_kmh = float(summary["mean_speed_kmh"])
    budget = summary.get("loss_budget")
    row.loss_budget = dict(budget) if isinstance(budget, Mapping) else None
    steadiness = summary.get("steady")  # flagged, not hidden: the page marks an unsteady window
    if isinstance(steadiness, Mapping):
        row.steady = bool(steadiness.get("steady"))
        row.unsteady_reasons = [str(reason) for reason in steadiness.get("reasons") or []]
    return row


def budget_difference(variant: Mapping[str, Any] | None, base: Mapping[str, Any] | None) -> dict[str, float] | None:
    """Per mechanism of two loss budgets, variant minus base (W), largest change first, with the motor's
    power, the kinetic energy's change and the remainder; None when either run has no budget."""
    if not variant or not base:
        return None
    names = set(variant["mechanisms_w"]) | set(base["mechanisms_w"])
    diff = {n: variant["mechanisms_w"].get(n, 0.0) - base["mechanisms_w"].get(n, 0.0) for n in names}
    for key in ("motor", "stored_change", "remainder"):
        diff[key] = variant[f"{key}_w"] - base[f"{key}_w"]
    return dict(sorted(diff.items(), key=lambda kv: -abs(kv[1])))


def _apply_change(row: Row, base: Row, k: float) -> None:
    if row.mean_torque_nm is None or base.mean_torque_nm is None or base.mean_torque_nm == 0:
        return
    change, sigma = relative_change(row.mean_torque_nm, row.torque_sigma_nm, base.mean_torque_nm, base.torque_sigma_nm)
    row.torque_change_pct = 100.0 * change
    row.torque_change_sigma_pct = None if sigma is None else 100.0 * sigma
    # the baseline against itself is no comparison: neither significant nor not
    row.significant = None if row.variant == base.variant else is_significant(change, sigma, k)
    if row.variant != base.variant:
        row.loss_change_w = budget_difference(row.loss_budget, base.loss_budget)
    if row.power_w is not None and base.power_w:
        p_change, p_sigma = relative_change(row.power_w, row.power_sigma_w, base.power_w, base.power_sigma_w)
        row.power_change_pct = 100.0 * p_change
        row.power_change_sigma_pct = None if p_sigma is None else 100.0 * p_sigma


def _rank_at_speeds(rows: Sequence[Row]) -> None:
    by_speed: dict[float, list[Row]] = {}
    for row in rows:
        if row.mean_torque_nm is not None:
            by_speed.setdefault(row.speed_kmh, []).append(row)
    for group in by_speed.values():
        for rank, row in enumerate(sorted(group, key=lambda r: r.mean_torque_nm or 0.0), start=1):
            row.rank_at_speed = rank


def _ranking(rows: Sequence[Row], variants: Sequence[str], baseline: str) -> list[dict[str, Any]]:
    """Variants by their mean torque change over the speeds they have results for (lower = cheaper)."""
    entries = []
    for name in variants:
        mine = [r for r in rows if r.variant == name and r.torque_change_pct is not None]
        mean_change = statistics.fmean(r.torque_change_pct or 0.0 for r in mine) if mine else None
        entries.append(
            {
                "variant": name,
                "mean_torque_change_pct": mean_change,
                "speeds_compared": len(mine),
                "significant_at": [r.speed_kmh for r in mine if r.significant],
                "is_baseline": name == baseline,
            }
        )
    entries.sort(key=lambda e: (e["mean_torque_change_pct"] is None, e["mean_torque_change_pct"] or 0.0))
    for rank, entry in enumerate(entries, start=1):
        entry["rank"] = rank if entry["mean_torque_change_pct"] is not None else None
    return entries


def _curves(rows: Sequence[Row], variants: Sequence[str]) -> list[dict[str, Any]]:
    """Torque-speed data per variant, sorted by speed, for one overlaid plot."""
    curves = []
    for name in variants:
        mine = sorted(
            (r for r in rows if r.variant == name and r.mean_torque_nm is not None), key=lambda r: r.speed_kmh
        )
        curves.append(
            {
                "variant": name,
                "speed_kmh": [r.speed_kmh for r in mine],
                "mean_torque_nm": [r.mean_torque_nm for r in mine],
                "torque_sigma_nm": [r.torque_sigma_nm for r in mine],
                "power_w": [r.power_w for r in mine],
            }
        )
    return curves


def compare(
    records: Sequence[RunRecord],
    variants: Sequence[str],
    speeds_kmh: Sequence[float],
    baseline: str = BASELINE,
    significance_k: float = 1.0,
) -> Comparison:
    """The comparison table of a study; ``variants`` gives the order (baseline first)."""
    rows = [_measured_row(r) for r in records]
    base_at = {r.speed_kmh: r for r in rows if r.variant == baseline}
    for row in rows:
        base = base_at.get(row.speed_kmh)
        if base is not None:
            _apply_change(row, base, significance_k)
    _rank_at_speeds(rows)
    order = {name: i for i, name in enumerate(variants)}
    rows.sort(key=lambda r: (order.get(r.variant, len(order)), r.speed_kmh))
    return Comparison(
        baseline=baseline,
        speeds_kmh=sorted(float(s) for s in speeds_kmh),
        rows=rows,
        ranking=_ranking(rows, variants, baseline),
        curves=_curves(rows, variants),
        significance_k=significance_k,
    )


def to_csv(comparison: Comparison) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for row in comparison.rows:
        values = asdict(row)
        writer.writerow(["" if values[c] is None else _fmt(values[c]) for c in CSV_COLUMNS])
    return buffer.getvalue()


def _fmt(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def format_table(comparison: Comparison) -> str:
    """A plain-text table for the terminal (the variant column as wide as the longest name)."""
    width = max([len("variant"), *(len(r.variant) for r in comparison.rows)])
    header = (
        f"{'variant':<{width}} {'v km/h':>7} {'state':>10} {'T Nm':>9} {'+-':>6} {'P W':>8} {'dT %':>8} {'+-':>6} sig"
    )
    lines = [header, "-" * len(header)]
    for r in comparison.rows:
        sig = "" if r.significant is None else ("yes" if r.significant else "n.s.")
        lines.append(
            f"{r.variant:<{width}} {r.speed_kmh:>7.1f} {r.state:>10} {_num(r.mean_torque_nm, 9, 3)} "
            f"{_num(r.torque_sigma_nm, 6, 3)} {_num(r.power_w, 8, 1)} {_num(r.torque_change_pct, 8, 2)} "
            f"{_num(r.torque_change_sigma_pct, 6, 2)} {sig}"
        )
    changes = [_loss_change_line(r) for r in comparison.rows if r.loss_change_w]
    if changes:
        lines += ["", "where the power changed (variant - baseline, W; the three largest mechanisms):", *changes]
    return "\n".join(lines)


def _loss_change_line(row: Row, top: int = 3) -> str:
    assert row.loss_change_w is not None
    named = [(n, w) for n, w in row.loss_change_w.items() if n not in ("motor", "stored_change", "remainder")]
    parts = ", ".join(f"{n} {w:+.1f}" for n, w in named[:top])
    return f"  {row.variant} @ {row.speed_kmh:g} km/h: motor {row.loss_change_w['motor']:+.1f} = {parts}, ..."


def _num(value: float | None, width: int, digits: int) -> str:
    return f"{'-':>{width}}" if value is None else f"{value:>{width}.{digits}f}"
