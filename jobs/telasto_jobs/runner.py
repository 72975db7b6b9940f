"""What a worker runs: a ``Runner`` injected by telasto (``telasto.jobs_glue.simulate_runner``) or a stand-in.

The protocols below restate the simulation contract (docs/CONTRACTS.md, "sim") as far as the queue needs it;
settings and rigs are built with the contract itself (``telasto.sim_contract``: no solver needed).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any, Protocol

from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import VehicleRig


class ProgressEventLike(Protocol):
    sim_time_s: float
    fraction: float
    wall_time_s: float
    samples: dict[str, list[float]]
    poses: dict[str, Any]


class SimResultLike(Protocol):
    status: str
    summary: dict[str, Any]
    series: dict[str, Any]
    pose_times_s: Any
    poses: Any


ProgressCallback = Callable[[Any], "bool | None"]
Runner = Callable[[Any, Any, ProgressCallback], Any]
SettingsBuilder = Callable[[dict[str, Any]], Any]
RigBuilder = Callable[[dict[str, Any]], Any]


def build_sim_settings(settings: dict[str, Any]) -> Any:
    return SimSettings(**settings)


def build_rig(rig: dict[str, Any]) -> Any:
    return VehicleRig.model_validate(rig) if "track_system" in rig else Type1Rig.model_validate(rig)


def load_callable(spec: str) -> Callable[..., Any]:
    """``package.module:attribute`` -> the callable (``telasto worker --runner``: tests, plugins)."""
    module_name, sep, attribute = spec.partition(":")
    if not sep or not module_name or not attribute:
        raise ValueError(f"runner {spec!r}: expected 'package.module:function'")
    target: Callable[..., Any] | None = getattr(importlib.import_module(module_name), attribute, None)
    if not callable(target):
        raise ValueError(f"runner {spec!r}: {attribute!r} is not a callable of {module_name}")
    return target
