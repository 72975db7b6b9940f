"""The 3D scene of one assembly in one client's viser scene: sprocket, wheels, rails, arms and the track.

Scene node paths mirror the assembly: ``/drive_sprocket``, ``/rear_suspension/<wheel>``,
``/rear_suspension/slide_rails``, ``/rear_suspension/arms``, ``/track/segments``. Coordinates are the telasto
frame in metres (x rearward, y right, z up); viser is z-up, so nothing is swapped.
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from typing import Any

import numpy as np
import viser

from telasto.sim_contract.rig import Type1Rig
from telasto.viewer import geometry
from telasto.viewer.hardpoints import ArmLink

RUBBER = (24, 26, 30)
STEEL = (150, 156, 166)
WHEEL_GREY = (62, 66, 74)
RAIL_WHITE = (226, 222, 205)
ARM_BLUE = (70, 130, 200)

TRACK_NODE = "/track/segments"
SPROCKET_NODE = "/drive_sprocket"
SUSPENSION_NODE = "/rear_suspension"

# Every node is added with cast_shadow=False, receive_shadow=False: shadow maps are the costliest part of a
# frame in software WebGL (headless chromium, thin clients), and a side view of a rig needs no shadows.

AtomicFactory = Callable[[], AbstractContextManager[Any]]


def add_track_segments(scene: Any, rig: Type1Rig, poses: np.ndarray, visible: bool) -> Any:
    """The belt's segments as one batched mesh at ``TRACK_NODE``; ``poses`` is N x (x, z, angle) in the side
    view (m, rad). The vehicle's scene draws its belt with it too."""
    mesh = geometry.segment_mesh(rig, lugs_down=geometry.lugs_face_down(poses))
    return scene.add_batched_meshes_simple(
        TRACK_NODE,
        mesh.vertices,
        mesh.faces,
        batched_wxyzs=geometry.side_view_wxyz(poses[:, 2]),
        batched_positions=geometry.segment_positions(poses),
        batched_colors=RUBBER,
        lod="off",
        flat_shading=True,
        visible=visible,
        cast_shadow=False,
        receive_shadow=False,
    )


