"""The recorder's compiled sample (``sim/sample_kernel.py``) against the numpy formulas it replaced."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.library.to_rig import thesis_type1_rig
from telasto.sim.model import build_model
from telasto.sim.recorder import tension_points
from telasto.sim.sample_kernel import (
    S_ENERGY,
    S_FINITE,
    S_POINTS,
    S_TRACK_SPEED,
    max_path_distance,
    path_rows,
    sample_belt,
)
from telasto.sim_contract.settings import SimSettings


@pytest.fixture(scope="module")
def built():  # type: ignore[no-untyped-def]
    return build_model(thesis_type1_rig(), SimSettings(speed_kmh=25.0, end_time_s=1.0, window_s=(0.5, 1.0)))


def _state(built, scale: float, seed: int = 3) -> tuple[np.ndarray, np.ndarray, int]:  # type: ignore[no-untyped-def]
    """A system state with the segments displaced and moving at random; the segments' first ODE2 index."""
    rng = np.random.default_rng(seed)
    seg0 = built.mbs.GetNodeODE2Index(built.segment_nodes[0])
    n = built.rig.track.n_segments
    size = built.mbs.systemData.ODE2Size()
    q, qt = rng.normal(0.0, 1e-3, size), rng.normal(0.0, 2.0, size)
    q[seg0 : seg0 + 3 * n] = rng.normal(0.0, scale, 3 * n)
    return q, qt, seg0


def test_the_sample_matches_the_numpy_formulas(built) -> None:  # type: ignore[no-untyped-def]
    q, qt, seg0 = _state(built, 0.01)
    tr, n, half = built.rig.track, built.rig.track.n_segments, 0.5 * built.rig.track.pitch_m
    points = np.array(list(tension_points(built).values()))
    poses, out = np.zeros((n, 3)), np.zeros(S_POINTS + 2 * len(points))
    sample_belt(q, qt, seg0, built.segment_reference, half, tr.segment_mass_kg, tr.segment_inertia_kgm2, points,
                poses, out)  # fmt: skip
    expected = built.segment_reference + q[seg0 : seg0 + 3 * n].reshape(n, 3)
    vel = qt[seg0 : seg0 + 3 * n].reshape(n, 3)
    axis = np.stack((np.cos(expected[:, 2]), np.sin(expected[:, 2])), axis=1)
    np.testing.assert_allclose(poses, expected, rtol=0, atol=1e-15)
    assert out[S_FINITE] == 1.0
    assert out[S_TRACK_SPEED] == pytest.approx(np.mean(np.sum(vel[:, :2] * axis, axis=1)), rel=1e-12)
    energy = 0.5 * tr.segment_mass_kg * np.sum(vel[:, :2] ** 2) + 0.5 * tr.segment_inertia_kgm2 * np.sum(vel[:, 2] ** 2)
    assert out[S_ENERGY] == pytest.approx(energy, rel=1e-12)
    rear = expected[:, :2] + half * axis
    stretch = np.sum(((expected[:, :2] - half * axis)[np.roll(np.arange(n), -1)] - rear) * axis, axis=1)
    for p, point in enumerate(points):
        k = int(np.argmin(np.sum((rear - point) ** 2, axis=1)))
        assert int(out[S_POINTS + 2 * p]) == k
        assert out[S_POINTS + 2 * p + 1] == pytest.approx(stretch[k], rel=1e-12, abs=1e-15)


def test_a_non_finite_coordinate_anywhere_is_flagged(built) -> None:  # type: ignore[no-untyped-def]
    q, qt, seg0 = _state(built, 0.01)
    n = built.rig.track.n_segments
    poses, out = np.zeros((n, 3)), np.zeros(S_POINTS + 2)
    qt[-1] = math.nan  # not a segment's coordinate: the whole state is checked
    sample_belt(q, qt, seg0, built.segment_reference, 0.03, 1.0, 1.0, np.zeros((1, 2)), poses, out)
    assert out[S_FINITE] == 0.0


@pytest.mark.parametrize("scale", [0.0, 0.002, 0.02, 0.08])
def test_the_path_distance_matches_the_wrap_path(built, scale: float) -> None:  # type: ignore[no-untyped-def]
    q, _, seg0 = _state(built, scale, seed=7)
    n, half = built.rig.track.n_segments, 0.5 * built.rig.track.pitch_m
    poses = built.segment_reference + q[seg0 : seg0 + 3 * n].reshape(n, 3)
    front = poses[:, :2] - half * np.stack((np.cos(poses[:, 2]), np.sin(poses[:, 2])), axis=1)
    expected = float(np.max(built.wrap.path.distance_to(front)))
    assert max_path_distance(poses, half, path_rows(built.wrap.path.pieces)) == pytest.approx(expected, abs=1e-12)
    if scale == 0.0:  # the reference front joints lie on the path (to the chord's sagitta on the arcs)
        assert expected < 1e-4
