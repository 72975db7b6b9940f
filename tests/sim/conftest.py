"""Fixtures of the simulation tests; the rig factory is the test kit's (``testkit.rigs``)."""

from __future__ import annotations

import pytest
from telasto.sim_contract.rig import Type1Rig
from testkit.rigs import thesis_like_rig


@pytest.fixture
def rig() -> Type1Rig:
    return thesis_like_rig()
