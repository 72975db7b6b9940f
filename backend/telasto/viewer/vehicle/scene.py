"""The 3D scene of a full-vehicle run (types 2 and 3) in one client's viser scene.

Nodes: ``/chassis``, ``/rear_suspension/<link|rails|wheel>``, ``/rear_suspension/springs``, ``/drive_sprocket``,
``/front_suspension/uprights`` (+ ``wheels``), ``/track/segments`` and ``/ground`` (``road`` + ``markings``, or
``snow`` + ``rut``). Every body is a frame moved to its recorded pose; its meshes sit in it (local frame,
``geometry``). "Follow" keeps the vehicle in view: everything is shifted along x by the chassis' travel
so far (the ground moves past instead), the camera stays put.
"""

from __future__ import annotations

import time
from contextlib import nullcontext
from typing import Any

import numpy as np
import viser

from telasto.sim.wrapper import TrackWrap
from telasto.sim_contract.vehicle_rig import CHASSIS, VehicleRig
from telasto.viewer import geometry
from telasto.viewer.scene import AtomicFactory, add_track_segments
from telasto.viewer.vehicle import ground, parts
from telasto.viewer.vehicle.geometry import BodyDrawing

GROUND_NODE = "/ground"
SPRINGS_NODE = "/rear_suspension/springs"
SPRING_ORANGE = (232, 140, 40)
RUT_REDRAW_S = 0.5  # the rut strip is re-sent at most this often (wall time)
# From the left, a little above, the whole sled in view left of the panel (x rearward is to the right).
CAMERA_POSITION = (0.75, -3.0, 0.25)
CAMERA_LOOK_AT = (0.85, 0.0, -0.45)


