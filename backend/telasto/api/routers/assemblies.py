"""Design-library routes for assemblies, plus the resolved simulation rig of an assembly revision."""

from __future__ import annotations

from telasto.api.deps import SessionDep
from telasto.api.schemas_common import RevisionQuery
from telasto.api.schemas_errors import ITEM
from telasto.library import service
from telasto.library.routes import design_router
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.vehicle_rig import VehicleRig

router = design_router("assemblies")


@router.get("/{name}/rig", response_model=Type1Rig, summary="The resolved type-1 rig (SI, side view)",
            responses=ITEM)  # fmt: skip
def assembly_rig(session: SessionDep, name: str, revision: RevisionQuery = None) -> Type1Rig:
    return service.load_rig(session, name, revision)


@router.get(
    "/{name}/vehicle-rig",
    response_model=VehicleRig,
    responses=ITEM,
    summary="The resolved full-vehicle rig of a type-2/-3 assembly (SI, side view, nominal geometry)",
)
def assembly_vehicle_rig(session: SessionDep, name: str, revision: RevisionQuery = None) -> VehicleRig:
    return service.load_vehicle_rig(session, name, revision)
