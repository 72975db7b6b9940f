"""The queue's resolver over the design library: "assembly NAME, revision R" -> the rig a job stores.

The rig is stored in the job row, so a worker needs neither the design library nor its tables and the run
stays reproducible even after the assembly changes.
"""

from __future__ import annotations

from sqlalchemy.orm import Session
from telasto_jobs.interface import JobInputError, JobNotFoundError, ResolvedRun

import telasto.library.service as service
from telasto.library.errors import LibraryError, NotFoundError


def library_resolver(session: Session, assembly: str, revision: int | None) -> ResolvedRun:
    """Resolve through ``telasto.library.service`` (latest revision when ``revision`` is None)."""
    try:
        row = service.get_revision(session, "assemblies", assembly, revision)
        rig = service.load_rig(session, assembly, row.revision, vehicle=True)  # type 2/3: the full vehicle
    except NotFoundError as exc:
        raise JobNotFoundError(f"assembly {assembly!r}: {exc}") from exc
    except (LibraryError, ValueError) as exc:  # the design cannot be built: the user's input, not a crash
        raise JobInputError("assembly", f"{assembly!r} cannot be simulated: {exc}") from exc
    return ResolvedRun(rig=rig.model_dump(mode="json"), revision=int(row.revision), assembly_hash=row.content_hash)
