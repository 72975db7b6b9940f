"""Warm starts of the type-1 rig (issue 17.7): a run that continues from a stored steady state instead of rest.

A ``WarmState`` is the end of a finished run: the Exudyn system state (every node's coordinates and
velocities, the data coordinates), the compiled track element's joint memory and clock, the velocity
controller's integral and torque, the time (s) and the target speed (km/h). A warm run builds its own rig
(the sample's values), loads that state and continues the clock from the stored time, so the ramp is not
repeated: it settles for a short time and averages. The state only means something for the same topology
(the same nodes, objects and coordinate counts, the same element memory shape) and the same target speed;
anything else is refused (``WarmStartError``), and ``run.simulate_warm`` then runs from rest instead, noted.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from telasto.sim.chain_kernel import CLOCK_STATE
from telasto.sim.engine import exu
from telasto.sim.model import BuiltModel
from telasto.sim_contract.results import WarmState
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings


class WarmStartError(ValueError):
    """The stored state does not fit the rig or the speed (the message says which)."""


def topology_key(built: BuiltModel) -> str:
    """A hash of what a state's numbers refer to: node and object types in order, coordinate counts, the
    element memory's shape (a rig with other values but the same structure has the same key)."""
    mbs = built.mbs
    data = mbs.systemData
    nodes = [mbs.GetNode(i)["nodeType"] for i in range(data.NumberOfNodes())]
    objects = [mbs.GetObject(i)["objectType"] for i in range(data.NumberOfObjects())]
    state = data.GetSystemState()
    memory = getattr(built.general_contact, "memory", None)
    shape = None if memory is None else list(np.shape(memory))
    payload = json.dumps([nodes, objects, [len(part) for part in state], shape, built.rig.track.n_segments])
    return hashlib.sha256(payload.encode()).hexdigest()[:16]


def capture(built: BuiltModel, controller: Any, time_s: float, speed_kmh: float) -> WarmState:
    """The state at the end of a run (call after the solve) as plain lists."""
    element = built.general_contact
    memory = getattr(element, "memory", None)
    clock = getattr(element, "clock", None)
    return WarmState(
        time_s=float(time_s),
        speed_kmh=float(speed_kmh),
        topology=topology_key(built),
        system_state=[list(map(float, part)) for part in built.mbs.systemData.GetSystemState()],
        reference=_reference(built),
        memory=None if memory is None else np.asarray(memory).tolist(),
        clock=None if clock is None else [float(v) for v in clock[:CLOCK_STATE]],  # not the factors' cache
        controller_integral_rad=float(controller.integral_rad),
        controller_torque_nm=float(controller.torque_nm),
    )


def _reference(built: BuiltModel) -> list[float]:
    data = built.mbs.systemData
    return [float(v) for v in data.GetODE2Coordinates(configuration=exu.ConfigurationType.Reference)]


def check(built: BuiltModel, state: WarmState, settings: SimSettings) -> None:
    """Refuse a state of another topology or speed, or a window that does not start after its time."""
    if state.topology != topology_key(built):
        raise WarmStartError("warm start: the stored state is of another topology (bodies or structure differ)")
    if settings.speed_schedule is not None or float(settings.speed_kmh or 0.0) != state.speed_kmh:
        raise WarmStartError(f"warm start: the stored state is at {state.speed_kmh} km/h, not {settings.speed_kmh}")
    if not settings.window_s[0] > state.time_s < settings.end_time_s:
        raise WarmStartError(f"warm start: the window must start after the stored state's {state.time_s} s")


def load(built: BuiltModel, state: WarmState, recorder: Any) -> None:
    """Put the state into the built system as its initial configuration and into the recorder's controller;
    the recorder's sampling clocks continue from the state's time."""
    parts = [list(part) for part in state.system_state]
    # the same positions in space: a sample's reference (its wrap) may differ from the stored run's
    shift = np.asarray(state.reference) - np.asarray(_reference(built))
    parts[0] = list(np.asarray(parts[0]) + shift)
    built.mbs.systemData.SetSystemState(parts, configuration=exu.ConfigurationType.Initial)
    element = built.general_contact
    if state.memory is not None and state.clock is not None:
        element.memory[...] = np.asarray(state.memory, dtype=float)
        element.clock[:CLOCK_STATE] = np.asarray(state.clock[:CLOCK_STATE], dtype=float)
    recorder.controller.integral_rad = state.controller_integral_rad
    recorder.controller.torque_nm = state.controller_torque_nm
    recorder._torque = state.controller_torque_nm  # the load of the first step, before the controller updates
    recorder._next_sample = recorder._next_pose = state.time_s
    recorder._next_progress = state.time_s + built.settings.progress_interval_s


def warm_settings(settings: SimSettings, state: WarmState, settle_s: float, average_s: float) -> SimSettings:
    """The settings of a warm run: from the state's time, ``settle_s`` settling, then ``average_s`` averaging."""
    start = state.time_s + settle_s
    return settings.model_copy(update={"end_time_s": start + average_s, "window_s": (start, start + average_s)})


def state_key(settings: SimSettings) -> str:
    """What the stored state depends on: the source rig, its run length, the speed and the solver settings."""
    assert settings.warm_start is not None
    solver = settings.model_dump(mode="json", exclude={"warm_start", "end_time_s", "window_s", "progress_interval_s"})
    payload = json.dumps([settings.warm_start.model_dump(mode="json"), solver], sort_keys=True)
    return hashlib.sha256(payload.encode()).hexdigest()[:32]


def store_dir() -> Path:
    """Where warm states are kept: ``$TELASTO_STORAGE_DIR/warm_states`` (the workers' storage), else a temp dir."""
    root = os.environ.get("TELASTO_STORAGE_DIR")
    return Path(root) / "warm_states" if root else Path(tempfile.gettempdir()) / "telasto-warm-states"


def load_stored(key: str) -> WarmState | None:
    path = store_dir() / f"{key}.json"
    try:
        return WarmState(**json.loads(path.read_text()))
    except (OSError, ValueError, TypeError):  # absent, half-written by a crash or of an older shape: recompute
        return None


def store(key: str, state: WarmState) -> None:
    """Write atomically (two workers may compute the same state; either copy is the same deterministic run)."""
    folder = store_dir()
    folder.mkdir(parents=True, exist_ok=True)
    handle, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
    with os.fdopen(handle, "w") as out:
        json.dump(asdict(state), out)
    os.replace(tmp, folder / f"{key}.json")


def rig_topology_matches(a: Type1Rig, b: Type1Rig) -> bool:
    """A cheap pre-check without building: the same segment count and the same wheels in order."""
    return a.track.n_segments == b.track.n_segments and [w.name for w in a.wheels] == [w.name for w in b.wheels]
