"""The compiled track element: its force laws one by one, and the same run as the Exudyn-item formulation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.library.to_rig import thesis_type1_rig
from telasto.sim import track_kernel as tk
from telasto.sim.chain import isotropic_joint_stiffness_n_per_m
from telasto.sim.connection import scaled_law
from telasto.sim.kernel_base import new_log
from telasto.sim.model import loop_frequency_hz
from telasto.sim.run import simulate
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings

K, D, MU, V_REG = 2.0e5, 300.0, 0.4, 0.1
HALF, RADIUS = 0.036, 0.01
SLOT = 3  # every test contact row's loss-budget slot: normal power at 3, friction at 4 (after the belt's 0-2)
N_POWER = 5


def _kernel(
    reference: np.ndarray,
    displacement: np.ndarray,
    velocities: np.ndarray,
    seg: np.ndarray,
    chain: np.ndarray,
    circles: np.ndarray,
    lines: np.ndarray,
    weight_n: float,
    seg_loads: np.ndarray,
    power: np.ndarray | None = None,
    bearings: np.ndarray | None = None,
) -> np.ndarray:
    """Kernel forces (n, 3) of nodes at ``reference`` + ``displacement``; bend offsets from the reference;
    the absorbed powers are added into ``power`` when given."""
    n = len(reference)
    out = np.zeros(3 * n)
    rel = np.roll(reference[seg, 2], -1) - reference[seg, 2]
    offsets = np.array([math.remainder(d, 2 * math.pi) for d in rel]) - rel
    power = np.zeros(N_POWER) if power is None else power
    bearings = np.zeros((0, 9)) if bearings is None else bearings
    tk.track_forces(
        displacement.ravel(),
        velocities.ravel(),
        reference,
        np.arange(0, 3 * n, 3, dtype=np.int64),
        out,
        seg,
        offsets,
        chain,
        np.array([HALF, RADIUS]),
        circles,
        lines,
        1,
        V_REG,
        weight_n,
        seg_loads,
        power,
        bearings,
        np.zeros((10, 0)),
        np.zeros((2, len(seg), 3)),
        np.zeros(3),
        0.0,
        *tk.no_teeth(),
        *new_log(0),
    )
    return out.reshape(n, 3)


def _forces(
    poses: list[list[float]],
    velocities: list[list[float]],
    circles: list[list[float]] | None = None,
    lines: list[list[float]] | None = None,
    chain: list[float] | None = None,
    seg: list[int] | None = None,
    weight_n: float = 0.0,
    seg_loads: list[list[float]] | None = None,
    power: np.ndarray | None = None,
    bearings: list[list[float]] | None = None,
) -> np.ndarray:
    """Kernel forces (n, 3) for nodes at absolute ``poses`` (reference = pose, displacement 0)."""
    ref = np.array(poses, dtype=float)
    seg_arr = np.array(seg if seg is not None else [0], dtype=np.int64)
    return _kernel(
        ref,
        np.zeros_like(ref),
        np.array(velocities, dtype=float),
        seg_arr,
        np.array([HALF, *chain]) if chain else np.zeros(0),
        np.array([[*c, SLOT] for c in circles or []], dtype=float).reshape(-1, 8),
        np.array([[*c, SLOT] for c in lines or []], dtype=float).reshape(-1, 10),
        weight_n,
        np.array(seg_loads or np.zeros((len(seg_arr), 3)), dtype=float).reshape(-1, 3),
        power,
        None if bearings is None else np.array(bearings, dtype=float).reshape(-1, 9),
    )


def _floor(y: float = 0.0) -> list[float]:
    """A ground line along X at height ``y`` (group 0)."""
    return [-1.0, -1.0, y, 1.0, y, K, D, MU, 0.0]


def test_sphere_on_floor_pushes_k_times_penetration_and_carries_the_weight() -> None:
    pen = 1e-3  # the joint sphere sits at the front joint, local -HALF along the segment
    f = _forces([[HALF, RADIUS - pen, 0.0]], [[0.0, 0.0, 0.0]], lines=[_floor()], weight_n=3.0)
    assert f[0, 1] == pytest.approx(K * pen - 3.0, rel=1e-12)
    assert f[0, 0] == pytest.approx(0.0, abs=1e-12)
    assert f[0, 2] == pytest.approx(-HALF * K * pen, rel=1e-12)  # the force acts at the joint, not the centre


def test_segment_loads_reach_only_their_segment_node() -> None:
    # two nodes, only node 1 a segment: the ground's (snow's) loads on it are added as they are, on top of
    # the weight; the holder node 0 gets nothing (no contacts, no chain)
    poses = [[0.0, 5.0, 0.0], [0.3, 5.0, 0.2]]
    f = _forces(poses, [[0.0] * 3] * 2, seg=[1], weight_n=2.0, seg_loads=[[7.0, -11.0, 0.5]])
    assert f[1].tolist() == pytest.approx([7.0, -13.0, 0.5], rel=1e-15)
    assert not np.any(f[0])


def test_clear_sphere_and_separating_damping_give_no_force() -> None:
    assert not np.any(_forces([[HALF, RADIUS + 1e-4, 0.0]], [[0.0, 0.0, 0.0]], lines=[_floor()]))
    pen = 1e-4  # leaving fast: k pen - d v < 0 would pull, so no contact force (only pressing contacts)
    f = _forces([[HALF, RADIUS - pen, 0.0]], [[0.0, 1.0, 0.0]], lines=[_floor()])
    assert not np.any(f)


@pytest.mark.parametrize("speed", [2.0, 0.5 * V_REG, -2.0])
def test_sliding_friction_opposes_the_slip_and_is_regularised_below_v_reg(speed: float) -> None:
    pen = 1e-3
    f = _forces([[HALF, RADIUS - pen, 0.0]], [[speed, 0.0, 0.0]], lines=[_floor()])
    expected = -math.copysign(MU * K * pen * min(abs(speed) / V_REG, 1.0), speed)
    assert f[0, 0] == pytest.approx(expected, rel=1e-9)


def test_closest_piece_of_a_polyline_acts_once_at_a_vertex() -> None:
    pen = 1e-3
    split = [[-1.0, -1.0, 0.0, 0.0, 0.0, K, D, MU, 0.0], [-1.0, 0.0, 0.0, 1.0, 0.0, K, D, MU, 0.0]]
    f = _forces([[HALF, RADIUS - pen, 0.0]], [[0.0, 0.0, 0.0]], lines=split)  # joint exactly over the vertex
    assert f[0, 1] == pytest.approx(K * pen, rel=1e-12)


def test_wheel_contact_is_action_and_reaction_with_the_moment_balanced() -> None:
    wheel_r, pen = 0.1, 2e-3
    # segment joint sphere touching the top of a spinning wheel (node 1), the segment sliding along X
    poses = [[HALF + 0.02, wheel_r + RADIUS - pen, 0.3], [0.0, 0.0, 0.0]]
    poses[0][0] = HALF * math.cos(0.3)  # the joint sphere right above the wheel centre
    poses[0][1] = wheel_r + RADIUS - pen + HALF * math.sin(0.3)
    velocities = [[0.5, 0.0, 1.0], [0.0, 0.0, -3.0]]
    wheel = [[1.0, 0.0, 0.0, wheel_r, K, D, MU]]
    f = _forces(poses, velocities, circles=wheel)
    assert f[1, 1] < -0.5 * K * pen  # pressed down (damping and friction aside)
    assert abs(f[1, 2]) > 0.0  # the sliding friction spins the wheel
    np.testing.assert_allclose(f[0, :2], -f[1, :2], rtol=1e-12)
    moment = sum(f[i, 2] + poses[i][0] * f[i, 1] - poses[i][1] * f[i, 0] for i in range(2))
    assert moment == pytest.approx(0.0, abs=1e-9 * np.abs(f).max())


def _chain_energy(x: np.ndarray, k: float, kb: float, offsets: np.ndarray) -> float:
    """Spring energy (J) of a closed loop of segments at poses ``x`` (n, 3): joints and bending springs."""
    n, total = len(x), 0.0
    for a in range(n):
        b = (a + 1) % n
        rear = x[a, :2] + HALF * np.array([math.cos(x[a, 2]), math.sin(x[a, 2])])
        front = x[b, :2] - HALF * np.array([math.cos(x[b, 2]), math.sin(x[b, 2])])
        total += 0.5 * k * float(np.sum((front - rear) ** 2)) + 0.5 * kb * (x[b, 2] - x[a, 2] + offsets[a]) ** 2
    return total


def test_chain_forces_are_the_gradient_of_the_spring_energy() -> None:
    """Without damping the joint and bending forces are conservative: f = -dV/dq (central differences)."""
    k, kb = 3.0e6, 5.0
    rng = np.random.default_rng(1)
    poses = np.array([[0.0, 0.0, 0.0], [2 * HALF, 0.0, 0.0], [HALF, 1.7 * HALF, 2.1]])  # a loop of three
    offsets_ref = poses.copy()
    poses = poses + rng.normal(scale=[2e-4, 2e-4, 0.02], size=(3, 3))
    rel = np.roll(offsets_ref[:, 2], -1) - offsets_ref[:, 2]
    offsets = np.array([math.remainder(d, 2 * math.pi) for d in rel]) - rel
    f = _forces_at(poses, offsets_ref, k, kb)
    grad = np.zeros_like(poses)
    for i in range(3):
        for c in range(3):
            e = np.zeros_like(poses)
            e[i, c] = 1e-7
            grad[i, c] = (_chain_energy(poses + e, k, kb, offsets) - _chain_energy(poses - e, k, kb, offsets)) / 2e-7
    np.testing.assert_allclose(f, -grad, rtol=1e-5, atol=1e-6 * np.abs(f).max())
    assert np.abs(f[:, :2].sum(axis=0)).max() < 1e-9 * np.abs(f).max()  # internal forces: no net force


def _forces_at(poses: np.ndarray, reference: np.ndarray, k: float, kb: float) -> np.ndarray:
    """Kernel chain forces of the loop at ``poses``, displaced from ``reference`` (no contacts)."""
    n = len(poses)
    return _kernel(
        reference,
        poses - reference,
        np.zeros((n, 3)),
        np.arange(n, dtype=np.int64),
        np.array([HALF, k, 0.0, k, 0.0, kb, 0.0]),
        np.zeros((0, 8)),
        np.zeros((0, 10)),
        0.0,
        np.zeros((n, 3)),
    )


def _isotropic_viscous(rig: Type1Rig, settings: SimSettings) -> Type1Rig:
    """The rig with the one law both formulations have: viscous dampers under the explicit cap (100 Ns/m) and
    the shear stiffness equal to the longitudinal secant (the Exudyn-item joint has one stiffness)."""
    law = scaled_law(rig.track.connection, loop_frequency_hz(rig, settings))
    connection = rig.track.connection.model_copy(
        update={
            "loss_model": "viscous",
            "shear_stiffness_n_per_m": isotropic_joint_stiffness_n_per_m(rig, settings, law),
            "longitudinal_damping_ns_per_m": 100.0,
            "shear_damping_ns_per_m": 100.0,
        }
    )
    return rig.model_copy(update={"track": rig.track.model_copy(update={"connection": connection})})


def test_compiled_element_reproduces_the_exudyn_item_formulation() -> None:
    """Same laws, two implementations, on the thesis sled with the law both have (isotropic, viscous): mean
    sprocket torque of a 3 s run at 25 km/h within 1 % (measured 0.35 % before the joint-frame law;
    9 s runs at 10/25/50/80 km/h: within 0.2 %, docs/validation.md). The Exudyn items have knob teeth only, so
    both run the sled with the former 12 mm knobs instead of its tooth profile."""
    seeded = thesis_type1_rig()
    knobs = seeded.sprocket.model_copy(update={"tooth": None, "knob_radius_m": 0.012})
    rig = _isotropic_viscous(seeded.model_copy(update={"sprocket": knobs}), SimSettings(speed_kmh=25))
    torques = {}
    for element in ("compiled", "exudyn"):
        settings = SimSettings(speed_kmh=25, end_time_s=3.0, window_s=(2.0, 3.0), track_element=element)
        summary = simulate(rig, settings).summary
        assert summary["status"] == "succeeded"
        torques[element] = summary["mean_torque_nm"]
    assert torques["compiled"] == pytest.approx(torques["exudyn"], rel=0.01)


# --- the loss budget's accounting: the power each law absorbs -------------------------------------------------


def test_sliding_friction_absorbs_force_times_slip_speed() -> None:
    pen, speed, power = 1e-3, 2.0, np.zeros(N_POWER)
    _forces([[HALF, RADIUS - pen, 0.0]], [[speed, 0.0, 0.0]], lines=[_floor()], power=power)
    assert power[SLOT + 1] == pytest.approx(MU * K * pen * speed, rel=1e-12)
    assert power[SLOT] == pytest.approx(0.0, abs=1e-12)  # no normal motion: the normal force does no work
    assert not np.any(power[:SLOT])


@pytest.mark.parametrize("vn", [-0.05, 0.05])
def test_normal_force_absorbs_minus_force_times_normal_speed(vn: float) -> None:
    """Approaching (vn < 0) the contact absorbs k pen |vn| + d vn^2; separating it returns k pen vn - d vn^2:
    over a closed impact the elastic parts cancel and the damping's d vn^2 remains."""
    pen, power = 1e-3, np.zeros(N_POWER)
    f = _forces([[HALF, RADIUS - pen, 0.0]], [[0.0, vn, 0.0]], lines=[_floor()], power=power)
    fn = K * pen - D * vn
    assert f[0, 1] == pytest.approx(fn, rel=1e-12)
    assert power[SLOT] == pytest.approx(-fn * vn, rel=1e-12)


