"""Which uncertain input drives an answer: Spearman rank correlation of each input with the output.

Rank correlation needs no linearity, only monotonicity, and comes from the same samples as the band. Its
square is the share of the output's rank variance a lone input explains; ``share`` normalises those squares
over the inputs (for an additive model with independent inputs it approaches the first-order Sobol indices).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import spearmanr


@dataclass(frozen=True)
class Influence:
    name: str
    rank_correlation: float
    share: float


def rank_influences(names: Sequence[str], inputs: np.ndarray, output: Sequence[float] | np.ndarray) -> list[Influence]:
    """Inputs (n_samples, n_inputs) against the output (n_samples,), strongest first; NaN outputs dropped.

    A constant input or output correlates 0 (nothing to rank).
    """
    y = np.asarray(output, dtype=float)
    keep = np.isfinite(y)
    x, y = np.asarray(inputs, dtype=float)[keep], y[keep]
    rhos = [_spearman(x[:, j], y) for j in range(x.shape[1])] if len(y) >= 3 else [0.0] * len(names)
    total = sum(r * r for r in rhos)
    ranked = [Influence(n, r, (r * r / total) if total > 0 else 0.0) for n, r in zip(names, rhos, strict=True)]
    return sorted(ranked, key=lambda item: -abs(item.rank_correlation))


def _spearman(x: np.ndarray, y: np.ndarray) -> float:
    if np.ptp(x) == 0 or np.ptp(y) == 0:
        return 0.0
    return float(spearmanr(x, y).statistic)
