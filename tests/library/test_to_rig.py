"""The seeded thesis sled as a type-1 rig: the numbers the thesis gives, and the conversions mm -> m."""

from __future__ import annotations

import math

import pytest
from telasto.library.resolve import ResolutionError, resolve_assembly
from telasto.library.seed_files import load_seed_library
from telasto.library.to_rig import rig_from_resolved, thesis_type1_rig
from telasto.sim_contract.rig import Type1Rig


@pytest.fixture(scope="module")
def rig() -> Type1Rig:
    return thesis_type1_rig()


def test_thesis_values(rig: Type1Rig) -> None:
    assert rig.assembly_name == "thesis-sled-type1"
    assert rig.track.n_segments == 48  # thesis 5.4, figure 21
    assert rig.sprocket.teeth == 8
    # the joints lie on p / (2 sin(pi/8)) = 94.9 mm; the belt moves 8 p per turn: 92.5 mm, the thesis's 92 mm (7)
    assert rig.sprocket.pitch_radius_m == pytest.approx(0.07264 / (2 * math.sin(math.pi / 8)), rel=1e-12)
    assert rig.controller.effective_radius_m == pytest.approx(0.092, abs=0.0005)
    # hps_sprocket_loc_single (19.305, 0, -8.658) mm, thesis Attachment 2, projected to x-z
    assert rig.sprocket.center == pytest.approx((0.019305, -0.008658), abs=1e-12)
    assert len(rig.assembly_hash) == 64


def test_pitch_and_teeth_consistent(rig: Type1Rig) -> None:
    # the estimate behind 8 teeth: the thesis's 92 mm speed radius / track pitch ~ whole number
    teeth_from_geometry = 2 * math.pi * 0.092 / rig.track.pitch_m
    assert teeth_from_geometry == pytest.approx(rig.sprocket.teeth, abs=0.1)
    # and the belt meshes: one chord of the track pitch spans one tooth angle on the pitch circle
    chord_angle = 2 * math.asin(rig.track.pitch_m / (2 * rig.sprocket.pitch_radius_m))
    assert chord_angle == pytest.approx(2 * math.pi / rig.sprocket.teeth, rel=1e-12)
    assert rig.track.n_segments * rig.track.pitch_m == pytest.approx(3.487, abs=0.001)


def test_track_mass_is_a_137_inch_track(rig: Type1Rig) -> None:
    track_mass_kg = rig.track.n_segments * rig.track.segment_mass_kg
    assert 15.0 <= track_mass_kg <= 17.0


def test_wheel_pairs_are_one_wheel_with_count_two(rig: Type1Rig) -> None:
    by_name = {wheel.name: wheel for wheel in rig.wheels}
    assert set(by_name) == {
        "f_wheel",
        "f_supportwheel",
        "m_supportwheel",
        "r_supportwheel",
        "r_armwheel",
        "r_wheel",
    }
    assert all(wheel.count == 2 for wheel in rig.wheels)
    assert by_name["f_wheel"].radius_m == pytest.approx(0.060)
    assert by_name["r_armwheel"].radius_m == pytest.approx(0.070)
    assert by_name["r_wheel"].radius_m == pytest.approx(0.090)
    assert by_name["r_wheel"].on_tensioner and by_name["r_wheel"].role == "rear_idler"
    assert by_name["m_supportwheel"].center == pytest.approx((0.600642, -0.259579))
    # mass of the axle = both wheels (the template part is one wheel of 0.7 kg)
    assert by_name["r_wheel"].mass_kg == pytest.approx(1.4)


def test_wheels_reach_the_rail(rig: Type1Rig) -> None:
    """The rail line was estimated through the front and rear support-wheel bottoms: within 1 mm."""
    (x0, z0), (x1, z1) = rig.rail.front, rig.rail.rear
    for wheel in rig.wheels:
        if wheel.name in ("f_supportwheel", "r_supportwheel"):
            x, z = wheel.center
            rail_z = z0 + (z1 - z0) * (x - x0) / (x1 - x0)
            assert z - wheel.radius_m == pytest.approx(rail_z, abs=1e-3)


def test_segment_connection_from_table_1(rig: Type1Rig) -> None:
    """F at 1 mm stretch from the 5 Hz X row read as kN vs mm, doubled (thesis 4.1): 2 * 1000 * sum p1..p5."""
    p = (1.6774625, 1.7044875, 0.275428, -0.4029175, 0.10668063)
    expected_n = 2 * 1000 * sum(p)
    poly = rig.track.connection.longitudinal_poly_n
    stretch_m = 0.001
    assert sum(k * stretch_m ** (i + 1) for i, k in enumerate(poly)) == pytest.approx(expected_n, rel=1e-9)
    assert rig.track.connection.longitudinal_damping_ns_per_m == pytest.approx(2 * 0.0133478 * 1e6)
    assert rig.track.connection.bending_poly_nm == pytest.approx((2 * 2.330043,))
    assert rig.track.connection.longitudinal_valid_stretch_m == pytest.approx(0.002)


def test_type2_assembly_is_not_a_type1_rig() -> None:
    resolved = resolve_assembly(load_seed_library(), "thesis-sled")
    assert resolved.rig == "type2"
    with pytest.raises(ResolutionError, match="type2"):
        rig_from_resolved(resolved)


def test_hard_road_values_of_figure_33() -> None:
    resolved = resolve_assembly(load_seed_library(), "thesis-sled")
    asphalt = resolved.materials["rubber-on-asphalt"]
    assert asphalt.impact.stiffness_n_per_m.value == 2e5
    assert asphalt.impact.max_damping_ns_per_m.value == 2000
    assert asphalt.impact.exponent.value == 2
    assert asphalt.impact.penetration_depth_mm.value == 1.0
    assert (asphalt.mu_static.value, asphalt.mu_dynamic.value) == (0.9, 0.7)
    assert (asphalt.stiction_velocity_m_s.value, asphalt.friction_velocity_m_s.value) == (0.1, 0.5)
