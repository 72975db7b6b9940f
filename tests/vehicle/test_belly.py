"""Belly (skid plate) drag on snow: thesis eq. 12 (Wong 2008 p. 162-163) with the Bekker pressure (eq. 6) and
the Janosi-Hanamoto belly shear (eqs. 9-10) at j = l (eq. 8, a plate that slides fully: slip 1).

Hand calculations use the Swedish snow of the `fresh-snow` terrain (Wong p. 130 via the soil library): n 1.44,
kc 10.55 kN/m^2.44, kphi 66.08 kN/m^3.44, c 6 kPa, phi 20.7 deg, K 3 mm.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from telasto.library.to_vehicle import seed_vehicle_rig
from telasto.sim.vehicle.belly import belly_cells, belly_forces, leading_distance_m
from telasto.sim_contract.settings import SimSettings
from telasto.sim_contract.vehicle_rig import Belly, SoftSoil
from telasto.terra import relations

from .capture import simulate_keeping_model

SNOW = seed_vehicle_rig("thesis-sled-snow")
assert isinstance(SNOW.terrain, SoftSoil)
SOIL = SNOW.terrain.soil


def _flat(length_m: float) -> tuple[np.ndarray, np.ndarray]:
    cells = belly_cells(Belly(points=((0.0, 0.0), (length_m, 0.0)), width_m=0.5))
    return cells[1], cells[2]


def test_a_flat_belly_sliding_forward_carries_bekker_pressure_and_the_full_belly_shear() -> None:
    """0.5 m x 0.3 m plate, 50 mm deep, 1 m/s forward. By hand: p = (kc/b + kphi) z^n = (21100 + 66080)
    0.05^1.44 = 1166.6 Pa; tau_max = 6000 + p tan(20.7 deg) = 6440.8 Pa; the shear builds up over K behind the
    leading edge: drag = b tau_max (L - K (1 - e^(-L/K))) = 956.5 N; lift = b L p = 175.0 N."""
    lengths, tangents = _flat(0.3)
    p_hand = (10550.0 / 0.5 + 66080.0) * 0.05**1.44
    assert p_hand == pytest.approx(1166.6, abs=0.1)
    p = np.full(len(lengths), p_hand)
    forces, tau = belly_forces(SOIL, 0.5, lengths, tangents, p, np.full(len(lengths), -1.0))
    tau_max = 6000.0 + p_hand * math.tan(math.radians(20.7))
    drag = 0.5 * tau_max * (0.3 - 0.003 * (1.0 - math.exp(-0.3 / 0.003)))
    assert drag == pytest.approx(956.5, abs=0.1)
    assert forces[:, 0].sum() == pytest.approx(drag, rel=5e-3)  # +x: the drag opposes forward driving
    assert forces[:, 1].sum() == pytest.approx(0.5 * 0.3 * p_hand, rel=1e-9)
    assert tau.max() == pytest.approx(tau_max, rel=1e-6)


def test_an_inclined_belly_gives_the_drag_of_eq_12() -> None:
    """Nose-up plate at 8 deg, uniform 2 kPa, shear at full strength (a long plate): the horizontal force is
    `relations.belly_drag_n` = b l (p sin a + tau cos a), the vertical one b l (p cos a - tau sin a)."""
    a = math.radians(8.0)
    belly = Belly(points=((0.0, 0.0), (2.0 * math.cos(a), -2.0 * math.sin(a))), width_m=0.5)
    _, lengths, tangents = belly_cells(belly)
    p = np.full(len(lengths), 2000.0)
    forces, tau = belly_forces(SOIL, 0.5, lengths, tangents, p, np.full(len(lengths), -0.5 * math.cos(a)))
    tau_b = float(relations.shear_strength_pa(2000.0, SOIL.cohesion_pa, math.radians(SOIL.friction_angle_deg)))
    expected = float(relations.belly_drag_n(0.5, 2.0, 2000.0, tau_b, a))
    assert forces[:, 0].sum() == pytest.approx(expected, rel=3e-3)
    assert forces[:, 1].sum() == pytest.approx(0.5 * 2.0 * (2000.0 * math.cos(a) - tau_b * math.sin(a)), rel=3e-3)


def test_a_standing_belly_has_no_shear_and_a_dry_one_no_force() -> None:
    lengths, tangents = _flat(0.3)
    still, _ = belly_forces(SOIL, 0.5, lengths, tangents, np.full(len(lengths), 1000.0), np.zeros(len(lengths)))
    assert np.all(still[:, 0] == 0.0) and still[:, 1].sum() == pytest.approx(0.5 * 0.3 * 1000.0)
    dry, tau = belly_forces(SOIL, 0.5, lengths, tangents, np.zeros(len(lengths)), np.full(len(lengths), -2.0))
    assert np.all(dry == 0.0) and np.all(tau == 0.0)


def test_the_shear_displacement_restarts_at_each_wet_stretch_from_its_leading_edge() -> None:
    wet = np.array([False, True, True, False, True])
    lengths = np.full(5, 0.01)
    assert leading_distance_m(lengths, wet, forward=True) == pytest.approx([0, 0.005, 0.015, 0, 0.005])
    assert leading_distance_m(lengths, wet, forward=False) == pytest.approx([0, 0.015, 0.005, 0, 0.005])


def _run(rig, end_s: float):  # type: ignore[no-untyped-def]
    return simulate_keeping_model(rig, SimSettings(speed_kmh=10.0, end_time_s=end_s, window_s=(end_s - 0.5, end_s)))


def test_the_seeded_belly_rides_above_the_snow_and_drags_exactly_nothing() -> None:
    """The seeded sled (about 150 mm of sinkage) dips its belly into the snow only while it lands in the settle
    (docs/vehicle.md); from 0.6 s on the belly is above the snow and carries exactly no force."""
    result, _ = _run(SNOW, 1.5)
    assert result.status == "succeeded"
    after = result.series["time_s"] >= 0.6
    for key in ("belly_drag_n", "belly_normal_n", "belly_contact_mm"):
        assert np.all(result.series[key][after] == 0.0), key
    assert result.summary["belly_drag_n"] == 0.0


def test_a_lowered_belly_drags_as_eq_12_says_for_its_sinkage() -> None:
    """Belly lowered 200 mm: it ploughs the snow. From the final chassis pose, by hand on a 1 mm grid: depth z
    below the surface; Bekker p(z) where z reaches the rut the terrain remembers there (z_r), else the unload
    line p(z_r) (1 - (z_r - z) / rebound); tau_b = (c + p tan phi)(1 - e^(-j/K)) with j from the wet stretch's
    front; R_be = `relations.belly_drag_profile_n` (eq. 12). The model's last drag equals it within 3 %."""
    b = SNOW.belly
    assert b is not None
    low = Belly(points=tuple((x, z - 0.2) for x, z in b.points), width_m=b.width_m)
    result, model = _run(SNOW.model_copy(update={"belly": low}), 2.5)
    assert result.status == "succeeded"
    q, qt = model.mbs.systemData.GetODE2Coordinates(), model.mbs.systemData.GetODE2Coordinates_t()
    i = model.mbs.GetNodeODE2Index(model.nodes["chassis"])
    assert -qt[i] > 0.15  # sliding forward faster than the shear's regularisation speed
    angle = model.placement.pitch_rad + q[i + 2]
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    ends = (np.asarray(low.points) - SNOW.chassis.cm) @ rot.T + model.placement.point(SNOW.chassis.cm) + q[i : i + 2]
    s = np.linspace(0.0, 1.0, 1001)
    pts = ends[0] + s[:, None] * (ends[1] - ends[0])
    depth = np.clip(SNOW.terrain.surface_z_m - pts[:, 1], 0.0, None)  # type: ignore[union-attr]
    length = float(np.linalg.norm(ends[1] - ends[0]))
    ground = model.ground
    rut = ground.rut[np.clip(((pts[:, 0] - ground.x0) / 0.005).astype(int), 0, len(ground.rut) - 1)]
    modulus = SOIL.kc / low.width_m + SOIL.kphi
    rebound = SNOW.terrain.rebound_m  # type: ignore[union-attr]
    unload = modulus * rut**SOIL.n * np.clip(1.0 - (rut - depth) / rebound, 0.0, 1.0)
    p = np.where(depth > 0, np.where(depth >= rut, modulus * depth**SOIL.n, unload), 0.0)
    j = np.where(p > 0, length * (s - s[np.argmax(p > 0)]), 0.0)
    strength = SOIL.cohesion_pa + p * math.tan(math.radians(SOIL.friction_angle_deg))
    tau = strength * (1 - np.exp(-j / SOIL.shear_modulus_k_m))
    tau = np.where(p > 0, tau, 0.0)
    alpha = math.atan2(ends[0][1] - ends[1][1], ends[1][0] - ends[0][0])  # nose up: positive
    expected = relations.belly_drag_profile_n(low.width_m, length * s, p, tau, np.full(len(s), alpha))
    drag = ground.belly.totals_now[0]
    assert expected > 100.0 and result.series["belly_drag_n"][-1] > 100.0
    assert drag == pytest.approx(expected, rel=0.03)
