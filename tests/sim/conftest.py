"""Fixtures of the simulation tests; the rig builders live in ``sim_rigs`` (importable by the tests)."""

from __future__ import annotations

import pytest
from sim_rigs import thesis_like_rig
from telasto.sim_contract.rig import Type1Rig


@pytest.fixture
def rig() -> Type1Rig:
    return thesis_like_rig()
