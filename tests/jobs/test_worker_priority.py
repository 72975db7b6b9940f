"""The worker lowers its own CPU priority (``Settings.worker_nice``): batch work yields to the API's pages."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from telasto.config import Settings

from .topology import child_pythonpath

PROBE = "import os; from telasto_jobs.consumer import lower_priority; print(os.nice(0), lower_priority({n}))"


def niceness_after(increment: int) -> tuple[int, int]:
    """(niceness before, after) ``lower_priority(increment)`` in a fresh process (niceness cannot be undone)."""
    env = {**os.environ, "PYTHONPATH": child_pythonpath()}
    out = subprocess.run(
        [sys.executable, "-c", PROBE.format(n=increment)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
        timeout=120,
    ).stdout.split()
    return int(out[0]), int(out[1])


@pytest.mark.skipif(not hasattr(os, "nice"), reason="os.nice is POSIX only")
def test_the_worker_lowers_its_priority_by_the_setting() -> None:
    before, after = niceness_after(Settings().worker_nice)
    assert Settings().worker_nice == 10
    assert after == min(19, before + 10)


@pytest.mark.skipif(not hasattr(os, "nice"), reason="os.nice is POSIX only")
def test_zero_leaves_the_priority_alone() -> None:
    before, after = niceness_after(0)
    assert after == before


def test_the_setting_is_a_niceness() -> None:
    assert Settings(worker_nice=0).worker_nice == 0
    for bad in (-1, 20):
        with pytest.raises(ValueError, match="worker_nice"):
            Settings(worker_nice=bad)
