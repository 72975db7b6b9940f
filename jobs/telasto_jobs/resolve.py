"""What a job stores of its assembly: the resolved rig, the revision and its hash; and who resolves it.

A ``Resolver`` turns "assembly NAME, revision R" into a ``ResolvedRun``. The queue does not know the design
library: telasto injects its resolver (``telasto.jobs_glue.library_resolver``) into ``interface.submit``.
The rig is stored in the job row, so a worker needs neither the design library nor its tables.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from sqlalchemy.orm import Session


@dataclass(frozen=True)
class ResolvedRun:
    rig: dict[str, Any]
    revision: int
    assembly_hash: str


Resolver = Callable[[Session, str, "int | None"], ResolvedRun]