class AssemblyScene:
    """Draws one rig into a viser scene and moves its track segments; one instance per client."""

    def __init__(self, scene: viser.SceneApi, atomic: AtomicFactory | None = None) -> None:
        self._scene = scene
        self._atomic: AtomicFactory = atomic or nullcontext
        self._handles: list[Any] = []
        self._track: viser.BatchedMeshHandle | None = None
        self._segment_count = 0
        self._track_visible = True
        self._sprocket_discs: list[Any] = []

    @property
    def segment_count(self) -> int:
        return self._segment_count

    def clear(self) -> None:
        """Remove every node this scene added."""
        for handle in self._handles:
            handle.remove()
        self._handles.clear()
        self._sprocket_discs.clear()
        self._track = None
        self._segment_count = 0

    def show(self, rig: Type1Rig, poses: np.ndarray | None, arms: list[ArmLink] | None = None) -> None:
        """Replace the drawing with ``rig``, its track at ``poses`` ((N, 3) x, z, angle) when given."""
        with self._atomic():
            self.clear()
            self._add_sprocket(rig)
            self._add_wheels(rig)
            self._add_rails(rig)
            self._add_arms(arms or [])
            self._add_ground(rig)
            if poses is not None and len(poses):
                self._add_track(rig, np.asarray(poses, dtype=float))

    def set_track_visible(self, visible: bool) -> None:
        """Show or hide the belt (to look at the suspension behind it)."""
        self._track_visible = visible
        if self._track is not None:
            self._track.visible = visible

    def turn_sprocket(self, angle_rad: float) -> None:
        """Turn the sprocket discs to ``angle_rad`` (side-view sense, see ``geometry.side_view_wxyz``)."""
        wxyz = geometry.side_view_wxyz(np.array([angle_rad]))[0]
        with self._atomic():
            for disc in self._sprocket_discs:
                disc.wxyz = wxyz

    def move_track(self, poses: np.ndarray) -> None:
        """Move the segments to new poses; a different segment count means a new rig (call ``show``)."""
        if self._track is None or len(poses) != self._segment_count:
            return
        poses = np.asarray(poses, dtype=float)
        with self._atomic():
            self._track.batched_positions = geometry.segment_positions(poses)
            self._track.batched_wxyzs = geometry.side_view_wxyz(poses[:, 2])

    def _keep(self, handle: Any) -> None:
        self._handles.append(handle)

    def _add_sprocket(self, rig: Type1Rig) -> None:
        sprocket = rig.sprocket
        mesh = geometry.sprocket_mesh(sprocket.pitch_radius_m, sprocket.teeth, sprocket.drawn_tooth_m)
        for side, y in zip(("left", "right"), geometry.lateral_positions(2, rig.track.width_m), strict=True):
            self._sprocket_discs.append(
                self._scene.add_mesh_simple(
                    f"{SPROCKET_NODE}/{side}",
                    mesh.vertices,
                    mesh.faces,
                    color=STEEL,
                    position=geometry.to_3d(sprocket.center, y),
                    flat_shading=True,
                    cast_shadow=False,
                    receive_shadow=False,
                )
            )
            self._keep(self._sprocket_discs[-1])
        axle = geometry.wheel_mesh(0.018, rig.track.width_m)
        self._keep(
            self._scene.add_mesh_simple(
                f"{SPROCKET_NODE}/axle",
                axle.vertices,
                axle.faces,
                color=STEEL,
                position=geometry.to_3d(sprocket.center),
                cast_shadow=False,
                receive_shadow=False,
            )
        )

    def _add_wheels(self, rig: Type1Rig) -> None:
        for part in geometry.wheel_parts(rig):
            mesh = geometry.wheel_mesh(part.radius)
            self._keep(
                self._scene.add_mesh_simple(
                    f"{SUSPENSION_NODE}/{part.name}",
                    mesh.vertices,
                    mesh.faces,
                    color=WHEEL_GREY,
                    position=part.center,
                    flat_shading=True,  # shared rim vertices would shade as a ball
                    cast_shadow=False,
                    receive_shadow=False,
                )
            )

    def _add_rails(self, rig: Type1Rig) -> None:
        path = geometry.rail_path(rig)
        width, height = geometry.RAIL_SECTION_M
        for side, y in zip(("left", "right"), geometry.rail_y_positions(rig), strict=True):
            mesh = geometry.swept_bar_mesh(path, width, height, y)
            self._keep(
                self._scene.add_mesh_simple(
                    f"{SUSPENSION_NODE}/slide_rails/{side}",
                    mesh.vertices,
                    mesh.faces,
                    color=RAIL_WHITE,
                    cast_shadow=False,
                    receive_shadow=False,
                )
            )

    def _add_arms(self, arms: list[ArmLink]) -> None:
        if not arms:
            return
        points = np.array([[link.start, link.end] for link in arms], dtype=np.float32)
        self._keep(self._scene.add_line_segments(f"{SUSPENSION_NODE}/arms", points, ARM_BLUE, thickness=0.016))

    def _add_ground(self, rig: Type1Rig) -> None:
        lowest = min(w.center[1] - w.radius_m for w in rig.wheels) - rig.track.thickness_m - rig.track.lug_height_m
        xs = [w.center[0] for w in rig.wheels] + [rig.sprocket.center[0]]
        self._keep(
            self._scene.add_grid(
                "/ground",
                width=3.0,
                height=1.6,
                cell_size=0.1,
                section_size=0.5,
                shadow_opacity=0.0,
                position=((min(xs) + max(xs)) / 2.0, 0.0, lowest - 0.15),
            )
        )

    def _add_track(self, rig: Type1Rig, poses: np.ndarray) -> None:
        self._track = add_track_segments(self._scene, rig, poses, self._track_visible)
        self._keep(self._track)
        self._segment_count = len(poses)
