"""The compiled snow update against the terramechanics formulas it applies (``telasto.terra``, thesis eqs. 6,
10 and 16), one segment at a time: fresh Bekker pressure, the unload line above a remembered rut, the
Janosi-Hanamoto shear on the accumulated shear displacement with the grouser cap, and the rut it leaves.

The reference values are the numpy functions of ``telasto.terra`` evaluated here, so a compiled kernel left
in numba's cache from an older ``telasto.terra`` fails these tests (``snow_kernel.py``)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle import snow_kernel as sk
from telasto.sim.vehicle.ground import snow_params
from telasto.terra import grousers, relations

X0 = -1.0  # m: start of the rut grid


@pytest.fixture(scope="module")
def par() -> np.ndarray:
    return snow_params(seed_vehicle_rig("thesis-sled-snow"), X0)


def _run(par, poses, vels, rut=None, j=None, contact=None, dt=1e-3):  # type: ignore[no-untyped-def]
    """One update of segments at ``poses`` (X, Y, angle) with velocities ``vels``: (loads, j, contact, rut)."""
    n = len(poses)
    rut = np.zeros(400) if rut is None else rut
    j = np.zeros(n) if j is None else np.array(j, dtype=float)
    contact = np.zeros(n, dtype=np.bool_) if contact is None else np.array(contact, dtype=np.bool_)
    loads, state = np.zeros((n, 3)), np.zeros((n, sk.N_STATE))
    q = np.array(vels, dtype=float).ravel() * 0.0  # reference = pose, displacement 0
    sk.segment_snow(
        q,
        np.array(vels, dtype=float).ravel(),
        0,
        np.array(poses, dtype=float),
        par,
        rut,
        j,
        contact,
        dt,
        loads,
        state,
    )
    return loads, j, contact, rut


def _node_at_depth(par: np.ndarray, x: float, depth: float, angle: float = 0.0) -> list[float]:
    """Node pose whose outer-surface point (r_j below it, rotated) is ``depth`` below the snow surface."""
    r_j = par[sk.P_RJ]
    return [x - r_j * math.sin(angle), par[sk.P_SURFACE] - depth + r_j * math.cos(angle), angle]


def _bekker(par: np.ndarray, z: float) -> float:
    return float(relations.bekker_pressure_pa(z, par[sk.P_WIDTH], par[sk.P_N], par[sk.P_KC], par[sk.P_KPHI]))


def test_fresh_snow_pushes_the_bekker_pressure_and_leaves_its_rut(par: np.ndarray) -> None:
    z = 0.08
    loads, j, contact, rut = _run(par, [_node_at_depth(par, 0.0, z)], [[0.0, 0.0, 0.0]])
    assert contact[0] and j[0] == 0.0
    assert loads[0].tolist() == pytest.approx([0.0, _bekker(par, z) * par[sk.P_AREA], 0.0], rel=1e-12)
    cells = (np.array([-0.03, 0.0, 0.03]) - X0) / par[sk.P_CELL]  # under the segment's length
    assert rut[cells.astype(int)] == pytest.approx(z, rel=1e-12)
    assert rut[int((0.1 - X0) / par[sk.P_CELL])] == 0.0  # beyond it: untouched


def test_above_a_deeper_rut_the_snow_unloads_along_the_rebound_line(par: np.ndarray) -> None:
    rut_depth, z = 0.10, 0.10 - 0.4 * par[sk.P_REBOUND]
    rut = np.full(400, rut_depth)
    loads, *_ = _run(par, [_node_at_depth(par, 0.0, z)], [[0.0, 0.0, 0.0]], rut=rut)
    assert loads[0, 1] == pytest.approx(_bekker(par, rut_depth) * 0.6 * par[sk.P_AREA], rel=1e-12)
    clear, *_ = _run(par, [_node_at_depth(par, 0.0, rut_depth - 2 * par[sk.P_REBOUND])], [[0.0] * 3], rut=rut)
    assert not np.any(clear)  # lifted above the unload line: no pressure
    assert rut.max() == rut_depth  # a shallower pass does not change the rut


@pytest.mark.parametrize("slip_speed", [0.05, -0.4])
def test_shear_on_the_accumulated_displacement_opposes_the_slip(par: np.ndarray, slip_speed: float) -> None:
    z, dt, j0 = 0.06, 1e-3, 0.002
    loads, j, *_ = _run(par, [_node_at_depth(par, 0.0, z)], [[slip_speed, 0.0, 0.0]], j=[j0], contact=[True], dt=dt)
    assert j[0] == pytest.approx(j0 + slip_speed * dt, rel=1e-12)
    p = _bekker(par, z)
    tau = relations.janosi_hanamoto_shear_pa(p, abs(j[0]), par[sk.P_C], par[sk.P_PHI], par[sk.P_K])
    cap = grousers.grouser_force_per_width_n_per_m(par[sk.P_LUG], par[sk.P_GAMMA], p, par[sk.P_C], par[sk.P_PHI])
    shear = float(tau) * par[sk.P_AREA]
    if par[sk.P_BULLDOZE]:
        shear = min(shear, float(cap) * par[sk.P_WIDTH])
    assert loads[0, 0] == pytest.approx(-math.copysign(shear, j[0]), rel=1e-12)
    assert loads[0, 2] == pytest.approx(par[sk.P_RJ] * loads[0, 0], rel=1e-12)  # at the outer point, r_j below


def test_inclined_segment_force_is_normal_pressure_and_tangential_shear(par: np.ndarray) -> None:
    a, z = math.radians(20.0), 0.05
    loads, *_ = _run(par, [_node_at_depth(par, 0.0, z, a)], [[0.0, 0.0, 0.0]])
    push = _bekker(par, z) * par[sk.P_AREA]
    normal = np.array([math.sin(a), -math.cos(a)])  # outward (down and forward)
    assert loads[0, :2] == pytest.approx(-push * normal, rel=1e-12)  # no slip yet: no shear
    r = par[sk.P_RJ] * normal  # the outer point relative to the node
    assert loads[0, 2] == pytest.approx(r[0] * loads[0, 1] - r[1] * loads[0, 0], abs=1e-9)


def test_segment_facing_up_or_above_the_surface_gets_nothing(par: np.ndarray) -> None:
    loads, j, contact, rut = _run(
        par,
        [_node_at_depth(par, 0.0, 0.05, math.pi), _node_at_depth(par, 0.5, -0.01)],
        [[1.0, 0.0, 0.0]] * 2,
        j=[0.01, 0.01],
        contact=[True, True],
    )
    assert not np.any(loads) and not np.any(contact) and not np.any(j) and not np.any(rut)
