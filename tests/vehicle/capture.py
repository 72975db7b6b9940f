"""Run a full vehicle and keep the built model (its final state) beside the result, for tests that inspect it."""

from __future__ import annotations

from typing import Any

from telasto.sim.vehicle import run
from telasto.sim.vehicle.model import VehicleModel
from telasto.sim_contract.results import SimResult
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import VehicleRig


def simulate_keeping_model(rig: VehicleRig, settings: SimSettings) -> tuple[SimResult, VehicleModel]:
    """``simulate_vehicle`` with the model it builds captured (the module's builder is restored after)."""
    built: dict[str, VehicleModel] = {}
    original = run.build_vehicle

    def build(*args: Any) -> VehicleModel:
        built["model"] = original(*args)
        return built["model"]

    run.build_vehicle = build  # type: ignore[assignment]
    try:
        result = run.simulate_vehicle(rig, settings)
    finally:
        run.build_vehicle = original  # type: ignore[assignment]
    return result, built["model"]
