"""Statistics of an ensemble: percentile bands of one answer, and paired differences under common random numbers.

Percentiles are numpy's linear interpolation between order statistics (with 16 samples p05 lies between the
smallest two). A paired comparison judges a variant sample by sample against the baseline run on the SAME
sample (common random numbers): shared uncertainty cancels, and an identical variant differs by exactly zero.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

Verdict = Literal["cheaper", "dearer", "equal", "undecided"]


@dataclass(frozen=True)
class Band:
    """Median and the 5th / 95th percentiles of ``n`` values."""

    median: float
    p05: float
    p95: float
    n: int


def band(values: Sequence[float] | np.ndarray) -> Band:
    """The median and 90 % band of finite values; ValueError when there are none."""
    data = np.asarray(values, dtype=float)
    data = data[np.isfinite(data)]
    if data.size == 0:
        raise ValueError("no finite values to take percentiles of")
    p05, median, p95 = np.percentile(data, [5.0, 50.0, 95.0])
    return Band(median=float(median), p05=float(p05), p95=float(p95), n=int(data.size))


@dataclass(frozen=True)
class PairedChange:
    """Variant minus baseline, per sample: the band of the change and how often the variant costs less."""

    change: Band
    relative: Band | None
    p_cheaper: float
    p_dearer: float
    verdict: Verdict


def paired_change(baseline: Sequence[float] | np.ndarray, variant: Sequence[float] | np.ndarray) -> PairedChange:
    """The change variant - baseline judged on the samples both have (finite in both).

    Verdict: ``cheaper`` / ``dearer`` when the whole 90 % band lies below / above zero, ``equal`` when every
    sample's change is exactly zero, otherwise ``undecided``.
    """
    base = np.asarray(baseline, dtype=float)
    var = np.asarray(variant, dtype=float)
    if base.shape != var.shape:
        raise ValueError(f"paired samples differ in count: {base.shape} vs {var.shape}")
    both = np.isfinite(base) & np.isfinite(var)
    delta = var[both] - base[both]
    change = band(delta)
    nonzero = both & (base != 0)
    relative = band((var[nonzero] - base[nonzero]) / np.abs(base[nonzero])) if nonzero.any() else None
    p_cheaper = float(np.mean(delta < 0))
    p_dearer = float(np.mean(delta > 0))
    return PairedChange(change, relative, p_cheaper, p_dearer, _verdict(delta, change))


def _verdict(delta: np.ndarray, change: Band) -> Verdict:
    if np.all(delta == 0):
        return "equal"
    if change.p95 < 0:
        return "cheaper"
    if change.p05 > 0:
        return "dearer"
    return "undecided"
