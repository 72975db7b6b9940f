"""Pose recording of a full-vehicle run: the track segments and every other body, decimated to ``pose_rate_hz``.

Frame: telasto side view (x rearward, z up), metres and radians, as the type-1 segment poses
(docs/CONTRACTS.md). A body pose is ``x_m, z_m`` of the body's node (the centre of mass; wheels and the
sprocket: the axle; the front: the ski/wheel centre) and ``angle_rad``, its rotation from the nominal (design)
geometry in the segment angles' sense (+x towards +z). The chassis angle is therefore the recorded pitch.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from telasto.sim.engine import exu
from telasto.sim.vehicle.model import VehicleModel
from telasto.sim_contract.vehicle_rig import CHASSIS


def body_names(model: VehicleModel) -> list[str]:
    """The recorded bodies in a fixed order: chassis, rear linkage, wheels, sprocket, front."""
    rig = model.rig
    order = [CHASSIS, *(b.name for b in rig.linkage), *(w.name for w in rig.track_system.wheels)]
    order += ["sprocket", "front"]
    known = [name for name in order if name in model.nodes]
    return known + [name for name in model.nodes if name not in known]  # a body added to the model later


class PoseLog:
    """Segment and body poses at ``pose_rate_hz``; the progress events take what is new since the last one."""

    def __init__(self, model: VehicleModel) -> None:
        mbs = model.mbs
        self.rate_hz = model.settings.pose_rate_hz
        self.body_names = body_names(model)
        self.times: list[float] = []
        self.frames: list[np.ndarray] = []
        self.bodies: list[np.ndarray] = []
        self._next = 0.0
        self._sent = 0
        self._n = len(model.segment_nodes)
        self._seg0 = mbs.GetNodeODE2Index(model.segment_nodes[0])
        self._reference = model.segment_reference
        index = np.array([mbs.GetNodeODE2Index(model.nodes[name]) for name in self.body_names], dtype=int)
        self._coords = (index[:, None] + np.arange(3)[None, :]).reshape(-1)
        reference = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Reference))
        self._body_reference = reference[self._coords].reshape(-1, 3)

    def due(self, t: float) -> bool:
        return t + 1e-12 >= self._next

    def record(self, t: float, q: np.ndarray) -> None:
        """Store the poses of the state ``q`` (ODE2 coordinates relative to the reference) at time ``t``."""
        self._next += 1.0 / self.rate_hz
        n3 = 3 * self._n
        self.times.append(float(t))
        self.frames.append(self._reference + q[self._seg0 : self._seg0 + n3].reshape(self._n, 3))
        self.bodies.append(self._body_reference + q[self._coords].reshape(-1, 3))

    def take_new(self) -> dict[str, list[Any]]:
        """The ``ProgressEvent.poses`` of the frames since the last call (docs/CONTRACTS.md)."""
        start, self._sent = self._sent, len(self.times)
        return {
            "times_s": self.times[start:],
            "frames": [f.tolist() for f in self.frames[start:]],
            "body_names": list(self.body_names),
            "bodies": [b.tolist() for b in self.bodies[start:]],
        }

    def segment_array(self) -> np.ndarray:
        return np.array(self.frames) if self.frames else np.zeros((0, self._n, 3))

    def body_array(self) -> np.ndarray:
        return np.array(self.bodies) if self.bodies else np.zeros((0, len(self.body_names), 3))
