"""Physics and robustness of the type-1 simulation (short, coarse runs of the test rig in conftest.py)."""

from __future__ import annotations

import numpy as np
import pytest
from telasto.sim.run import simulate
from telasto.sim_contract.results import ProgressEvent, SimResult
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings
from testkit.rigs import contact, thesis_like_rig

RAMP_END_S = 1.0  # the test rig's controller reaches the target speed along its initial step by then


def run(
    rig: Type1Rig,
    speed: float = 10.0,
    end: float = 2.2,
    window: tuple[float, float] = (1.4, 2.2),
    **kwargs: object,
) -> SimResult:
    return simulate(rig, SimSettings(speed_kmh=speed, end_time_s=end, window_s=window, **kwargs))


def frictionless(rig: Type1Rig, wheel_mu: float = 0.0, bearing_nm: float = 0.0) -> Type1Rig:
    """No friction except (optionally) wheel-track friction for rolling; damping cut to a tenth.

    Some damping has to stay: a completely undamped track driven through its sprocket polygon resonates and
    its energy grows without bound (a runaway the divergence watch reports), which is physics, not a bug.
    """
    conn = rig.track.connection
    conn = conn.model_copy(
        update={
            "longitudinal_damping_ns_per_m": 0.1 * conn.longitudinal_damping_ns_per_m,
            "shear_damping_ns_per_m": 0.1 * conn.shear_damping_ns_per_m,
            "bending_damping_nms_per_rad": 0.1 * conn.bending_damping_nms_per_rad,
        }
    )
    slippery = contact(mu=0.0).model_copy(update={"stiction_velocity_m_s": 0.01})
    wheels = tuple(
        w.model_copy(update={"contact": contact(mu=wheel_mu), "bearing_torque_nm": bearing_nm}) for w in rig.wheels
    )
    return rig.model_copy(
        update={
            "track": rig.track.model_copy(update={"connection": conn}),
            "wheels": wheels,
            "rail": rig.rail.model_copy(update={"contact": slippery}),
            "sprocket": rig.sprocket.model_copy(update={"contact": slippery}),
        }
    )


@pytest.fixture(scope="module")
def baseline() -> SimResult:
    """The test rig at 10 km/h, shared by the tests that only read it."""
    return run(thesis_like_rig())


def test_sprocket_turns_and_the_track_follows_the_target(baseline: SimResult) -> None:
    result = baseline
    assert result.status == "succeeded", result.summary
    assert result.summary["mean_speed_kmh"] == pytest.approx(10.0, abs=0.5)
    assert result.summary["mean_torque_nm"] > 1.0
    speed = result.series["sprocket_speed_kmh"]
    assert np.all(np.isfinite(speed)) and speed[-1] > 9.0
    assert result.poses.shape[1:] == (48, 3) and len(result.pose_times_s) == len(result.poses)


def test_power_balance_of_the_bearing_losses() -> None:
    """Adding bearing torques T_b to rolling wheels raises the sprocket power by sum(T_b x wheel speed)."""
    bearing = 1.0
    free = run(frictionless(thesis_like_rig(), wheel_mu=2.0, bearing_nm=0.0))
    braked = run(frictionless(thesis_like_rig(), wheel_mu=2.0, bearing_nm=bearing))
    assert free.status == braked.status == "succeeded", braked.summary
    s = braked.series
    inside = (s["time_s"] >= 1.4) & (s["time_s"] <= 2.2)
    losses = sum(bearing * np.mean(np.abs(s[f"{w.name}_speed_rad_s"][inside])) for w in thesis_like_rig().wheels)
    assert losses > 50.0  # three wheels roll at ~30 rad/s: the balance is not trivially 0 = 0
    extra = braked.summary["power_w"] - free.summary["power_w"]
    # the rest (~20 %) is the change of the other losses (tooth impacts, holder vibration) with the drag
    assert extra == pytest.approx(losses, rel=0.25)


def test_without_friction_only_the_small_damping_needs_torque(rig: Type1Rig, baseline: SimResult) -> None:
    lossless = run(frictionless(rig))
    assert lossless.status == baseline.status == "succeeded", lossless.summary
    # what is left is impact damping at the sprocket teeth and holders (polygon effect)
    assert 0 <= lossless.summary["mean_torque_nm"] < 0.4 * baseline.summary["mean_torque_nm"]


@pytest.mark.slow
def test_more_rail_friction_needs_more_torque(baseline: SimResult) -> None:
    high = run(thesis_like_rig(rail_mu=0.45))  # the baseline has 0.15
    assert high.summary["mean_torque_nm"] > baseline.summary["mean_torque_nm"] + 0.5


