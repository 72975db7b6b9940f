"""The drive carries a sled's belt pull: 3 kN on the lower run without the belt jumping a tooth.

The type-1 rig (the seeded thesis sled, 10 km/h) with a ground's traction on it: every segment on the lower run
(on the rail, below z = -0.25 m) is pushed forward (-x, against its rearward motion) with an equal share of a
pull that ramps to 3 kN, so the sprocket must pull 3 kN more on its tight side than on its slack side: the
controller's torque rises by ~3 kN x 92.5 mm = 277 Nm and the teeth carry it. A jumped tooth shows as the
sprocket turning one tooth more than the belt advances: the belt's advance (the mean segment speed along the
belt) against the sprocket's (omega N p / (2 pi)), both integrated over the loaded window, in tooth pitches.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pytest
from telasto.library.to_rig import thesis_type1_rig
from telasto.sim.model import build_model
from telasto.sim.recorder import Recorder
from telasto.sim.run import simulation_settings, solve
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.settings import SimSettings

PULL_N = 3000.0
RAMP_S = (1.5, 2.5)  # the pull ramps in once the speed step is done (the motor's step ends at 3 s: 1.0 s here)
HOLD_S = (2.5, 4.0)  # held at full pull
LOWER_RUN_Z_M = -0.25


def _pull_at(t: float) -> float:
    return PULL_N * min(max((t - RAMP_S[0]) / (RAMP_S[1] - RAMP_S[0]), 0.0), 1.0)


def _loaded_rig(rig: Type1Rig) -> Type1Rig:
    """``rig`` made to hold a traction load: the rear axle locked by its adjuster bolt (the seeded soft spring
    would let the idler move ~60 mm under 2 x 3 kN) and a controller stiff enough to hold the speed while the
    pull ramps in (the Adams gains take seconds to build 280 Nm); neither is what the test measures."""
    tensioner = rig.tensioner.model_copy(update={"stiffness_n_per_m": 1.0e7})
    gains = {"p_gain_nm_per_rad_s": 40.0, "i_gain_nm_per_rad": 400.0}
    motor = rig.controller.model_copy(update={"step_end_s": 1.0, **gains})
    return rig.model_copy(update={"tensioner": tensioner, "controller": motor})


def _run_with_traction(rig: Type1Rig) -> tuple[dict[str, np.ndarray], Recorder]:
    """Simulate ``rig`` at 10 km/h with the lower run pulled forward by ``_pull_at(t)``; the recorded series and
    the recorder (its ``cause`` and ``diverged_at_s`` say whether and why the run stopped early)."""
    settings = SimSettings(speed_kmh=10.0, end_time_s=HOLD_S[1], window_s=HOLD_S)
    built = build_model(_loaded_rig(rig), settings)
    element = built.general_contact
    recorder = Recorder(built, None, time.perf_counter())
    x_front, x_rear = rig.rail.front[0], rig.rail.rear[0]

    def pre_step(mbs: Any, t: float) -> bool:
        q = np.asarray(mbs.systemData.GetODE2Coordinates(copy=False))
        idx = element.idx[element.seg]
        x = element.ref[element.seg, 0] + q[idx]
        z = element.ref[element.seg, 1] + q[idx + 1]
        lower = (z < LOWER_RUN_Z_M) & (x > x_front) & (x < x_rear)
        element.seg_loads[:, 0] = np.where(lower, -_pull_at(t) / max(int(lower.sum()), 1), 0.0)
        return bool(recorder.pre_step(mbs, t))

    built.mbs.SetPreStepUserFunction(pre_step)
    error = solve(built.mbs, simulation_settings(built), settings.integrator)
    assert error is None, error
    return recorder.series(), recorder


def _slip_teeth(rig: Type1Rig, series: dict[str, np.ndarray]) -> float:
    """Sprocket advance minus belt advance over the hold window, in tooth pitches (one jumped tooth: ~1)."""
    t = series["time_s"]
    inside = (t >= HOLD_S[0]) & (t <= HOLD_S[1])
    ds = np.trapezoid(series["sprocket_speed_kmh"][inside] / 3.6, t[inside])
    db = np.trapezoid(series["track_speed_kmh"][inside] / 3.6, t[inside])
    return float((ds - db) / rig.track.pitch_m)


LOW_TENSION_N = 151.0  # the viscous belt's calibrated static tension: a slack belt jumps teeth most easily


def _at_tension(rig: Type1Rig, tension_n: float | None) -> Type1Rig:
    """``rig`` with the static track tension ``tension_n`` (None: the seeded, calibrated one)."""
    if tension_n is None:
        return rig
    return rig.model_copy(update={"tensioner": rig.tensioner.model_copy(update={"target_tension_n": tension_n})})


@pytest.mark.slow
@pytest.mark.parametrize("tension_n", [None, LOW_TENSION_N], ids=["calibrated", "slack"])
def test_the_teeth_carry_3_kn_of_belt_pull_without_jumping(tension_n: float | None) -> None:
    rig = _at_tension(thesis_type1_rig(), tension_n)
    series, recorder = _run_with_traction(rig)
    assert recorder.cause is None, f"{recorder.cause} at {recorder.diverged_at_s} s"  # held to the end
    t = series["time_s"]
    held = (t >= HOLD_S[0]) & (t <= HOLD_S[1])
    torque = float(np.mean(series["sprocket_torque_nm"][held]))
    # the pull really reaches the sprocket: the torque is the pull times the effective radius and more
    assert torque > PULL_N * rig.controller.effective_radius_m
    assert np.mean(series["track_speed_kmh"][held]) == pytest.approx(10.0, rel=0.1)
    assert abs(_slip_teeth(rig, series)) < 0.25


@pytest.mark.slow
def test_the_knob_teeth_of_before_let_the_belt_jump() -> None:
    """The detector sees the belt slip: the former knob teeth (12 mm knobs on the pitch circle) let it ratchet
    (measured: 20.4 tooth pitches in the 1.5 s at the 151 N static tension of the viscous belt's calibration,
    0.67 at the 559 N of the hysteretic belt's), where the teeth hold it within 0.1. Run at the slack 151 N:
    the knobs' failure does not hang on the calibrated tension. The failure is either the ratchet or, worse,
    the belt thrown off the sprocket under the pull (the run's watch stops it: "a segment left its path"; seen on
    some machines at ~2.5 s, a chaotic run) - both after the pull has begun, which the teeth prevent."""
    rig = _at_tension(thesis_type1_rig(), LOW_TENSION_N)
    knobs = rig.sprocket.model_copy(update={"tooth": None, "knob_radius_m": 0.012})
    series, recorder = _run_with_traction(rig.model_copy(update={"sprocket": knobs}))
    if recorder.cause is not None:
        assert "left its path" in recorder.cause, recorder.cause
        assert recorder.diverged_at_s is not None and recorder.diverged_at_s > RAMP_S[0]
    else:
        assert _slip_teeth(rig, series) > 0.5
