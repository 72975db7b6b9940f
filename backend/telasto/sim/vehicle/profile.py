"""A hard road's height profile, piecewise linear in the side view (x_m, z_m): the contact's and the placement's.

``ops`` is the set of min/max/abs/sign/sqrt/where the same expressions are evaluated with: ``NUMPY_OPS`` on
arrays here, Exudyn's symbolic functions in the compiled road law (``road.py``). Lengths in m.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np

NUMPY_OPS = SimpleNamespace(min=np.minimum, max=np.maximum, abs=np.abs, sign=np.sign, sqrt=np.sqrt, where=np.where)


def profile_height_m(profile: tuple[tuple[float, float], ...], x: Any, ops: Any) -> Any:
    """Height (m) of a piecewise-linear profile [(x_m, z_m), ...] at ``x``, held at its ends (as ``np.interp``)."""
    pts = sorted(profile)
    z: Any = pts[0][1] + 0.0 * x
    for (x0, z0), (x1, z1) in zip(pts, pts[1:], strict=False):
        if x1 > x0:
            z = z + (z1 - z0) / (x1 - x0) * (ops.min(ops.max(x, x0), x1) - x0)
    return z


def profile_slope(profile: tuple[tuple[float, float], ...], x: Any) -> Any:
    """dz/dx of the profile at ``x`` (0 beyond its ends; the left interval's slope at a kink)."""
    pts = sorted(profile)
    slope: Any = 0.0 * x
    for (x0, z0), (x1, z1) in zip(pts, pts[1:], strict=False):
        if x1 > x0:
            slope = slope + (z1 - z0) / (x1 - x0) * ((x > x0) * (x <= x1))
    return slope