@pytest.mark.slow
def test_smaller_idler_needs_more_torque_through_bending_losses() -> None:
    def lossy_bending(radius_mm: float) -> Type1Rig:
        rig = thesis_like_rig(idler_radius_mm=radius_mm)
        conn = rig.track.connection.model_copy(update={"bending_damping_nms_per_rad": 0.1})
        return rig.model_copy(update={"track": rig.track.model_copy(update={"connection": conn})})

    large, small = run(lossy_bending(90.0)), run(lossy_bending(75.0))
    assert small.summary["mean_torque_nm"] > 1.05 * large.summary["mean_torque_nm"]


def test_static_sag_of_the_upper_span_matches_the_string_estimate() -> None:
    """At rest the upper span sags w L^2 cos(a) / (8 T) (taut string; bending made small so it applies)."""
    rig = thesis_like_rig(damping_scale=3.0)
    conn = rig.track.connection.model_copy(update={"bending_poly_nm": (1.0,)})
    rig = rig.model_copy(update={"track": rig.track.model_copy(update={"connection": conn})})
    result = run(rig, speed=0.0, end=2.0, window=(1.0, 2.0))
    assert result.status == "succeeded", result.summary
    from telasto.sim.wrapper import wrap_track

    span = next(
        p
        for p in wrap_track(rig).path.pieces
        if p.holder == "r_armwheel->sprocket" or p.holder == "arm_wheel->sprocket"
    )
    start, end = np.array(span.start), np.array(span.end)
    length = float(np.linalg.norm(end - start))
    axis = (end - start) / length
    normal = np.array([-axis[1], axis[0]])
    # the span starts straight and swings about its static shape (first mode ~5 Hz): average over 1-2 s
    sags = []
    for frame in result.poses[result.pose_times_s >= 1.0]:
        rel = frame[:, :2] - start
        along, offset = rel @ axis, rel @ normal  # the normal left of the forward-running span points down
        in_span = (along > 0.05 * length) & (along < 0.95 * length) & (np.abs(offset) < 0.1)  # upper run only
        order = np.argsort(along[in_span])
        at = np.interp([0.15 * length, 0.5 * length, 0.85 * length], along[in_span][order], offset[in_span][order])
        # a parabola of sag s is 0.49 s deeper at mid-span than at 15 % and 85 % (4 * 0.15 * 0.85 = 0.51)
        sags.append(float(at[1] - 0.5 * (at[0] + at[2])) / 0.49)
    sag = float(np.mean(sags))
    tension = float(np.mean(result.series["tension_upper_run_n"][result.series["time_s"] >= 1.0]))
    weight_per_m = rig.track.segment_mass_kg * rig.gravity_m_s2 / rig.track.pitch_m
    expected = weight_per_m * abs(axis[0]) * length**2 / (8 * tension)
    assert sag == pytest.approx(expected, rel=0.12)


def test_absurd_contact_stiffness_is_reported_as_diverged(rig: Type1Rig) -> None:
    absurd = rig.model_copy(update={"rail": rig.rail.model_copy(update={"contact": contact(k_lin=1e12)})})
    result = run(absurd, end=1.0, window=(0.5, 1.0), step_s=1.5e-4)
    assert result.status == "diverged"
    assert result.summary["diverged_at_s"] is not None and result.summary["cause"]
    assert result.summary["mean_torque_nm"] is None
    for values in result.series.values():
        assert np.all(np.isfinite(values))


def test_returning_false_from_progress_cancels_within_one_callback(rig: Type1Rig) -> None:
    events: list[ProgressEvent] = []

    def on_progress(event: ProgressEvent) -> bool:
        events.append(event)
        return len(events) < 3

    result = simulate(rig, SimSettings(speed_kmh=10, end_time_s=2.0, window_s=(1, 2)), on_progress)
    assert result.status == "cancelled"
    assert len(events) == 3
    assert result.summary["sim_time_s"] == pytest.approx(0.3, abs=0.01)
    assert events[0].samples["time_s"] and events[0].poses["frames"]
    assert len(events[0].poses["frames"][0]) == 48
    assert 0 < events[-1].fraction < 0.2


def test_a_failing_progress_callback_is_raised_not_reported_as_divergence(rig: Type1Rig) -> None:
    def broken(event: ProgressEvent) -> bool:
        raise KeyError("viewer went away")

    with pytest.raises(KeyError, match="viewer"):
        simulate(rig, SimSettings(speed_kmh=10, end_time_s=1.0, window_s=(0.5, 1.0)), broken)


@pytest.mark.parametrize("every", [1, 3])
def test_controller_update_period_does_not_change_the_tracking(rig: Type1Rig, every: int) -> None:
    result = run(rig, end=1.4, window=(1.1, 1.4), controller_every_steps=every)
    assert result.summary["mean_speed_kmh"] == pytest.approx(10.0, abs=0.6)
