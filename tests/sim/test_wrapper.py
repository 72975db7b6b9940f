"""Wrap path geometry against closed-form lengths, segment placement and wrap errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.sim.wrapper import Holder, WrapError, hull_path, place_joints, wrap_track
from testkit.rigs import thesis_like_rig


def belt_length(d: float, r1: float, r2: float) -> float:
    """Open-belt length (textbook): 2 sqrt(d^2 - (r1-r2)^2) + pi (r1+r2) + 2 (r1-r2) asin((r1-r2)/d)."""
    dr = r1 - r2
    return 2 * math.sqrt(d * d - dr * dr) + math.pi * (r1 + r2) + 2 * dr * math.asin(dr / d)


def test_two_equal_circles_length_is_two_spans_plus_circumference() -> None:
    path = hull_path([Holder("a", (0.0, 0.0), 0.1), Holder("b", (1.3, 0.2), 0.1)])
    d = math.hypot(1.3, 0.2)
    assert path.length_m == pytest.approx(2 * d + 2 * math.pi * 0.1, rel=1e-9)


@pytest.mark.parametrize(("r1", "r2"), [(0.092, 0.045), (0.03, 0.15)])
def test_two_unequal_circles_match_open_belt_formula(r1: float, r2: float) -> None:
    path = hull_path([Holder("a", (0.1, -0.2), r1), Holder("b", (1.1, 0.3), r2)])
    assert path.length_m == pytest.approx(belt_length(math.hypot(1.0, 0.5), r1, r2), rel=1e-9)


def test_inner_holder_does_not_change_the_hull() -> None:
    outer = [Holder("a", (0.0, 0.0), 0.1), Holder("b", (1.0, 0.0), 0.1)]
    inner = [*outer, Holder("inner", (0.5, 0.0), 0.05)]
    assert hull_path(inner).length_m == pytest.approx(hull_path(outer).length_m, rel=1e-12)


def test_chords_walk_a_stadium_at_the_pitch() -> None:
    path = hull_path([Holder("a", (0.0, 0.0), 0.1), Holder("b", (1.0, 0.0), 0.1)])
    joints, gap = place_joints(path, 20, 0.1)
    chords = np.linalg.norm(np.diff(joints, axis=0), axis=1)
    assert np.allclose(chords, 0.1, rtol=1e-12)
    assert gap < 0  # 20 chords of 0.1 m are shorter than the 2.63 m loop


def test_thesis_track_wraps_closed_at_the_stretched_pitch() -> None:
    rig = thesis_like_rig()
    wrap = wrap_track(rig)
    joints = wrap.joints
    chords = np.linalg.norm(np.roll(joints, -1, axis=0) - joints, axis=1)
    assert np.allclose(chords, wrap.stretched_pitch_m, rtol=1e-9)
    assert wrap.segment_poses.shape == (48, 3)
    assert wrap.stretched_pitch_m > rig.track.pitch_m  # stretched at the target tension
    assert abs(wrap.idler_offset_m) <= rig.tensioner.travel_m
    assert 3.45 < wrap.path.length_m < 3.55
    assert np.max(wrap.path.distance_to(joints)) < 1e-9
    assert wrap.idler_preload_n == pytest.approx(2 * rig.tensioner.target_tension_n, rel=0.1)


@pytest.mark.parametrize(("segments", "sign"), [(44, 1), (52, -1)])
def test_track_that_does_not_fit_the_tensioner_raises(segments: int, sign: int) -> None:
    rig = thesis_like_rig()
    bad = rig.model_copy(update={"track": rig.track.model_copy(update={"n_segments": segments})})
    with pytest.raises(WrapError) as info:
        wrap_track(bad)
    assert info.value.mismatch_mm > 100
    assert ("short" if sign > 0 else "long") in str(info.value)


def test_overlapping_wheels_raise() -> None:
    rig = thesis_like_rig()
    wheels = list(rig.wheels)
    wheels[2] = wheels[2].model_copy(update={"center": (wheels[1].center[0] + 0.05, wheels[1].center[1])})
    with pytest.raises(WrapError, match="overlap") as info:
        wrap_track(rig.model_copy(update={"wheels": tuple(wheels)}))
    assert info.value.mismatch_mm == pytest.approx(40.0, abs=1e-6)
