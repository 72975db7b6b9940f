"""Design-library routes for assemblies, plus the resolved simulation rig of an assembly revision."""

from __future__ import annotations

from telasto.api.deps import SessionDep
from telasto.api.schemas_common import RevisionQuery
from telasto.library import service
from telasto.library.routes import design_router, library_errors
from telasto.sim.rig import Type1Rig

router = design_router("assemblies")


@router.get("/{name}/rig", response_model=Type1Rig, summary="The resolved type-1 rig (SI, side view)")
def assembly_rig(session: SessionDep, name: str, revision: RevisionQuery = None) -> Type1Rig:
    with library_errors():
        return service.load_rig(session, name, revision)