def test_joint_and_bending_dampers_absorb_c_times_rate_squared_split_along_and_across() -> None:
    """Two in-line segments (a loop of two: both joints act), the second moving away along the belt and
    across it and spinning: each joint absorbs d dv^2, split along / across the belt, and the bending d dw^2."""
    d, db, power = 200.0, 3.0, np.zeros(N_POWER)
    poses = [[0.0, 0.0, 0.0], [2 * HALF, 0.0, 0.0]]
    _forces(poses, [[0.0, 0.0, 0.0], [0.3, 0.2, 0.0]], chain=[1e5, d, 1e5, d, 10.0, db], seg=[0, 1], power=power)
    assert power[tk.P_JOINT_ALONG] == pytest.approx(2 * d * 0.3**2, rel=1e-12)
    assert power[tk.P_JOINT_ACROSS] == pytest.approx(2 * d * 0.2**2, rel=1e-12)
    power[:] = 0.0
    _forces(poses, [[0.0, 0.0, 0.0], [0.0, 0.0, 4.0]], chain=[1e5, 0.0, 1e5, 0.0, 10.0, db], seg=[0, 1], power=power)
    assert power[tk.P_BENDING] == pytest.approx(2 * db * 4.0**2, rel=1e-12)


def test_bearing_rows_account_damper_and_friction_power() -> None:
    """A wheel (node 1) on a ground anchor: damping 50 along x and 80 across, friction torque 0.6 N m."""
    power = np.zeros(N_POWER)
    row = [1, -1, 50.0, 80.0, 1.0, 0.0, 0.6, 0.2, SLOT]
    _forces([[HALF, 1.0, 0.0], [0.0, 0.0, 0.0]], [[0.0] * 3, [0.3, -0.1, -5.0]], bearings=[row], power=power)
    assert power[SLOT] == pytest.approx(50.0 * 0.09 + 80.0 * 0.01, rel=1e-12)
    assert power[SLOT + 1] == pytest.approx(0.6 * 5.0, rel=1e-12)
