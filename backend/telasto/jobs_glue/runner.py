"""The simulation a worker runs: ``telasto.sim.run.simulate`` or, for a full vehicle, ``simulate_vehicle``.

It has the queue's ``Runner`` signature (``telasto_jobs.interface.Runner``): any callable with it can stand in
(``telasto worker --runner package.module:function``).
"""

from __future__ import annotations

from typing import Any

from telasto_jobs.interface import ProgressCallback

from telasto.sim_contract.vehicle_rig import VehicleRig


def simulate_runner(rig: Any, settings: Any, on_progress: ProgressCallback) -> Any:
    """Run ``rig`` (a ``Type1Rig`` or a ``VehicleRig``) with ``settings``; progress goes to ``on_progress``."""
    # Imported here: Exudyn is only needed where jobs actually run, not in the API that submits them.
    from telasto.sim.run import simulate

    if isinstance(rig, VehicleRig):  # type 2/3: the full vehicle (docs/vehicle.md)
        from telasto.sim.vehicle.run import simulate_vehicle

        return simulate_vehicle(rig, settings, on_progress)
    return simulate(rig, settings, on_progress)
