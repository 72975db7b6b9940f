"""Test data for the viewer tests: the test kit's type-1 rig and a synthetic wrapped belt."""

from __future__ import annotations

import numpy as np
from telasto.sim_contract.rig import Type1Rig
from testkit.rigs import thesis_like_rig


def make_rig(**overrides: object) -> Type1Rig:
    """The test kit's thesis-like rig (Attachment 2 hardpoints) with top-level fields replaced, validated."""
    return Type1Rig.model_validate({**thesis_like_rig().model_dump(), **overrides})


def stadium_poses(n: int = 48, length: float = 1.2, radius: float = 0.12) -> np.ndarray:
    """N segment poses (x, z, angle) evenly around a stadium loop, travelling clockwise seen from +y."""
    straight = length
    perimeter = 2 * straight + 2 * np.pi * radius
    poses = []
    for s in np.linspace(0.0, perimeter, n, endpoint=False):
        if s < straight:  # lower run, moving rearward (+x)
            poses.append((s, -radius, 0.0))
        elif s < straight + np.pi * radius:
            a = (s - straight) / radius
            poses.append((straight + radius * np.sin(a), -radius * np.cos(a), a))
        elif s < 2 * straight + np.pi * radius:
            poses.append((straight - (s - straight - np.pi * radius), radius, np.pi))
        else:
            a = (s - 2 * straight - np.pi * radius) / radius
            poses.append((-radius * np.sin(a), radius * np.cos(a), np.pi + a))
    return np.array(poses)
