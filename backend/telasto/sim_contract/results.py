"""What a simulation reports: progress events while it runs and the result at its end (docs/CONTRACTS.md).

Shared by the type-1 run (``telasto.sim.run``), the full vehicle (``telasto.sim.vehicle.run``), the queue's
worker and the viewer, none of which needs the solver to read them. Times in s, torque in Nm, speeds in km/h,
poses ``(x_m, z_m, angle_rad)`` in the telasto side view (``telasto.frames``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

Status = Literal["succeeded", "diverged", "cancelled"]


@dataclass
class ProgressEvent:
    """About every ``progress_interval_s`` simulated: the time reached, the new samples and poses since the last."""

    sim_time_s: float
    fraction: float
    wall_time_s: float
    samples: dict[str, list[float]]
    poses: dict[str, list[Any]]


@dataclass
class SimResult:
    """A finished run: status, window summary, sampled series and the decimated poses (N segments per frame)."""

    status: Status
    summary: dict[str, Any]
    series: dict[str, np.ndarray]
    pose_times_s: np.ndarray
    poses: np.ndarray
    holder_names: list[str] = field(default_factory=list)
    # full vehicle only (type 1: empty): poses (M, B, 3) of the named bodies at pose_times_s
    body_names: list[str] = field(default_factory=list)
    body_poses: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3)))
    # type 1: the state at the end of the run, for warm starts (sim/warm_start.py); None after a divergence
    end_state: WarmState | None = None


@dataclass(frozen=True)
class WarmState:
    """A finished run's end: time (s), target speed (km/h), topology key and the state arrays."""

    time_s: float
    speed_kmh: float
    topology: str
    system_state: list[list[float]]
    reference: list[float]  # the ODE2 reference coordinates the state's displacements are relative to
    memory: list[Any] | None
    clock: list[float] | None
    controller_integral_rad: float
    controller_torque_nm: float


# returning False cancels the run (status ``cancelled``)
ProgressCallback = Callable[[ProgressEvent], "bool | None"]
