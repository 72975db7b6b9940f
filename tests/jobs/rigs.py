"""A valid ``Type1Rig`` per known name and a resolver handing it out, for queue tests without the design library."""

from __future__ import annotations

import hashlib
from typing import Any

from telasto.sim_contract.rig import Type1Rig
from telasto_jobs.errors import JobNotFoundError
from telasto_jobs.resolve import ResolvedRun
from testkit.rigs import named

KNOWN_ASSEMBLIES = ("sled", "other", "diverges", "explodes", "slow")


def fake_rig(name: str = "sled") -> Type1Rig:
    """The test kit's rig as assembly ``name`` (the fake runner reads the name only)."""
    return named(name)


def fake_resolver(_session: Any, assembly: str, revision: int | None) -> ResolvedRun:
    """Every known assembly has revisions 1 and 2 (latest); the hash depends on name and revision."""
    if assembly not in KNOWN_ASSEMBLIES or (revision is not None and revision not in (1, 2)):
        raise JobNotFoundError(f"assembly {assembly!r} revision {revision} does not exist")
    number = revision or 2
    rig = fake_rig(assembly)
    digest = hashlib.sha256(f"{assembly}:{number}".encode()).hexdigest()
    return ResolvedRun(rig=rig.model_dump(mode="json"), revision=number, assembly_hash=digest)
