"""What a ground binds to once the vehicle model is built (``model.VehicleModel`` has it): a leaf, so that the
grounds (``road.py``, ``ground.py``) need not import the model that imports them."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from telasto.sim.vehicle.placement import Placement


class BoundModel(Protocol):
    """The Exudyn system, the node of each named body and of each segment, the segments' reference
    coordinates (world side view, m and rad) and the placement of the nominal geometry on the ground."""

    mbs: Any
    placement: Placement
    segment_nodes: list[Any]
    segment_reference: np.ndarray
    nodes: dict[str, Any]
