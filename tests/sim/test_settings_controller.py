"""Settings validation, the speed schedule, the controller limits and the eq. 23 conversion."""

from __future__ import annotations

import pytest
from pydantic import ValidationError
from telasto.sim.connection import ConnectionLaw
from telasto.sim.controller import SpeedController, adams_step, gear_to_sprocket_torque_nm
from telasto.sim_contract.rig import VelocityController
from telasto.sim_contract.settings import SimSettings


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"speed_kmh": 25, "end_time_s": 0}, "end_time_s"),
        ({"speed_kmh": 25, "end_time_s": 5}, "window_s"),  # default window 6-9 s is outside a 5 s run
        ({"speed_kmh": 200}, "speed_kmh"),
        ({"speed_kmh": -1}, "speed_kmh"),
        ({"speed_kmh": 25, "speed_schedule": ((0, 10),)}, "exactly one"),
        ({}, "exactly one"),
        ({"speed_schedule": ((0, 10), (0, 20))}, "increasing"),
        ({"speed_kmh": 25, "step_s": 1e-2}, "step_s"),
        ({"speed_kmh": 25, "window_s": (7, 6)}, "window_s"),
    ],
)
def test_bad_settings_are_rejected_naming_the_field(kwargs: dict, field: str) -> None:
    with pytest.raises(ValidationError, match=field):
        SimSettings(**kwargs)


def test_schedule_interpolates_linearly_and_holds() -> None:
    s = SimSettings(speed_schedule=((0, 0), (2, 20), (4, 20), (6, 50)))
    assert [s.target_speed_kmh(t) for t in (1, 3, 5, 9)] == pytest.approx([10, 20, 35, 50])
    assert s.max_speed_kmh() == 50


def test_adams_step_is_the_smooth_cubic() -> None:
    assert adams_step(0.5, 0, 0, 1, 10) == pytest.approx(5.0)
    assert adams_step(-1, 0, 2, 1, 10) == 2 and adams_step(3, 0, 2, 1, 10) == 10


def _controller(**overrides: float) -> SpeedController:
    params = VelocityController(
        p_gain_nm_per_rad_s=10,
        i_gain_nm_per_rad=0,
        cutoff_frequency_hz=1e6,
        max_power_w=1000,
        max_engine_torque_nm=50,
        max_brake_torque_nm=20,
        effective_radius_m=0.1,
        rev_limiter_rad_s=overrides.get("rev"),
        initial_step=False,
    )
    return SpeedController(params, lambda t: 36.0)  # 10 m/s -> 100 rad/s target


def test_controller_respects_torque_power_brake_and_rev_limits() -> None:
    c = _controller()
    c.update(0.0, 0.0)
    assert c.update(1.0, 0.0) == pytest.approx(50.0)  # engine torque limit
    c = _controller()
    c.update(0.0, 90.0)
    assert c.update(1.0, 90.0) == pytest.approx(1000 / 90)  # power limit
    c = _controller()
    c.update(0.0, 200.0)
    assert c.update(1.0, 200.0) == pytest.approx(-20.0)  # brake limit
    c = _controller(rev=80.0)
    c.update(0.0, 85.0)
    assert c.update(1.0, 85.0) == pytest.approx(0.0)  # rev limiter cuts the drive


def test_eq23_gives_the_thesis_type2_sprocket_torque() -> None:
    # thesis 7.5.3: T_R = 27 Nm * 2 * 0.95 = 51.3 Nm
    assert gear_to_sprocket_torque_nm(27.0, 2.0, 0.95) == pytest.approx(51.3)


def test_connection_polynomial_is_continued_linearly_outside_its_range() -> None:
    law = ConnectionLaw((1e6, 1e9), 0, 1, 0, (10.0,), 0)
    assert law.longitudinal_force_n(1e-3) == pytest.approx(1e3 + 1e3)
    slope = 1e6 + 2 * 1e9 * 2e-3
    assert law.longitudinal_force_n(3e-3) == pytest.approx(law.longitudinal_force_n(2e-3) + slope * 1e-3)
    assert law.bending_moment_nm(0.1) == pytest.approx(1.0)