class VehicleScene:
    """Draws one vehicle and its ground and moves them frame by frame; one instance per client."""

    def __init__(self, scene: viser.SceneApi, atomic: AtomicFactory | None = None) -> None:
        self._scene = scene
        self._atomic: AtomicFactory = atomic or nullcontext
        self._handles: list[Any] = []
        self._frames: list[tuple[BodyDrawing, Any]] = []
        self._track: viser.BatchedMeshHandle | None = None
        self._springs: list[parts.Spring] = []
        self._spring_handle: Any = None
        self._ground: Any = None
        self._rut: ground.RutTracker | None = None
        self._rig: VehicleRig | None = None
        self._x0 = 0.0
        self._last_rut_draw = -np.inf
        self.follow = True
        self.track_visible = True
        self.segment_count = 0

    @property
    def node_names(self) -> list[str]:
        """The scene paths this scene has drawn (tests, debugging)."""
        return [str(h.name) for h in self._handles]

    def clear(self) -> None:
        for handle in reversed(self._handles):  # children before their frames (a frame takes its children)
            handle.remove()
        self._handles.clear()
        self._frames.clear()
        self._track, self._spring_handle, self._ground, self._rut = None, None, None, None
        self.segment_count = 0

    def show(self, rig: VehicleRig, wrap: TrackWrap, travel_m: float) -> None:
        """Draw the vehicle at its start pose on a ground that reaches ``travel_m`` ahead."""
        segments, bodies = ground.start_poses(rig, wrap)
        with self._atomic():
            self.clear()
            self._rig, self._x0 = rig, float(bodies[CHASSIS][0])
            self._add_ground(rig, *ground.ground_range(rig, wrap, travel_m))
            for drawing in parts.vehicle_drawings(rig, wrap):
                self._add_body(drawing)
            self._springs = parts.springs(rig, wrap)
            if self._springs:
                lines = parts.spring_segments(self._springs, bodies)
                self._spring_handle = self._keep(
                    self._scene.add_line_segments(SPRINGS_NODE, lines, SPRING_ORANGE, thickness=0.02)
                )
            self._add_track(rig, segments)
        self.move(segments, bodies)

    def move(self, segments: np.ndarray | None, bodies: dict[str, np.ndarray]) -> None:
        """Put the bodies (name -> x, z, angle) and the segments ((N, 3) or None) at a frame's poses."""
        chassis = bodies.get(CHASSIS)
        dx = -(float(chassis[0]) - self._x0) if (self.follow and chassis is not None) else 0.0
        with self._atomic():
            for drawing, frame in self._frames:
                pose, turn = bodies.get(drawing.name), bodies.get(drawing.angle_of or drawing.name)
                if pose is None or turn is None:
                    continue
                frame.position = (float(pose[0]) + dx, 0.0, float(pose[1]))
                frame.wxyz = geometry.side_view_wxyz(np.array([turn[2]]))[0]
            ends_known = all(s.body_i in bodies and s.body_j in bodies for s in self._springs)
            if self._spring_handle is not None and ends_known:
                self._spring_handle.points = parts.spring_segments(self._springs, bodies, dx)
            if self._ground is not None:
                self._ground.position = (dx, 0.0, 0.0)
            if self._track is not None and segments is not None and len(segments) == self.segment_count:
                shifted = np.asarray(segments, dtype=float) + np.array([dx, 0.0, 0.0])
                self._track.batched_positions = geometry.segment_positions(shifted)
                self._track.batched_wxyzs = geometry.side_view_wxyz(shifted[:, 2])

    def set_track_visible(self, visible: bool) -> None:
        self.track_visible = visible
        if self._track is not None:
            self._track.visible = visible

    def update_rut(self, frames: list[np.ndarray], index: int, force: bool = False) -> bool:
        """Press the snow down to the rut of the frames up to ``index`` (throttled); True when redrawn."""
        if self._rut is None or self._rig is None:
            return False
        changed = self._rut.advance(frames, index)
        now = time.monotonic()
        if not (changed or force) or (now - self._last_rut_draw < RUT_REDRAW_S and not force):
            return False
        self._last_rut_draw = now
        self._draw_rut()
        return True

    # --- drawing -------------------------------------------------------------------------------------------
    def _keep(self, handle: Any) -> Any:
        self._handles.append(handle)
        return handle

    def _add_body(self, drawing: BodyDrawing) -> None:
        frame = self._keep(self._scene.add_frame(drawing.path, show_axes=False))
        self._frames.append((drawing, frame))
        for part in drawing.parts:
            self._keep(
                self._scene.add_mesh_simple(
                    f"{drawing.path}/{part.name}",
                    part.mesh.vertices,
                    part.mesh.faces,
                    color=part.color,
                    opacity=part.opacity,
                    flat_shading=True,
                    side="double" if part.opacity else "front",
                    cast_shadow=False,
                    receive_shadow=False,
                )
            )

    def _add_ground(self, rig: VehicleRig, x_lo: float, x_hi: float) -> None:
        self._ground = self._keep(self._scene.add_frame(GROUND_NODE, show_axes=False))
        drawn = ground.road_parts(rig, x_lo, x_hi) if ground.is_road(rig) else ground.snow_parts(rig, x_lo, x_hi)
        for part in drawn:
            self._keep(
                self._scene.add_mesh_simple(
                    f"{GROUND_NODE}/{part.name}",
                    part.mesh.vertices,
                    part.mesh.faces,
                    color=part.color,
                    flat_shading=True,
                    side="double",
                    cast_shadow=False,
                    receive_shadow=False,
                )
            )
        if not ground.is_road(rig):
            self._rut = ground.RutTracker.for_rig(rig, x_lo, x_hi)
            self._draw_rut()

    def _draw_rut(self) -> None:
        assert self._rut is not None and self._rig is not None
        xs, top = self._rut.profile()
        mesh = ground.rut_mesh(self._rig, xs, top)
        handle = self._scene.add_mesh_simple(
            f"{GROUND_NODE}/rut",
            mesh.vertices,
            mesh.faces,
            color=ground.RUT,
            flat_shading=True,
            side="double",
            cast_shadow=False,
            receive_shadow=False,
        )
        self._handles = [h for h in self._handles if str(h.name) != f"{GROUND_NODE}/rut"] + [handle]

    def _add_track(self, rig: VehicleRig, poses: np.ndarray) -> None:
        self._track = self._keep(add_track_segments(self._scene, rig.track_system, poses, self.track_visible))
        self.segment_count = len(poses)
