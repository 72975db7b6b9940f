"""Fixtures for the viewer tests."""

from __future__ import annotations

import numpy as np
import pytest
from telasto.sim_contract.rig import Type1Rig
from viewer_rigs import make_rig, stadium_poses


@pytest.fixture
def rig() -> Type1Rig:
    return make_rig()


@pytest.fixture
def poses() -> np.ndarray:
    return stadium_poses()
