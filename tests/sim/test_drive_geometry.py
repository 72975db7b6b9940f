"""The sprocket's geometry (telasto.sim.sprocket) and its tooth law (telasto.sim.tooth_kernel), one by one."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.library.to_rig import thesis_type1_rig
from telasto.sim import contacts as ct
from telasto.sim import sprocket as sp
from telasto.sim import tooth_kernel as tok
from telasto.sim.kernel_base import new_log
from telasto.sim.wrapper import wrap_track
from telasto.sim_contract import pitch
from telasto.sim_contract.rig import ToothProfile

PITCH_M = 0.07264  # thesis sled track pitch (2.86 in)
TOOTH = ToothProfile(thickness_m=0.0189, height_m=0.02, flank_angle_rad=math.radians(10.0))
EDGE_R = 0.005


@pytest.mark.parametrize("teeth", range(6, 13))
def test_every_chord_spans_one_tooth_angle(teeth: int) -> None:
    """A belt chord of one pitch on the pitch circle spans exactly 2 pi / N (the issue's 46.5 deg vs 45 deg)."""
    radius = pitch.pitch_radius_m(PITCH_M, teeth)
    assert sp.chord_angle_rad(PITCH_M, radius) == pytest.approx(2 * math.pi / teeth, rel=1e-12)
    # and the belt advances N pitches per turn: the effective radius converts its speed
    assert 2 * math.pi * pitch.effective_radius_m(PITCH_M, teeth) == pytest.approx(teeth * PITCH_M, rel=1e-12)


def test_the_thesis_numbers_of_the_reference_readme() -> None:
    assert pitch.pitch_radius_m(PITCH_M, 8) == pytest.approx(0.0949, abs=5e-5)  # "94.9 mm"
    assert pitch.pitch_radius_m(PITCH_M, 9) == pytest.approx(0.1062, abs=5e-5)  # "106.2 mm"
    assert pitch.effective_radius_m(PITCH_M, 8) == pytest.approx(0.0925, abs=5e-5)  # the thesis's "92 mm"
    assert math.degrees(sp.chord_angle_rad(PITCH_M, 0.092)) == pytest.approx(46.5, abs=0.05)  # the old mismatch


def _edge_gaps(teeth: int) -> list[tuple[float, float]]:
    """Per tooth of an N-gon belt wrapped all round: (gap to the trailing edge, gap to the leading edge)."""
    radius = pitch.pitch_radius_m(PITCH_M, teeth)
    angles = 2 * math.pi * np.arange(teeth) / teeth
    joints = radius * np.column_stack([np.cos(angles), np.sin(angles)])
    mids = 0.5 * (joints + np.roll(joints, -1, axis=0))
    axes = (np.roll(joints, -1, axis=0) - joints) / PITCH_M
    offset = sp.hole_edge_offset_m(0.022877, 2 * EDGE_R)
    polygons = sp.tooth_polygons(TOOTH, radius, teeth, math.pi / teeth, EDGE_R)  # tooth i in segment i's hole
    gaps = []
    for mid, axis, polygon in zip(mids, axes, polygons, strict=True):
        trailing, leading = mid - offset * axis, mid + offset * axis
        gaps.append(tuple(tok.polygon_gap(p[0], p[1], polygon)[0] - EDGE_R for p in (trailing, leading)))
    return gaps  # type: ignore[return-value]


@pytest.mark.parametrize("teeth", range(6, 13))
def test_each_tooth_sits_centred_in_its_segments_hole(teeth: int) -> None:
    """Tooth i at angle (2i + 1) pi / N is in the middle of the chord between joints i and i + 1: the same play
    to both hole edges, (hole - tooth) / 2 less the flank's lean over the edge's radius, for every tooth."""
    for trailing, leading in _edge_gaps(teeth):
        assert trailing == pytest.approx(leading, abs=1e-12)
        assert 0.0 < trailing < 0.5 * (0.022877 - TOOTH.thickness_m)


def test_polygon_gap_is_signed_and_its_normal_points_out() -> None:
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    gap, nx, ny, qx, qy = tok.polygon_gap(1.5, 0.5, square)
    assert (gap, nx, ny, qx, qy) == pytest.approx((0.5, 1.0, 0.0, 1.0, 0.5))
    gap, nx, ny, qx, qy = tok.polygon_gap(0.9, 0.5, square)  # inside: out through the nearest side
    assert (gap, nx, ny, qx, qy) == pytest.approx((-0.1, 1.0, 0.0, 1.0, 0.5))
    gap, nx, ny, _, _ = tok.polygon_gap(2.0, 2.0, square)  # beyond a corner
    assert gap == pytest.approx(math.sqrt(2.0)) and (nx, ny) == pytest.approx((0.5**0.5, 0.5**0.5))


def _tooth_force(depth: float, vn: float = 0.0, vt: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """A unit-square tooth on node 1 (at the origin) against an edge circle of a segment (node 0) whose centre
    is ``depth`` inside the radius from the tooth's right side at y = 0.5, moving with (vn out, vt up)."""
    r, offset = 0.01, 0.6  # the other edge, 1.2 m behind, is clear of the tooth
    x = 1.0 + r - depth
    s = np.array(
        [
            [x - offset, 0.5, 0.0, vn, vt, 0.0, 1.0, 0.0],  # the segment: its +edge at (x, 0.5)
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0],  # the sprocket
        ]
    )
    out, power = np.zeros(6), np.zeros(2)
    square = np.array([[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]])
    law = np.array([1e7, 1.5, 100.0, 5e-4, 0.6])
    edge = np.array([offset, r, 0.0, 10.0])
    tok.tooth_forces(s, out, power, 0, np.array([0]), edge, 1, square, law, 0.1, new_log(0))
    return out.reshape(2, 3), power


def test_tooth_law_is_impact_with_action_and_reaction() -> None:
    force, power = _tooth_force(depth=2e-3)
    assert force[0, 0] == pytest.approx(1e7 * (2e-3) ** 1.5)  # k d^e, out of the flank, no damping at rest
    assert force[0, 1] == pytest.approx(0.0, abs=1e-12)
    assert force[1, :2] == pytest.approx(-force[0, :2])
    # the moments balance about a common point: the force acts at the same point on both bodies
    arm_seg = np.array([1.0, 0.5]) - np.array([1.0 + 0.01 - 2e-3 - 0.6, 0.5])
    assert force[0, 2] == pytest.approx(arm_seg[0] * force[0, 1] - arm_seg[1] * force[0, 0])
    assert power.tolist() == [0.0, 0.0]


def test_tooth_damping_and_friction_dissipate_into_their_slots() -> None:
    force, power = _tooth_force(depth=1e-3, vn=-0.1, vt=1.0)  # approaching and sliding up the flank
    elastic = 1e7 * (1e-3) ** 1.5
    assert force[0, 0] == pytest.approx(elastic + 100.0 * 0.1)  # full damping beyond the 0.5 mm depth
    assert force[0, 1] == pytest.approx(-0.6 * force[0, 0])  # sliding friction against the slip
    assert power[0] == pytest.approx(force[0, 0] * 0.1)  # -F_n v_n, as the other contacts count it
    assert power[1] == pytest.approx(0.6 * force[0, 0] * 1.0)


def test_a_deep_edge_is_still_pushed_out_of_the_tooth() -> None:
    """Deeper than its own radius (the centre inside the tooth) the edge is pushed out, never pulled through."""
    force, _ = _tooth_force(depth=0.012)
    assert force[0, 0] > 0.0


def test_the_seeded_sled_wraps_with_every_tooth_clear_of_the_hole_edges() -> None:
    rig = thesis_type1_rig()
    wrap = wrap_track(rig)
    phase = ct.tooth_phase_rad(wrap, rig)
    gap = sp.tooth_clearance_m(rig, wrap.joints, phase)
    assert 0.0 < gap < 0.5 * (rig.track.tooth_hole_m - rig.sprocket.tooth.thickness_m)  # type: ignore[operator]
