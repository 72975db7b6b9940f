"""The 3D view's pure geometry: frame convention, scale, meshes."""

from __future__ import annotations

import numpy as np
from telasto.viewer import geometry
from telasto.viewer.hardpoints import arm_links, find_hardpoints_mm
from viewer_rigs import make_rig, stadium_poses


def _rotate(wxyz: np.ndarray, v: np.ndarray) -> np.ndarray:
    w, x, y, z = wxyz
    q = np.array([x, y, z])
    return v + 2 * w * np.cross(q, v) + 2 * np.cross(q, np.cross(q, v))


def test_segment_quaternion_turns_x_towards_z() -> None:
    wxyz = geometry.side_view_wxyz(np.array([np.pi / 2]))[0].astype(float)
    assert np.allclose(_rotate(wxyz, np.array([1.0, 0, 0])), [0, 0, 1], atol=1e-6)
    # y (across the belt) stays y: the belt width keeps pointing right.
    assert np.allclose(_rotate(wxyz, np.array([0, 1.0, 0])), [0, 1, 0], atol=1e-6)


def test_segment_positions_keep_side_view_axes() -> None:
    positions = geometry.segment_positions(np.array([[1.25, -0.3, 0.0]]))
    assert np.allclose(positions, [[1.25, 0.0, -0.3]])


def test_segment_mesh_has_real_width_and_pitch(rig) -> None:
    mesh = geometry.segment_mesh(rig)
    extent = mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)
    assert np.isclose(extent[1], rig.track.width_m, rtol=1e-6)
    assert rig.track.pitch_m * 0.9 < extent[0] < rig.track.pitch_m
    assert np.isclose(extent[2], rig.track.thickness_m + rig.track.lug_height_m, rtol=1e-5)


def test_lugs_point_out_of_the_loop() -> None:
    clockwise = stadium_poses()
    assert geometry.lugs_face_down(clockwise)
    reversed_order = clockwise[::-1].copy()
    reversed_order[:, 2] += np.pi  # travelling the other way round flips every segment's axis
    assert not geometry.lugs_face_down(reversed_order)


def test_box_faces_point_outwards() -> None:
    mesh = geometry.box_mesh(1.0, 2.0, 3.0)
    v = mesh.vertices.astype(float)
    for a, b, c in mesh.faces:
        normal = np.cross(v[b] - v[a], v[c] - v[a])
        assert np.dot(normal, (v[a] + v[b] + v[c]) / 3) > 0


def test_wheel_and_sprocket_meshes_are_closed_and_sized(rig) -> None:
    wheel = geometry.wheel_mesh(0.09)
    radial = np.hypot(wheel.vertices[:, 0], wheel.vertices[:, 2])
    assert np.isclose(radial.max(), 0.09, rtol=1e-5)
    # Every edge of a closed mesh is shared by exactly two faces.
    edges: dict[tuple[int, int], int] = {}
    for face in wheel.faces:
        for i in range(3):
            edge = tuple(sorted((int(face[i]), int(face[(i + 1) % 3]))))
            edges[edge] = edges.get(edge, 0) + 1
    assert set(edges.values()) == {2}
    sprocket = geometry.sprocket_mesh(0.1, 8, 0.012)
    radial = np.hypot(sprocket.vertices[:, 0], sprocket.vertices[:, 2])
    assert np.isclose(radial.max(), 0.112, rtol=1e-3)


def test_sprocket_profile_has_one_lobe_per_tooth() -> None:
    profile = geometry.sprocket_profile(0.1, 9, 0.01)
    radius = np.hypot(profile[:, 0], profile[:, 1])
    peaks = np.sum((radius > np.roll(radius, 1)) & (radius >= np.roll(radius, -1)))
    assert peaks == 9


def test_wheels_spread_symmetrically(rig) -> None:
    three = [w.model_copy(update={"count": 3}) if w.role == "rear_idler" else w for w in rig.wheels]
    rig = make_rig(wheels=three)  # a row of three idlers across the 0.38 m belt
    parts = geometry.wheel_parts(rig)
    assert len(parts) == sum(w.count for w in rig.wheels)
    idler = [p for p in parts if p.name.startswith("rear_idler/")]
    assert np.allclose(sorted(p.center[1] for p in idler), [-0.133, 0.0, 0.133])
    x_idler = next(w.center[0] for w in rig.wheels if w.role == "rear_idler")
    assert all(np.isclose(p.center[0], x_idler) for p in idler)


def test_rail_path_runs_along_the_rail_with_an_upturned_front_tip(rig) -> None:
    path = geometry.rail_path(rig)
    assert np.allclose(path[-1], rig.rail.rear)
    straight_start = path[-2]
    assert np.allclose(straight_start, rig.rail.front)
    tip = path[0]
    assert tip[0] < rig.rail.front[0]  # the tip reaches forward ...
    assert tip[1] > rig.rail.front[1]  # ... and up
    front, rear = np.asarray(rig.rail.front), np.asarray(rig.rail.rear)
    along = (rear - front) / np.linalg.norm(rear - front)  # the rail slopes: the tip reaches forward along it
    assert np.isclose(np.dot(front - tip, along), rig.rail.front_tip_radius_m, rtol=1e-6)


def test_arm_links_mirror_left_points_and_convert_mm() -> None:
    spec = {
        "hardpoints": {
            "hpl_f_arm_to_frame": [262.13, -204.75, -13.115],
            "hpl_f_armaxle": [553.982, -112.0, -172.575],
            "hps_f_damper_u": {"x": 284.151, "y": 0.0, "z": 12.07},
        }
    }
    links = arm_links(find_hardpoints_mm(spec))
    names = {link.name: link for link in links}
    assert set(names) == {"front_arm_left", "front_arm_right"}
    assert np.allclose(names["front_arm_right"].start, (0.26213, 0.20475, -0.013115))


def test_hardpoints_found_in_lists_of_named_points() -> None:
    spec = {
        "points": [
            {"name": "hps_r_damper_u", "x_mm": 1.0, "y_mm": 0.0, "z_mm": 2.0},
            {"name": "hps_r_damper_I", "x_mm": 3.0, "y_mm": 0.0, "z_mm": 4.0},
        ]
    }
    links = arm_links(find_hardpoints_mm(spec))
    assert [link.name for link in links] == ["rear_damper"]


def test_make_rig_overrides_work() -> None:
    assert make_rig(assembly_name="other").assembly_name == "other"
